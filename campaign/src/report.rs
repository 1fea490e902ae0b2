//! The campaign report, `DIR/report.html`: one offline page (no script, no network) with the
//! outcome rates and their 95 % confidence intervals, the distribution of each key metric,
//! and the worst runs, each with the one command that replays it.
//!
//! - **Rates**: each outcome's count over the recorded runs, with the Wilson score interval
//!   at 95 % (z = 1.959964), which stays inside [0, 1] and is honest at 0 and at n.
//! - **Distributions**: for each metric of [`KEY_METRICS`] that the records carry: n, mean,
//!   min, the 5th, 50th and 95th percentiles (linear interpolation between order statistics)
//!   and max, and a 20-bin histogram drawn as SVG.
//! - **Worst runs**: the runs that did not complete first (crashed, timed out, error,
//!   failed, emergency, aborted, in that order of badness), then the completed runs by the
//!   true cross-track RMS, worst first; at most [`WORST`], each with its parameters and
//!   `seahelm campaign replay FILE INDEX --out replay/INDEX`.

use crate::record::{outcome, RunRecord};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The report's file name in the campaign folder.
pub const REPORT: &str = "report.html";

/// The metrics whose distributions the report draws, in this order, where the records have
/// them.
pub const KEY_METRICS: [&str; 6] = [
    "cross_track_true_rms_m",
    "depth_error_true_rms_m",
    "max_depth_m",
    "min_altitude_m",
    "distance_m",
    "sim_time_s",
];

/// Most runs listed as the worst.
pub const WORST: usize = 10;

/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `k` successes in `n` trials at 95 %: `(low, high)`.
pub fn wilson(k: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The `q` quantile (0..=1) of sorted `v`, interpolating linearly between order statistics.
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    match v.get(i + 1) {
        Some(next) => v[i] + f * (next - v[i]),
        None => v[i],
    }
}

/// How bad an outcome is: lower is worse.
pub(crate) fn badness(o: &str) -> u8 {
    match o {
        outcome::CRASHED => 0,
        outcome::TIMED_OUT => 1,
        outcome::ERROR => 2,
        "failed" => 3,
        "emergency" => 4,
        "aborted" => 5,
        "completed" => 7,
        _ => 6,
    }
}

use seahelm_common::markup::escape as esc;

/// A number as a person reads it: 4 significant digits, no float noise.
pub fn num(x: f64) -> String {
    seahelm_common::human::sig(x, 4)
}

