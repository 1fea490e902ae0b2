//! Whole-mission figures for `summary.json`, accumulated tick by tick without allocation.
//! [`comparison`]: the steady-state figures of docs/GNC.md's comparison.
//!
//! Steady pitch error (the asymmetry of paper Sec. 5.2, Fig. 19(a)): a
//! *steady window* starts when the pitch demand θ_d becomes active or leaves the band
//! ±[`STEADY_PITCH_BAND_DEG`] around the value it had when the current window started;
//! ticks count as steady once θ_d has stayed in that band for [`STEADY_PITCH_SETTLE_S`].
//! A window whose demand is ≥ +[`CLIMB_PITCH_MIN_DEG`] is an ascent (θ > 0 is nose up,
//! SNAME), ≤ −[`CLIMB_PITCH_MIN_DEG`] a descent; level windows are not counted. The error is
//! e_θ = θ_d − θ̂ in degrees, with θ̂ the navigation estimate the regulator sees: positive
//! when the vehicle pitches less nose-up than demanded.

pub mod comparison;

/// Signed distance of `p` ([north, east], m) from the line S→D, positive to starboard of the
/// line looking from S to D (the guidance's convention, gnc/track.rs); `None` when S = D.
pub fn cross_track_m(start: [f64; 2], destination: [f64; 2], p: [f64; 2]) -> Option<f64> {
    let (dn, de) = (destination[0] - start[0], destination[1] - start[1]);
    let len = dn.hypot(de);
    (len >= seahelm_gnc::track::MIN_TRACK_LENGTH_M)
        .then(|| (dn * (p[1] - start[1]) - de * (p[0] - start[0])) / len)
}

use seahelm_gnc::angle::wrap_pi;
use serde::Serialize;

/// `metrics` of `summary.json`. *Estimated* figures are what the guidance saw: errors of the
/// navigation estimate against the demand. *True* figures are errors of the vehicle's true
/// state (the simulator's) against the same demand; they are `null` where the truth is not
/// known (a real vehicle). Under dead reckoning the two can differ by the whole drift.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of the cross-track error the horizontal guidance reported (of the navigation
    /// estimate), over the ticks where it reported one, m. Same as
    /// `cross_track_estimated_rms_m`.
    pub cross_track_rms_m: f64,
    /// Largest |cross-track error| the guidance reported (of the estimate), m.
    pub cross_track_max_m: f64,
    /// RMS of the signed distance of the navigation estimate from the track line S→D of the
    /// safe goal, over the ticks where the guidance reported a cross-track error, m.
    pub cross_track_estimated_rms_m: f64,
    /// RMS of the signed distance of the true position from the same track line over the same
    /// ticks, m; null without truth.
    pub cross_track_true_rms_m: Option<f64>,
    /// Largest true |cross-track error|, m; null without truth.
    pub cross_track_true_max_m: Option<f64>,
    /// RMS of the depth error d̄ of (2) the vertical guidance reported, while it ran, m.
    pub depth_error_rms_m: f64,
    /// RMS of d_safe − d̂, the depth actually demanded (after the minimum-altitude saturation
    /// (6)) minus the navigation's depth, over the ticks where vertical guidance ran, m.
    pub depth_error_estimated_rms_m: f64,
    /// RMS of d_safe − d, the same demand minus the true depth, over the same ticks, m; null
    /// without truth.
    pub depth_error_true_rms_m: Option<f64>,
    /// RMS of the wrapped heading error ψ_d − ψ̂ while a heading demand was active, deg.
    pub heading_error_rms_deg: f64,
    /// Smallest true altitude above the seabed, m.
    pub min_altitude_m: f64,
    /// Largest true depth, m.
    pub max_depth_m: f64,
    /// Horizontal distance travelled (true track), m.
    pub distance_m: f64,
    /// Mean θ_d − θ̂ over the steady ticks of ascents, deg; null without one.
    pub steady_pitch_error_ascent_deg: Option<f64>,
    /// Mean θ_d − θ̂ over the steady ticks of descents, deg; null without one.
    pub steady_pitch_error_descent_deg: Option<f64>,
    /// Largest |mean θ_d − θ̂| of one steady ascent or descent window, deg; null without one.
    pub steady_pitch_error_worst_window_deg: Option<f64>,
}

