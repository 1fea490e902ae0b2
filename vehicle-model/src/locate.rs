//! Finds the line and column of a key path in YAML text, so that validation errors (found
//! after parsing) can name `file:line:column` as parse errors do. Runs only on the error path.

use serde_saphyr::granit_parser::{Event, Parser};

#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Key(String),
    Index(usize),
}

/// Parses a field path as the validator writes it: `effectors[1] (rudder).params.area_m2`,
/// `mass.inertia_kgm2[0]`. Parenthesised names are labels, not path segments.
fn parse_path(field: &str) -> Vec<Seg> {
    let mut out = Vec::new();
    let mut label = 0usize;
    let mut cur = String::new();
    let mut chars = field.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '(' => label += 1,
            ')' => label = label.saturating_sub(1),
            _ if label > 0 => {}
            '.' | ' ' => {
                if !cur.is_empty() {
                    out.push(Seg::Key(std::mem::take(&mut cur)));
                }
            }
            '[' => {
                if !cur.is_empty() {
                    out.push(Seg::Key(std::mem::take(&mut cur)));
                }
                let mut n = String::new();
                for d in chars.by_ref() {
                    if d == ']' {
                        break;
                    }
                    n.push(d);
                }
                if let Ok(i) = n.parse() {
                    out.push(Seg::Index(i));
                }
            }
            _ => cur.push(c),
        }
    }
    if !cur.is_empty() {
        out.push(Seg::Key(cur));
    }
    out
}

enum Frame {
    /// In a mapping: the key just read, if the next node is its value.
    Map(Option<String>),
    /// In a sequence: the index of the next item.
    Seq(usize),
}

/// (line, column), 1-based, of the node at `field` (the key's position for a mapping entry).
pub fn locate(text: &str, field: &str) -> Option<(u64, u64)> {
    let target = parse_path(field);
    if target.is_empty() {
        return None;
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut path: Vec<Seg> = Vec::new();
    let mut key_pos: Option<(u64, u64)> = None;
    let mut best: Option<(usize, (u64, u64))> = None;
    let mut parser = Parser::new_from_str(text);
    while let Some(Ok((ev, span))) = parser.next_event() {
        let pos = (span.start.line() as u64, span.start.col() as u64 + 1);
        // a node in value position: is it a key, or the value of the pending key / item?
        let is_node = matches!(
            ev,
            Event::Scalar { .. } | Event::SequenceStart { .. } | Event::MappingStart { .. }
        );
        if is_node {
            match stack.last_mut() {
                Some(Frame::Map(k @ None)) => {
                    if let Event::Scalar { value, .. } = &ev {
                        *k = Some(value.to_string());
                        key_pos = Some(pos);
                    }
                    continue;
                }
                Some(Frame::Map(k @ Some(_))) => {
                    if let Some(key) = k.take() {
                        path.push(Seg::Key(key));
                    }
                }
                Some(Frame::Seq(i)) => {
                    path.push(Seg::Index(*i));
                    *i += 1;
                }
                None => {}
            }
            // the deepest prefix of the target reached so far
            let n = path.len();
            if n > 0
                && n <= target.len()
                && path[..] == target[..n]
                && best.is_none_or(|(m, _)| n > m)
            {
                let at = match path.last() {
                    Some(Seg::Key(_)) => key_pos.unwrap_or(pos),
                    _ => pos,
                };
                best = Some((n, at));
                if n == target.len() {
                    return Some(at);
                }
            }
            match ev {
                Event::SequenceStart { .. } => stack.push(Frame::Seq(0)),
                Event::MappingStart { .. } => stack.push(Frame::Map(None)),
                _ => {
                    path.pop();
                }
            }
        } else if matches!(ev, Event::SequenceEnd { .. } | Event::MappingEnd { .. }) {
            stack.pop();
            path.pop();
        }
    }
    best.map(|(_, at)| at)
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "a: 1\nmass:\n  inertia: [1, 2, 3]\neffectors:\n  - name: p\n    k: 2\n  - name: r\n    direction: [0, 1, 0]\n";

    #[test]
    fn finds_keys_indices_and_labelled_items() {
        assert_eq!(locate(YAML, "a"), Some((1, 1)));
        assert_eq!(locate(YAML, "mass.inertia"), Some((3, 3)));
        assert_eq!(locate(YAML, "mass.inertia[2]"), Some((3, 19)));
        assert_eq!(locate(YAML, "effectors[1] (r).direction"), Some((8, 5)));
        assert_eq!(locate(YAML, "effectors[0] (p).k"), Some((6, 5)));
        // a missing leaf falls back to its deepest existing parent
        assert_eq!(locate(YAML, "effectors[1] (r).params"), Some((7, 5)));
        assert_eq!(locate(YAML, "nothing"), None);
    }
}
