//! Whole-mission figures for `summary.json`, accumulated tick by tick without allocation.
//! [`comparison`]: the steady-state figures of docs/GNC.md's comparison.

pub mod comparison;

use seahelm_gnc::angle::wrap_pi;
use serde::Serialize;

/// `metrics` of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of the cross-track error over the ticks where horizontal guidance reported one, m.
    pub cross_track_rms_m: f64,
    /// Largest |cross-track error|, m.
    pub cross_track_max_m: f64,
    /// RMS of the depth error d̄ of (2) while vertical guidance ran, m.
    pub depth_error_rms_m: f64,
    /// RMS of the wrapped heading error ψ_d − ψ̂ while a heading demand was active, deg.
    pub heading_error_rms_deg: f64,
    /// Smallest true altitude above the seabed, m.
    pub min_altitude_m: f64,
    /// Largest true depth, m.
    pub max_depth_m: f64,
    /// Horizontal distance travelled (true track), m.
    pub distance_m: f64,
}

/// Running sums behind [`Metrics`].
#[derive(Debug, Clone, Copy)]
pub struct MetricsAccumulator {
    xt_sq: f64,
    xt_n: u64,
    xt_max: f64,
    depth_sq: f64,
    depth_n: u64,
    heading_sq: f64,
    heading_n: u64,
    min_alt: f64,
    max_depth: f64,
    distance: f64,
    last_ne: Option<[f64; 2]>,
}

impl Default for MetricsAccumulator {
    fn default() -> Self {
        MetricsAccumulator {
            xt_sq: 0.0,
            xt_n: 0,
            xt_max: 0.0,
            depth_sq: 0.0,
            depth_n: 0,
            heading_sq: 0.0,
            heading_n: 0,
            min_alt: f64::INFINITY,
            max_depth: 0.0,
            distance: 0.0,
            last_ne: None,
        }
    }
}

/// One tick's worth of inputs to the metrics.
#[derive(Debug, Clone, Copy)]
pub struct MetricsSample {
    pub cross_track_m: Option<f64>,
    pub depth_error_m: Option<f64>,
    /// (demand, actual) heading, rad, when a heading demand is active.
    pub heading_rad: Option<(f64, f64)>,
    pub true_ned_m: [f64; 3],
    pub true_altitude_m: f64,
}

impl MetricsAccumulator {
    pub fn add(&mut self, s: &MetricsSample) {
        if let Some(x) = s.cross_track_m.filter(|x| x.is_finite()) {
            self.xt_sq += x * x;
            self.xt_n += 1;
            self.xt_max = self.xt_max.max(x.abs());
        }
        if let Some(d) = s.depth_error_m.filter(|d| d.is_finite()) {
            self.depth_sq += d * d;
            self.depth_n += 1;
        }
        if let Some((want, got)) = s.heading_rad {
            let e = wrap_pi(want - got).to_degrees();
            if e.is_finite() {
                self.heading_sq += e * e;
                self.heading_n += 1;
            }
        }
        if s.true_altitude_m.is_finite() {
            self.min_alt = self.min_alt.min(s.true_altitude_m);
        }
        self.max_depth = self.max_depth.max(s.true_ned_m[2]);
        let ne = [s.true_ned_m[0], s.true_ned_m[1]];
        if let Some(last) = self.last_ne {
            self.distance += ((ne[0] - last[0]).powi(2) + (ne[1] - last[1]).powi(2)).sqrt();
        }
        self.last_ne = Some(ne);
    }

    pub fn finish(&self) -> Metrics {
        let rms = |sq: f64, n: u64| if n == 0 { 0.0 } else { (sq / n as f64).sqrt() };
        Metrics {
            cross_track_rms_m: rms(self.xt_sq, self.xt_n),
            cross_track_max_m: self.xt_max,
            depth_error_rms_m: rms(self.depth_sq, self.depth_n),
            heading_error_rms_deg: rms(self.heading_sq, self.heading_n),
            min_altitude_m: if self.min_alt.is_finite() {
                self.min_alt
            } else {
                0.0
            },
            max_depth_m: self.max_depth,
            distance_m: self.distance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(xt: f64, ne: [f64; 2], depth: f64) -> MetricsSample {
        MetricsSample {
            cross_track_m: Some(xt),
            depth_error_m: Some(xt / 2.0),
            heading_rad: Some((179f64.to_radians(), (-179f64).to_radians())),
            true_ned_m: [ne[0], ne[1], depth],
            true_altitude_m: 100.0 - depth,
        }
    }

    #[test]
    fn figures_on_worked_numbers() {
        let mut m = MetricsAccumulator::default();
        m.add(&sample(3.0, [0.0, 0.0], 10.0));
        m.add(&sample(-4.0, [3.0, 4.0], 30.0));
        let f = m.finish();
        // RMS of (3, −4) = √(25/2) = 3.5355; max |x| = 4; depth errors (1.5, −2) → 1.7678.
        assert!((f.cross_track_rms_m - 12.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(f.cross_track_max_m, 4.0);
        assert!((f.depth_error_rms_m - 3.125f64.sqrt()).abs() < 1e-12);
        // 179° − (−179°) wraps to −2°, not 358°.
        assert!((f.heading_error_rms_deg - 2.0).abs() < 1e-9);
        assert_eq!(
            (f.min_altitude_m, f.max_depth_m, f.distance_m),
            (70.0, 30.0, 5.0)
        );
    }
}
