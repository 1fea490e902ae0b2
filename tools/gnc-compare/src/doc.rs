//! The generated parts of docs/GNC.md: tables rendered from the figures and spliced between
//! markers `<!-- gnc-compare:NAME begin -->` … `<!-- gnc-compare:NAME end -->`; everything
//! outside the markers is hand-written and kept as it is.

use crate::config::Loaded;
use crate::fly::Figures;
use crate::saturation;

/// Section holding the flight table, the activity table and the variant list.
pub const FLIGHTS: &str = "flights";
/// Section holding the allocation-under-saturation table.
pub const ALLOCATION: &str = "allocation";

fn begin(name: &str) -> String {
    format!("<!-- gnc-compare:{name} begin -->")
}

fn end(name: &str) -> String {
    format!("<!-- gnc-compare:{name} end -->")
}

fn num(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "—".to_string(),
    }
}

fn signed(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:+.2}"),
        _ => "—".to_string(),
    }
}

/// One flown row: scenario name, variant name, figures.
pub type FlightRow = (String, String, Figures);

/// The flights section: the main table, Σ|Δu| per actuator, and what each variant changes.
pub fn render_flights(cfg: &Loaded, rows: &[FlightRow]) -> String {
    let mut s = String::new();
    s.push_str(
        "| scenario | variant | outcome | time (s) | XT RMS (m) | XT max (m) | depth RMS (m) \
         | pitch err. ascending (°) | pitch err. descending (°) | Σ\\|Δu\\| (strokes) \
         | saturated ticks | alloc. error saturated | no-go clearance (m) |\n",
    );
    s.push_str("|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    for (scenario, variant, f) in rows {
        let total: f64 = f.activity.iter().map(|(_, a)| a).sum();
        s.push_str(&format!(
            "| {scenario} | {variant} | {} | {:.0} | {} | {} | {} | {} | {} | {:.1} | {:.1} % | {} | {} |\n",
            match &f.reason {
                Some(r) => format!("{} ({r})", f.outcome),
                None => f.outcome.to_string(),
            },
            f.sim_time_s,
            num(f.cross_track_rms_m, 2),
            num(f.cross_track_max_m, 2),
            num(f.depth_rms_m, 2),
            signed(f.steady_pitch_deg[0]),
            signed(f.steady_pitch_deg[1]),
            total,
            100.0 * f.saturated_fraction,
            if f.saturated_fraction > 0.0 {
                format!("{:.1}", f.saturated_error)
            } else {
                "—".to_string()
            },
            match f.no_go {
                Some((true, _)) => "**entered**".to_string(),
                Some((false, m)) => format!("{m:.1}"),
                None => "—".to_string(),
            },
        ));
    }
    s.push_str("\nΣ|Δu| per actuator, full strokes (vehicle file order):\n\n");
    s.push_str("| scenario | variant | per actuator |\n|---|---|---|\n");
    for (scenario, variant, f) in rows {
        let per: Vec<String> = f
            .activity
            .iter()
            .map(|(n, a)| format!("{n} {a:.1}"))
            .collect();
        s.push_str(&format!(
            "| {scenario} | {variant} | {} |\n",
            per.join(", ")
        ));
    }
    s.push_str("\nWhat each variant changes (docs/gnc-compare.yaml):\n\n");
    s.push_str("| variant | what | patches |\n|---|---|---|\n");
    for v in &cfg.config.variants {
        let mut patches: Vec<String> = Vec::new();
        for (file, list) in [("vehicle", &v.vehicle), ("mission", &v.mission)] {
            for p in list {
                patches.push(format!("{file} `{}` = `{}`", p.path, p.value));
            }
        }
        if patches.is_empty() {
            patches.push("none".into());
        }
        s.push_str(&format!(
            "| {} | {} | {} |\n",
            v.name,
            v.description,
            patches.join("; ")
        ));
    }
    s
}

/// The allocation section.
pub fn render_allocation(cfg: &Loaded, rows: &[saturation::Row]) -> String {
    let mut s = String::new();
    if let Some(c) = &cfg.config.allocation_saturation {
        s.push_str(&format!(
            "{} demands per geometry, seed {}; mean ‖Q E (T f − τ_d)‖ over the demands the \
             solver flagged saturated, and over the same demands for the reference \
             pseudo-inverse plus clamp (20)–(21):\n\n",
            c.demands, c.seed
        ));
    }
    s.push_str(
        "| geometry | solver | saturated | mean weighted error | pinv + clamp reference | \
         better than reference by > 1 % |\n|---|---|--:|--:|--:|--:|\n",
    );
    for r in rows {
        let st = &r.stats;
        s.push_str(&format!(
            "| {} | {} | {} of {} | {:.1} | {:.1} | {} |\n",
            r.geometry,
            r.solver,
            st.saturated,
            st.demands,
            st.mean_error,
            st.mean_error_pinv_clamp,
            st.strictly_better
        ));
    }
    s
}

/// `doc` with the text between the markers of section `name` replaced by `content`.
pub fn splice(doc: &str, name: &str, content: &str) -> Result<String, String> {
    let (b, e) = (begin(name), end(name));
    let i = doc.find(&b).ok_or_else(|| format!("no `{b}` marker"))?;
    let j = doc[i..]
        .find(&e)
        .map(|j| i + j)
        .ok_or_else(|| format!("no `{e}` marker after `{b}`"))?;
    Ok(format!(
        "{}{b}\n{}{e}{}",
        &doc[..i],
        content,
        &doc[j + e.len()..]
    ))
}

/// The text between the markers of section `name`.
pub fn section<'a>(doc: &'a str, name: &str) -> Result<&'a str, String> {
    let (b, e) = (begin(name), end(name));
    let i = doc.find(&b).ok_or_else(|| format!("no `{b}` marker"))? + b.len();
    let j = doc[i..]
        .find(&e)
        .ok_or_else(|| format!("no `{e}` marker after `{b}`"))?;
    Ok(&doc[i..i + j])
}

/// The first two cells of the rows of the first table in `text` (below its header).
pub fn first_table_keys(text: &str) -> Vec<(String, String)> {
    text.lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .filter_map(|l| {
            let mut cells = l.split('|').skip(1).map(str::trim);
            Some((cells.next()?.to_string(), cells.next()?.to_string()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splice_replaces_only_between_the_markers() {
        let doc = "intro\n<!-- gnc-compare:flights begin -->\nold\n<!-- gnc-compare:flights end -->\noutro\n";
        let out = splice(doc, FLIGHTS, "new\n").unwrap();
        assert_eq!(
            out,
            "intro\n<!-- gnc-compare:flights begin -->\nnew\n<!-- gnc-compare:flights end -->\noutro\n"
        );
        assert_eq!(section(&out, FLIGHTS).unwrap(), "\nnew\n");
        assert_eq!(
            splice("no markers", ALLOCATION, "x").unwrap_err(),
            "no `<!-- gnc-compare:allocation begin -->` marker"
        );
    }

    #[test]
    fn table_keys_are_the_first_two_cells_of_the_first_table() {
        let text = "\n| a | b | c |\n|---|---|---|\n| AS5M062 | paper | 1 |\n| X | ilos | 2 |\n\n| other | table |\n|---|---|\n| no | no |\n";
        assert_eq!(
            first_table_keys(text),
            vec![
                ("AS5M062".to_string(), "paper".to_string()),
                ("X".to_string(), "ilos".to_string())
            ]
        );
    }
}
