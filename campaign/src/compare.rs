//! Paired comparison of two entries of a campaign's `pair` axis: the runs of each pair fly
//! the same draws and the same flight seed ([`Campaign::draw_index`]), one with the
//! baseline (the axis's first entry) and one with the candidate (its second), so each pair's
//! difference is the candidate's alone.
//!
//! - **Outcomes**: each side's completed count, and the pairs where the candidate's outcome
//!   is worse or better than the baseline's (crashed < timed out < error < failed <
//!   emergency < aborted < completed).
//! - **Metrics**: over the pairs both completed, for each metric of [`COMPARED`] the mean of
//!   each side, the mean paired difference d̄ = mean(candidate − baseline), and its 95 %
//!   confidence interval d̄ ± t(0.975, n − 1)·s_d/√n (Student's t, s_d the sample standard
//!   deviation of the differences). The candidate is *better* or *worse* where the interval
//!   excludes 0 on the metric's better or worse side, *identical* where every difference is
//!   exactly 0, else *no clear difference*.

use crate::record::RunRecord;
use crate::report::badness;
use crate::Campaign;
use serde::Serialize;
use std::collections::BTreeMap;

/// Which way a metric is better.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Better {
    Lower,
    Higher,
}

/// The metrics compared, with the way each is better.
pub const COMPARED: [(&str, Better); 7] = [
    ("cross_track_true_rms_m", Better::Lower),
    ("cross_track_true_max_m", Better::Lower),
    ("depth_error_true_rms_m", Better::Lower),
    ("heading_error_rms_deg", Better::Lower),
    ("min_altitude_m", Better::Higher),
    ("distance_m", Better::Lower),
    ("sim_time_s", Better::Lower),
];

/// What a metric's paired differences say of the candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The 95 % interval of the mean difference excludes 0 on the better side.
    Better,
    /// The 95 % interval excludes 0 on the worse side.
    Worse,
    /// The interval holds 0.
    NoClearDifference,
    /// Every difference is exactly 0.
    Identical,
    /// Fewer than two pairs completed on both sides: no interval.
    TooFewPairs,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Better => "better",
            Verdict::Worse => "worse",
            Verdict::NoClearDifference => "no clear difference",
            Verdict::Identical => "identical",
            Verdict::TooFewPairs => "too few pairs",
        }
    }
}

/// One metric's paired comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricComparison {
    pub metric: String,
    pub better: Better,
    /// Pairs where both sides completed and have the metric.
    pub pairs: u64,
    pub baseline_mean: f64,
    pub candidate_mean: f64,
    /// Mean of candidate − baseline.
    pub mean_difference: f64,
    /// The 95 % confidence interval of the mean difference; `None` below two pairs.
    pub interval: Option<(f64, f64)>,
    pub verdict: Verdict,
}

/// One pair: the draw index both runs share and the two runs' indices.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Pair {
    pub draw: u64,
    pub baseline: u64,
    pub candidate: u64,
    pub baseline_outcome: String,
    pub candidate_outcome: String,
}

/// The comparison of a campaign's two `pair` entries.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Pairs with both runs recorded.
    pub pairs: u64,
    pub baseline_completed: u64,
    pub candidate_completed: u64,
    /// The pairs whose candidate run ended worse than its baseline run.
    pub candidate_worse: Vec<Pair>,
    /// The pairs whose candidate run ended better.
    pub candidate_better: Vec<Pair>,
    pub metrics: Vec<MetricComparison>,
}

