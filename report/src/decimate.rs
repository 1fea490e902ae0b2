//! Decimation that keeps what an engineer looks for: the extremes.
//!
//! A figure is at most ~1000 px wide, so a 10-hour mission at 10 Hz (360 000 samples) is cut
//! to a few thousand points. Taking every k-th sample would drop a one-sample spike (a depth
//! excursion, a saturated fin) about (k−1)/k of the time. Instead each bucket of k samples
//! keeps its minimum and its maximum, in time order, so every local extreme survives and the
//! drawn envelope is exactly the data's.

/// Min/max-per-bucket decimation of one unbroken run of points (finite, in time order) to at
/// most `2 × buckets` points; the first and last points are always kept.
pub fn min_max(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    let buckets = buckets.max(1);
    if points.len() <= 2 * buckets {
        return points.to_vec();
    }
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for chunk in points.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    if out.first() != points.first() {
        out.insert(0, points[0]);
    }
    if out.last() != points.last() {
        out.push(points[points.len() - 1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_spike_sample_survives_decimation() {
        // 100 000 samples of a flat 10 m depth with one 30 m sample at index 61 237: a stride
        // of 25 would keep it only if 61 237 were a multiple of 25 (it is not).
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|i| (i as f64 * 0.1, if i == 61_237 { 30.0 } else { 10.0 }))
            .collect();
        let out = min_max(&pts, 2000);
        assert!(out.len() <= 4002, "{}", out.len());
        let spike = out.iter().find(|p| p.1 == 30.0).expect("the spike is kept");
        assert!((spike.0 - 6123.7).abs() < 1e-9);
        // Time order is kept.
        assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
        // A negative spike too.
        let pts: Vec<(f64, f64)> = (0..50_000)
            .map(|i| (i as f64, if i == 777 { -5.0 } else { 1.0 }))
            .collect();
        assert!(min_max(&pts, 1000).contains(&(777.0, -5.0)));
    }

    #[test]
    fn short_runs_are_untouched() {
        let pts = vec![(0.0, 1.0), (1.0, 2.0), (2.0, 0.5)];
        assert_eq!(min_max(&pts, 10), pts);
    }
}