/// Time θ_d must hold within its band before the pitch error counts as steady, s.
///
/// The slow pole of a PI pitch loop against the hydrostatic stiffness B·BG is
/// τ ≈ (K_p + B·BG)/K_i; on ALR (K_p = 1200 N·m/rad, B·BG = 483 N·m/rad,
/// K_i = 9.6 N·m/(rad·s)) τ = 175 s, and after a climb/dive reversal the integral has to move
/// ≈ 450 N·m of trim. 600 s ≈ 3.4 τ leaves ≈ 3 % of that transient, and is short against the
/// 1900–4500 s profiling legs of ALR4M130.
pub const STEADY_PITCH_SETTLE_S: f64 = 600.0;
/// Half-width of the band θ_d must stay in, deg.
pub const STEADY_PITCH_BAND_DEG: f64 = 0.5;
/// Smallest |θ_d| of an ascent or descent window, deg.
pub const CLIMB_PITCH_MIN_DEG: f64 = 5.0;

/// The running sums of one kind of steady window (ascent or descent).
#[derive(Debug, Clone, Copy, Default)]
struct Steady {
    sum: f64,
    n: u64,
}

impl Steady {
    fn mean(&self) -> Option<f64> {
        (self.n > 0).then(|| self.sum / self.n as f64)
    }
}

/// The pitch-demand window being tracked.
#[derive(Debug, Clone, Copy)]
struct PitchWindow {
    start_s: f64,
    anchor_deg: f64,
    sum: f64,
    n: u64,
}

/// Sum of squares of the finite samples of one error.
#[derive(Debug, Clone, Copy, Default)]
struct Rms {
    sq: f64,
    n: u64,
    max: f64,
}

impl Rms {
    fn add(&mut self, x: Option<f64>) {
        if let Some(x) = x.filter(|x| x.is_finite()) {
            self.sq += x * x;
            self.n += 1;
            self.max = self.max.max(x.abs());
        }
    }

    fn rms(&self) -> Option<f64> {
        (self.n > 0).then(|| (self.sq / self.n as f64).sqrt())
    }
}

/// Running sums behind [`Metrics`].
#[derive(Debug, Clone, Copy)]
pub struct MetricsAccumulator {
    xt_estimated: Rms,
    xt_true: Rms,
    depth_estimated: Rms,
    depth_true: Rms,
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
    pitch: SteadyPitch,
}

impl Default for MetricsAccumulator {
    fn default() -> Self {
        MetricsAccumulator {
            xt_estimated: Rms::default(),
            xt_true: Rms::default(),
            depth_estimated: Rms::default(),
            depth_true: Rms::default(),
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
            pitch: SteadyPitch::default(),
        }
    }
}

/// One tick's worth of inputs to the metrics.
#[derive(Debug, Clone, Copy)]
pub struct MetricsSample {
    /// Mission time, s.
    pub t_s: f64,
    /// Cross-track error the guidance reported, m.
    pub cross_track_m: Option<f64>,
    /// Signed distance of the estimate and of the true position from the track line, m,
    /// on the ticks the guidance reported a cross-track error ([`cross_track_m`]).
    pub cross_track_estimated_m: Option<f64>,
    pub cross_track_true_m: Option<f64>,
    /// Depth error d̄ the vertical guidance reported, m.
    pub depth_error_m: Option<f64>,
    /// d_safe − d̂ and d_safe − d (true), m, on the ticks vertical guidance ran.
    pub depth_error_estimated_m: Option<f64>,
    pub depth_error_true_m: Option<f64>,
    /// (demand, actual) heading, rad, when a heading demand is active.
    pub heading_rad: Option<(f64, f64)>,
    /// (demand, estimate) pitch, rad, when a pitch demand is active.
    pub pitch_rad: Option<(f64, f64)>,
    pub true_ned_m: [f64; 3],
    pub true_altitude_m: f64,
}

impl MetricsAccumulator {
    pub fn add(&mut self, s: &MetricsSample) {
        self.xt_estimated.add(s.cross_track_estimated_m);
        self.xt_true.add(s.cross_track_true_m);
        self.depth_estimated.add(s.depth_error_estimated_m);
        self.depth_true.add(s.depth_error_true_m);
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
        self.pitch.add(s.t_s, s.pitch_rad);
    }