/// The two-sided 95 % quantile of Student's t with `dof` degrees of freedom, t(0.975, dof):
/// the root of F(t) = 0.975 by bisection, F from the regularized incomplete beta function.
pub fn t95(dof: u64) -> f64 {
    let nu = dof.max(1) as f64;
    // F(t) = 1 − ½ I_{ν/(ν+t²)}(ν/2, ½) for t ≥ 0.
    // ln B(ν/2, ½) = ln Γ(ν/2) + ln Γ(½) − ln Γ((ν+1)/2).
    let dof = dof.max(1);
    let ln_beta = ln_gamma_half(dof) + ln_gamma_half(1) - ln_gamma_half(dof + 1);
    let cdf = |t: f64| 1.0 - 0.5 * incomplete_beta(nu / (nu + t * t), nu / 2.0, 0.5, ln_beta);
    let (mut lo, mut hi) = (0.0_f64, 1000.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if cdf(mid) < 0.975 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// ln Γ(k/2) for a positive integer k, exactly by Γ(½) = √π, Γ(1) = 1, Γ(x + 1) = x Γ(x).
fn ln_gamma_half(k: u64) -> f64 {
    let (mut x, mut acc) = if k.is_multiple_of(2) {
        (1.0, 0.0)
    } else {
        (0.5, 0.5 * std::f64::consts::PI.ln())
    };
    while x < k as f64 / 2.0 - 0.25 {
        acc += x.ln();
        x += 1.0;
    }
    acc
}

/// I_x(a, b), `ln_beta` = ln B(a, b), by its continued fraction (modified Lentz), using
/// the symmetry I_x(a, b) = 1 − I_{1−x}(b, a) where the fraction converges slowly.
fn incomplete_beta(x: f64, a: f64, b: f64, ln_beta: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front = |x: f64, a: f64, b: f64| (a * x.ln() + b * (1.0 - x).ln() - ln_beta).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front(x, a, b) * fraction(x, a, b) / a
    } else {
        1.0 - front(x, a, b) * fraction(1.0 - x, b, a) / b
    }
}

fn fraction(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
    let mut h = d;
    for m in 1..=1000 {
        let m = m as f64;
        let even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        d = 1.0 / guard(1.0 + even * d);
        c = guard(1.0 + even / c);
        h *= d * c;
        let odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
        d = 1.0 / guard(1.0 + odd * d);
        c = guard(1.0 + odd / c);
        let step = d * c;
        h *= step;
        if (step - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// The paired comparison of `records` of campaign `c` along its `pair` axis: entry 0 is the
/// baseline, entry 1 the candidate. `None` when the campaign has no `pair` axis.
pub fn compare(c: &Campaign, records: &BTreeMap<u64, RunRecord>) -> Option<Comparison> {
    let axis = c.pair?;
    let mut sides: BTreeMap<u64, [Option<&RunRecord>; 2]> = BTreeMap::new();
    for (&i, r) in records {
        let entry = c.cell(i)[axis];
        if entry < 2 {
            sides.entry(c.draw_index(i)).or_default()[entry] = Some(r);
        }
    }
    let pairs: Vec<(u64, &RunRecord, &RunRecord)> = sides
        .into_iter()
        .filter_map(|(d, [a, b])| Some((d, a?, b?)))
        .collect();
    let pair = |&(draw, a, b): &(u64, &RunRecord, &RunRecord)| Pair {
        draw,
        baseline: a.index,
        candidate: b.index,
        baseline_outcome: a.outcome.clone(),
        candidate_outcome: b.outcome.clone(),
    };
    let completed = |r: &RunRecord| r.outcome == "completed";
    let both: Vec<&(u64, &RunRecord, &RunRecord)> = pairs
        .iter()
        .filter(|(_, a, b)| completed(a) && completed(b))
        .collect();
    let metrics = COMPARED
        .iter()
        .filter_map(|&(name, better)| {
            let values: Vec<(f64, f64)> = both
                .iter()
                .filter_map(|(_, a, b)| {
                    let x = a.metrics.get(name).copied().flatten()?;
                    let y = b.metrics.get(name).copied().flatten()?;
                    (x.is_finite() && y.is_finite()).then_some((x, y))
                })
                .collect();
            (!values.is_empty()).then(|| metric(name, better, &values))
        })
        .collect();
    Some(Comparison {
        pairs: pairs.len() as u64,
        baseline_completed: pairs.iter().filter(|(_, a, _)| completed(a)).count() as u64,
        candidate_completed: pairs.iter().filter(|(_, _, b)| completed(b)).count() as u64,
        candidate_worse: pairs
            .iter()
            .filter(|(_, a, b)| badness(&b.outcome) < badness(&a.outcome))
            .map(pair)
            .collect(),
        candidate_better: pairs
            .iter()
            .filter(|(_, a, b)| badness(&b.outcome) > badness(&a.outcome))
            .map(pair)
            .collect(),
        metrics,
    })
}

/// The comparison of one metric over `(baseline, candidate)` values of the pairs.
pub fn metric(name: &str, better: Better, values: &[(f64, f64)]) -> MetricComparison {
    let n = values.len() as f64;
    let mean = |f: &dyn Fn(&(f64, f64)) -> f64| values.iter().map(f).sum::<f64>() / n;
    let baseline_mean = mean(&|v| v.0);
    let candidate_mean = mean(&|v| v.1);
    let d = mean(&|v| v.1 - v.0);
    let identical = values.iter().all(|v| v.1 == v.0);
    let interval = (values.len() >= 2).then(|| {
        let var = values.iter().map(|v| (v.1 - v.0 - d).powi(2)).sum::<f64>() / (n - 1.0);
        let half = t95(values.len() as u64 - 1) * (var / n).sqrt();
        (d - half, d + half)
    });
    let verdict = match interval {
        _ if identical => Verdict::Identical,
        None => Verdict::TooFewPairs,
        Some((lo, hi)) if lo > 0.0 || hi < 0.0 => {
            let higher = lo > 0.0;
            if higher == (better == Better::Higher) {
                Verdict::Better
            } else {
                Verdict::Worse
            }
        }
        Some(_) => Verdict::NoClearDifference,
    };
    MetricComparison {
        metric: name.to_string(),
        better,
        pairs: values.len() as u64,
        baseline_mean,
        candidate_mean,
        mean_difference: d,
        interval,
        verdict,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Student's t quantiles t(0.975, ν) as printed in standard tables (e.g. NIST/SEMATECH
    /// e-Handbook, Table 1.3.6.7.2), to their 3 decimals, and the closed forms of ν = 1, 2.
    #[test]
    fn t_quantiles_match_the_tables() {
        let cases = [
            (1, 12.706),
            (2, 4.303),
            (3, 3.182),
            (4, 2.776),
            (9, 2.262),
            (19, 2.093),
            (29, 2.045),
            (100, 1.984),
        ];
        for (dof, table) in cases {
            let t = t95(dof);
            assert!((t - table).abs() < 6e-4, "ν = {dof}: {t} vs {table}");
        }
        // ν = 1: tan(π·0.475); ν = 2: (2p − 1)/√(2p(1 − p)) at p = 0.975.
        let one = (std::f64::consts::PI * 0.475).tan();
        assert!((t95(1) - one).abs() < 1e-9, "{} vs {one}", t95(1));
        let two = 0.95 / (2.0 * 0.975 * 0.025_f64).sqrt();
        assert!((t95(2) - two).abs() < 1e-9, "{} vs {two}", t95(2));
        // Large ν tends to the normal quantile.
        assert!((t95(100_000) - 1.959_964).abs() < 1e-4);
    }

    /// Differences 1, 2, 3 (worked by hand): d̄ = 2, s_d = 1, half-width t(0.975, 2)/√3.
    #[test]
    fn the_interval_of_three_pairs_is_worked_by_hand() {
        let m = metric(
            "cross_track_true_rms_m",
            Better::Lower,
            &[(10.0, 11.0), (10.0, 12.0), (10.0, 13.0)],
        );
        assert_eq!(m.mean_difference, 2.0);
        assert_eq!(m.baseline_mean, 10.0);
        assert_eq!(m.candidate_mean, 12.0);
        let half = 4.302_652_729_911_275 / 3f64.sqrt();
        let (lo, hi) = m.interval.unwrap();
        assert!((lo - (2.0 - half)).abs() < 1e-9 && (hi - (2.0 + half)).abs() < 1e-9);
        // 2 − 2.484 < 0: the interval holds 0.
        assert_eq!(m.verdict, Verdict::NoClearDifference);
        // Tighter differences exclude 0: larger cross-track is worse, larger altitude better.
        let close = [(10.0, 12.0), (10.0, 12.1), (10.0, 11.9)];
        assert_eq!(metric("x", Better::Lower, &close).verdict, Verdict::Worse);
        assert_eq!(metric("x", Better::Higher, &close).verdict, Verdict::Better);
        assert_eq!(
            metric("x", Better::Lower, &[(1.0, 1.0), (2.0, 2.0)]).verdict,
            Verdict::Identical
        );
        assert_eq!(
            metric("x", Better::Lower, &[(1.0, 2.0)]).verdict,
            Verdict::TooFewPairs
        );
    }
}