/// A 20-bin histogram of `v` (sorted) as an inline SVG, 320 × 90 px.
fn histogram(v: &[f64]) -> String {
    const BINS: usize = 20;
    let (lo, hi) = (v[0], v[v.len() - 1]);
    let width = if hi > lo {
        (hi - lo) / BINS as f64
    } else {
        1.0
    };
    let mut counts = [0usize; BINS];
    for &x in v {
        let b = (((x - lo) / width) as usize).min(BINS - 1);
        counts[b] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let mut svg = String::from(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="320" height="90" viewBox="0 0 320 90" role="img">"#,
    );
    for (i, &c) in counts.iter().enumerate() {
        let h = 70.0 * c as f64 / top;
        let _ = write!(
            svg,
            r##"<rect x="{}" y="{:.1}" width="14" height="{h:.1}" fill="#3b6ea8"><title>{}–{}: {c}</title></rect>"##,
            i * 16,
            72.0 - h,
            num(lo + i as f64 * width),
            num(lo + (i + 1) as f64 * width)
        );
    }
    let _ = write!(
        svg,
        r##"<text x="0" y="86" font-size="11">{}</text><text x="320" y="86" font-size="11" text-anchor="end">{}</text></svg>"##,
        num(lo),
        num(hi)
    );
    svg
}

/// The report of `records` (by index) of the campaign in `campaign_file`, which has `runs`
/// runs and the parameters `parameters`.
pub fn html(
    campaign_file: &str,
    runs: u64,
    parameters: &[String],
    records: &BTreeMap<u64, RunRecord>,
) -> String {
    let n = records.len() as u64;
    let mut h = String::new();
    let _ = write!(
        h,
        r#"<!doctype html><html lang="en"><head><meta charset="utf-8"><title>Campaign {file}</title>
<style>body{{font:15px/1.45 system-ui,sans-serif;margin:2em auto;max-width:1100px;padding:0 1em;color:#222}}
table{{border-collapse:collapse;margin:0.5em 0 1.5em}}td,th{{border-bottom:1px solid #ddd;padding:0.3em 0.8em;text-align:right}}
th{{background:#f4f4f4}}td:first-child,th:first-child{{text-align:left}}code{{font-size:13px;background:#f4f4f4;padding:0 0.3em}}</style></head><body>
<h1>Campaign <code>{file}</code></h1>
<p>{n} of {runs} runs recorded.</p>
<h2>Outcomes</h2>
<table><tr><th>outcome</th><th>runs</th><th>rate</th><th>95 % interval (Wilson)</th></tr>
"#,
        file = esc(campaign_file)
    );
    let mut outcomes: BTreeMap<&str, u64> = BTreeMap::new();
    for r in records.values() {
        *outcomes.entry(r.outcome.as_str()).or_default() += 1;
    }
    let mut by_badness: Vec<(&str, u64)> = outcomes.into_iter().collect();
    by_badness.sort_by_key(|&(o, _)| (std::cmp::Reverse(badness(o)), o));
    for (o, k) in by_badness {
        let (lo, hi) = wilson(k, n);
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{k}</td><td>{:.1} %</td><td>{:.1} – {:.1} %</td></tr>",
            esc(o),
            100.0 * k as f64 / n.max(1) as f64,
            100.0 * lo,
            100.0 * hi
        );
    }
    h.push_str("</table>\n<h2>Key metrics</h2>\n<table><tr><th>metric</th><th>n</th><th>mean</th><th>min</th><th>p5</th><th>median</th><th>p95</th><th>max</th><th>distribution</th></tr>\n");
    for m in KEY_METRICS {
        let mut v: Vec<f64> = records
            .values()
            .filter_map(|r| r.metrics.get(m).copied().flatten())
            .filter(|x| x.is_finite())
            .collect();
        if v.is_empty() {
            continue;
        }
        v.sort_by(f64::total_cmp);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let _ = writeln!(
            h,
            "<tr><td>{m}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            v.len(),
            num(mean),
            num(v[0]),
            num(quantile(&v, 0.05)),
            num(quantile(&v, 0.5)),
            num(quantile(&v, 0.95)),
            num(v[v.len() - 1]),
            histogram(&v)
        );
    }
    h.push_str("</table>\n<h2>Worst runs</h2>\n<table><tr><th>run</th><th>outcome</th><th>cross_track_true_rms_m</th>");
    for p in parameters {
        let _ = write!(h, "<th>{}</th>", esc(p));
    }
    h.push_str("<th>replay</th></tr>\n");
    for r in worst(records) {
        let xt = r
            .metrics
            .get("cross_track_true_rms_m")
            .copied()
            .flatten()
            .map_or("—".to_string(), num);
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{xt}</td>",
            r.index,
            esc(&r.outcome)
        );
        for p in parameters {
            let v = r.params.get(p).map_or(String::new(), |v| match v {
                serde_json::Value::Number(x) => x.as_f64().map_or(x.to_string(), num),
                serde_json::Value::String(s) => s.clone(),
                other => other.to_string(),
            });
            let _ = write!(h, "<td>{}</td>", esc(&v));
        }
        let _ = writeln!(
            h,
            "<td><code>{}</code></td></tr>",
            esc(&replay_command(campaign_file, r.index))
        );
    }
    h.push_str("</table>\n</body></html>\n");
    h
}

/// The command that replays run `index` of `campaign_file` with full telemetry.
pub fn replay_command(campaign_file: &str, index: u64) -> String {
    format!("seahelm campaign replay {campaign_file} {index} --out replay/{index}")
}

/// The worst runs, worst first (see the module documentation), at most [`WORST`].
pub fn worst(records: &BTreeMap<u64, RunRecord>) -> Vec<&RunRecord> {
    let mut all: Vec<&RunRecord> = records.values().collect();
    let xt = |r: &RunRecord| {
        r.metrics
            .get("cross_track_true_rms_m")
            .copied()
            .flatten()
            .unwrap_or(f64::INFINITY)
    };
    all.sort_by(|a, b| {
        badness(&a.outcome)
            .cmp(&badness(&b.outcome))
            .then(xt(b).total_cmp(&xt(a)))
            .then(a.index.cmp(&b.index))
    });
    all.truncate(WORST);
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wilson_interval_matches_worked_values() {
        // 8 of 10: p = 0.8, interval 0.4902 … 0.9433 (Wilson, z = 1.96).
        let (lo, hi) = wilson(8, 10);
        assert!(
            (lo - 0.490_16).abs() < 1e-4 && (hi - 0.943_32).abs() < 1e-4,
            "{lo} {hi}"
        );
        // 0 of 20: from 0 to 0.1611; 20 of 20: from 0.8389 to 1.
        let (lo, hi) = wilson(0, 20);
        assert!(lo == 0.0 && (hi - 0.161_13).abs() < 1e-4, "{hi}");
        let (lo, hi) = wilson(20, 20);
        assert!((lo - 0.838_87).abs() < 1e-4 && hi == 1.0, "{lo}");
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 5.0);
        // 0.05 × 4 = 0.2 of the way from 1 to 2.
        assert!((quantile(&v, 0.05) - 1.2).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
    }

    fn record(index: u64, outcome: &str, xt: Option<f64>) -> RunRecord {
        RunRecord {
            index,
            seed: index,
            params: serde_json::Map::new(),
            outcome: outcome.into(),
            exit: None,
            stderr_tail: None,
            metrics: [("cross_track_true_rms_m".to_string(), xt)].into(),
            wall_time_s: 1.0,
        }
    }

    #[test]
    fn the_worst_runs_are_the_failures_first_then_the_largest_cross_track() {
        let records: BTreeMap<u64, RunRecord> = [
            record(0, "completed", Some(1.0)),
            record(1, "completed", Some(9.0)),
            record(2, "emergency", Some(0.5)),
            record(3, outcome::CRASHED, None),
            record(4, "completed", Some(4.0)),
        ]
        .into_iter()
        .map(|r| (r.index, r))
        .collect();
        let order: Vec<u64> = worst(&records).iter().map(|r| r.index).collect();
        assert_eq!(order, [3, 2, 1, 4, 0]);
        let page = html("c.yaml", 6, &[], &records);
        assert!(page.contains("5 of 6 runs recorded"));
        assert!(page.contains("seahelm campaign replay c.yaml 3 --out replay/3"));
        // 3 of 5 completed: 60.0 %, Wilson 23.1 – 88.2 %.
        assert!(
            page.contains("<td>completed</td><td>3</td><td>60.0 %</td><td>23.1 – 88.2 %</td>"),
            "{page}"
        );
        assert!(page.contains("<svg"), "a histogram");
    }

    #[test]
    fn numbers_read_without_float_noise() {
        assert_eq!(num(1696.3000000000002), "1696");
        assert_eq!(num(8.640000001), "8.64");
        assert_eq!(num(0.25), "0.25");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "—");
    }
}
