//! "Did you mean": the nearest names by edit distance.

/// Levenshtein distance between `a` and `b`, counted in `char`s.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

/// Up to `n` of `candidates` nearest to `target`, nearest first (ties by name).
pub fn nearest<'a>(
    target: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    n: usize,
) -> Vec<String> {
    let mut scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .map(|c| (edit_distance(target, c), c))
        .collect();
    scored.sort();
    scored
        .into_iter()
        .take(n)
        .map(|(_, c)| c.to_string())
        .collect()
}

/// The "did you mean" tail of an error that looked `target` up among `candidates`: up to
/// three nearest names, nearest first, as `; did you mean `a`, `b` or `c`?`. Empty when there
/// is no candidate at all.
pub fn did_you_mean<'a>(target: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    did_you_mean_of(&nearest(target, candidates, 3))
}

/// The "did you mean" tail for `names` already chosen (nearest first); empty when none.
pub fn did_you_mean_of(names: &[String]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.as_slice() {
        [] => String::new(),
        [one] => format!("; did you mean {one}?"),
        [init @ .., last] => format!("; did you mean {} or {last}?", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_worked_by_hand() {
        // kitten → sitten → sittin → sitting: two substitutions and one insertion.
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("abc", "abc"), 0);
        assert_eq!(edit_distance("flaw", "lawn"), 2);
    }

    #[test]
    fn nearest_orders_by_distance() {
        let ids = [
            "seahelm.guidance.los",
            "seahelm.guidance.track",
            "seahelm.control.pid",
        ];
        assert_eq!(
            nearest("seahelm.guidance.lso", ids, 2),
            ["seahelm.guidance.los", "seahelm.guidance.track"]
        );
    }

    #[test]
    fn did_you_mean_lists_up_to_three_nearest_first() {
        let names = ["thruster", "rudder", "stern_plane", "bow_plane"];
        // Edits from "ruder": rudder 1 (insert d), thruster 4, bow_plane 9, stern_plane 10.
        assert_eq!(
            did_you_mean("ruder", names),
            "; did you mean `rudder`, `thruster` or `bow_plane`?"
        );
        assert_eq!(did_you_mean("x", ["a"]), "; did you mean `a`?");
        assert_eq!(did_you_mean("x", [] as [&str; 0]), "");
    }
}