    pub fn finish(&self) -> Metrics {
        let rms = |sq: f64, n: u64| if n == 0 { 0.0 } else { (sq / n as f64).sqrt() };
        let pitch = self.pitch.figures();
        Metrics {
            cross_track_rms_m: rms(self.xt_sq, self.xt_n),
            cross_track_max_m: self.xt_max,
            cross_track_estimated_rms_m: self.xt_estimated.rms().unwrap_or(0.0),
            cross_track_true_rms_m: self.xt_true.rms(),
            cross_track_true_max_m: self.xt_true.rms().map(|_| self.xt_true.max),
            depth_error_rms_m: rms(self.depth_sq, self.depth_n),
            depth_error_estimated_rms_m: self.depth_estimated.rms().unwrap_or(0.0),
            depth_error_true_rms_m: self.depth_true.rms(),
            heading_error_rms_deg: rms(self.heading_sq, self.heading_n),
            min_altitude_m: if self.min_alt.is_finite() {
                self.min_alt
            } else {
                0.0
            },
            max_depth_m: self.max_depth,
            distance_m: self.distance,
            steady_pitch_error_ascent_deg: pitch.ascent_deg,
            steady_pitch_error_descent_deg: pitch.descent_deg,
            steady_pitch_error_worst_window_deg: pitch.worst_window_deg,
        }
    }
}

/// The steady pitch error of the module doc, accumulated tick by tick; shared by
/// `summary.json` and docs/GNC.md's comparison.
#[derive(Debug, Clone, Copy, Default)]
pub struct SteadyPitch {
    ascent: Steady,
    descent: Steady,
    window: Option<PitchWindow>,
    worst_window: Option<f64>,
}

/// What [`SteadyPitch`] reports, deg; `None` without a steady tick of that kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyPitchFigures {
    /// Mean θ_d − θ̂ over the steady ticks of ascents.
    pub ascent_deg: Option<f64>,
    /// Mean θ_d − θ̂ over the steady ticks of descents.
    pub descent_deg: Option<f64>,
    /// Largest |mean θ_d − θ̂| of one steady window.
    pub worst_window_deg: Option<f64>,
}

impl SteadyPitch {
    /// One tick: mission time, s, and (θ_d, θ̂), rad, when a pitch demand is active.
    pub fn add(&mut self, t: f64, pitch: Option<(f64, f64)>) {
        let Some((want, got)) = pitch.filter(|(w, g)| w.is_finite() && g.is_finite()) else {
            self.close_window();
            return;
        };
        let (want, e) = (want.to_degrees(), wrap_pi(want - got).to_degrees());
        match self.window {
            Some(w) if (want - w.anchor_deg).abs() <= STEADY_PITCH_BAND_DEG => {}
            _ => {
                self.close_window();
                self.window = Some(PitchWindow {
                    start_s: t,
                    anchor_deg: want,
                    sum: 0.0,
                    n: 0,
                });
            }
        }
        let Some(w) = self.window.as_mut() else {
            return;
        };
        if t - w.start_s < STEADY_PITCH_SETTLE_S || w.anchor_deg.abs() < CLIMB_PITCH_MIN_DEG {
            return;
        }
        w.sum += e;
        w.n += 1;
        let kind = if w.anchor_deg > 0.0 {
            &mut self.ascent
        } else {
            &mut self.descent
        };
        kind.sum += e;
        kind.n += 1;
    }

    fn close_window(&mut self) {
        if let Some(w) = self.window.take().filter(|w| w.n > 0) {
            let m = (w.sum / w.n as f64).abs();
            self.worst_window = Some(self.worst_window.map_or(m, |x| x.max(m)));
        }
    }

    /// The figures so far; the open window counts too (it is not closed by this).
    pub fn figures(&self) -> SteadyPitchFigures {
        let mut copy = *self;
        copy.close_window();
        SteadyPitchFigures {
            ascent_deg: self.ascent.mean(),
            descent_deg: self.descent.mean(),
            worst_window_deg: copy.worst_window,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(xt: f64, ne: [f64; 2], depth: f64) -> MetricsSample {
        MetricsSample {
            t_s: 0.0,
            pitch_rad: None,
            cross_track_m: Some(xt),
            cross_track_estimated_m: Some(xt),
            cross_track_true_m: None,
            depth_error_m: Some(xt / 2.0),
            depth_error_estimated_m: Some(xt / 2.0),
            depth_error_true_m: None,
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

    fn pitch(t_s: f64, want_deg: f64, got_deg: f64) -> MetricsSample {
        MetricsSample {
            t_s,
            pitch_rad: Some((want_deg.to_radians(), got_deg.to_radians())),
            ..sample(0.0, [0.0, 0.0], 0.0)
        }
    }

    #[test]
    fn steady_pitch_error_counts_only_settled_climbs_on_worked_numbers() {
        assert_eq!(
            STEADY_PITCH_SETTLE_S, 600.0,
            "the sample counts below assume 600 s"
        );
        let mut m = MetricsAccumulator::default();
        // Ascent θ_d = 30°, 1 Hz for 800 s; θ̂ = 20° while settling (t < 600 s: not counted),
        // then 29° (e = +1°) for t = 600..=799: 200 samples of +1°.
        for k in 0..800 {
            let t = k as f64;
            m.add(&pitch(t, 30.0, if t < 600.0 { 20.0 } else { 29.0 }));
        }
        // A demand wobble inside the ±0.5° band does not restart the window: 30.4° at 800 s,
        // θ̂ = 29.4 → e = +1°, one more steady sample.
        m.add(&pitch(800.0, 30.4, 29.4));
        // Level (θ_d = 1°) for 300 s: never counted.
        for k in 0..300 {
            m.add(&pitch(801.0 + k as f64, 1.0, -5.0));
        }
        // Descent θ_d = −30° from 1101 s for 700 s: steady from 1701 s (100 samples),
        // θ̂ = −27° → e = −3°.
        for k in 0..700 {
            m.add(&pitch(1101.0 + k as f64, -30.0, -27.0));
        }
        // Pitch demand inactive: closes the window.
        m.add(&MetricsSample {
            pitch_rad: None,
            ..pitch(1801.0, 0.0, 0.0)
        });
        // A second, shorter ascent that never settles adds nothing.
        for k in 0..500 {
            m.add(&pitch(1802.0 + k as f64, 30.0, 0.0));
        }
        let f = m.finish();
        assert!((f.steady_pitch_error_ascent_deg.unwrap() - 1.0).abs() < 1e-9);
        assert!((f.steady_pitch_error_descent_deg.unwrap() + 3.0).abs() < 1e-9);
        assert!((f.steady_pitch_error_worst_window_deg.unwrap() - 3.0).abs() < 1e-9);
    }

    #[test]
    fn cross_track_is_signed_to_starboard_of_the_line() {
        // Track north-east from (0, 0) to (30, 40), length 50: P = (0, 50) lies to starboard
        // at (30·50 − 40·0)/50 = 30 m; P = (30, 0) to port at (30·0 − 40·30)/50 = −24 m.
        assert!(
            (cross_track_m([0.0, 0.0], [30.0, 40.0], [0.0, 50.0]).unwrap() - 30.0).abs() < 1e-12
        );
        assert!(
            (cross_track_m([0.0, 0.0], [30.0, 40.0], [30.0, 0.0]).unwrap() + 24.0).abs() < 1e-12
        );
        assert_eq!(cross_track_m([5.0, 5.0], [5.0, 5.0], [0.0, 0.0]), None);
    }

    #[test]
    fn true_errors_are_null_without_truth_and_skip_nan() {
        let mut m = MetricsAccumulator::default();
        m.add(&sample(3.0, [0.0, 0.0], 10.0));
        let f = m.finish();
        assert_eq!(
            (f.cross_track_true_rms_m, f.depth_error_true_rms_m),
            (None, None)
        );
        // A true error of 4 m, then a NaN sample (no truth that tick): RMS 4 over one sample.
        m.add(&MetricsSample {
            cross_track_true_m: Some(4.0),
            depth_error_true_m: Some(f64::NAN),
            ..sample(3.0, [0.0, 0.0], 10.0)
        });
        m.add(&MetricsSample {
            cross_track_true_m: Some(f64::NAN),
            ..sample(3.0, [0.0, 0.0], 10.0)
        });
        let f = m.finish();
        assert_eq!(f.cross_track_true_rms_m, Some(4.0));
        assert_eq!(f.cross_track_true_max_m, Some(4.0));
        assert_eq!(f.depth_error_true_rms_m, None);
        assert!((f.cross_track_estimated_rms_m - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_demand_that_keeps_moving_is_never_steady() {
        // θ_d steps 1° every second (leaves the band every step): no steady sample, all null.
        let mut m = MetricsAccumulator::default();
        for k in 0..2000 {
            m.add(&pitch(k as f64, -30.0 + (k % 60) as f64, 0.0));
        }
        let f = m.finish();
        assert_eq!(f.steady_pitch_error_ascent_deg, None);
        assert_eq!(f.steady_pitch_error_descent_deg, None);
        assert_eq!(f.steady_pitch_error_worst_window_deg, None);
    }
}
