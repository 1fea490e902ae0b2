//! Track-following target selection, paper (8)–(10), with the integral cross-track term (9).
//!
//! Frame: the local tangent plane of {n}, points as [north, east] in m. Notation of the paper:
//! p_XY = p_Y − p_X. The track runs from S to D; P is the vehicle and P' its projection on the
//! track line.

use nalgebra::Vector2;

/// A point [north, east] of the local tangent plane, m.
pub type Point = Vector2<f64>;

/// A track shorter than this, m, is a single point (S = D).
pub const MIN_TRACK_LENGTH_M: f64 = 1e-3;

/// Tuning of the target selection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackParams {
    /// Look-ahead distance l of (8), m, > 0 (50 m on Autosub5 and ALR, 5 m on AH-1).
    pub look_ahead_m: f64,
    /// Integral cross-track gain k_ICT of (9), 1/s, ≥ 0; 0 disables the correction.
    pub integral_gain_per_s: f64,
    /// Saturation T_ICT of the norm of the correction k_ICT·∫p_PP' dτ of (9), m, ≥ 0.
    pub integral_limit_m: f64,
}

/// What one step of target selection yields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackStep {
    /// Selected target T'' of (10), [north, east], m.
    pub target: Vector2<f64>,
    /// Range to go r_togo = ‖p_D − p̂‖ of (3), m.
    pub range_to_go_m: f64,
    /// Signed cross-track error, m: positive when P is to starboard of the line looking from S
    /// to D. `None` when S = D (there is no line).
    pub cross_track_m: Option<f64>,
    /// The correction k_ICT·∫p_PP' dτ of (9) applied this step, m.
    pub correction: Vector2<f64>,
}

/// Target selection with its integral state. The integral belongs to one track: the owner
/// calls [`TrackFollower::reset`] whenever S or D change (the host calls the plugin's reset
/// when the track changes), so a new leg never inherits the drift estimate of the previous one.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackFollower {
    /// ∫ p_PP'(τ) dτ, m·s, [north, east].
    integral: Vector2<f64>,
}

impl TrackFollower {
    pub fn new() -> TrackFollower {
        TrackFollower::default()
    }

    pub fn reset(&mut self) {
        self.integral = Vector2::zeros();
    }

    /// The integral ∫ p_PP' dτ, m·s.
    pub fn integral(&self) -> Vector2<f64> {
        self.integral
    }

    /// One step of (8)–(10) for the vehicle at `p`, track `s`→`d`, over `dt_s` seconds:
    ///
    /// ```text
    /// (8)  p_T   = p_S + p̄_SD·(l + p_SDᵀ·p_SP / ‖p_SD‖)
    /// (9)  p_T'  = p_T + k_ICT·∫ p_PP' dτ,      ‖k_ICT·∫ p_PP' dτ‖ ≤ T_ICT
    /// (10) p_T'' = p_S if p_SDᵀ·p_ST' < 0;  p_D if p_SDᵀ·p_DT' > 0;  p_T' otherwise
    /// ```
    ///
    /// Sign of (9): with p_XY = p_Y − p_X, p_PP' points from the vehicle to its projection on
    /// the track, so a positive k_ICT moves the target towards the side the vehicle has
    /// drifted *away from* and cancels a steady lateral current. (Reading p_PP' the other way
    /// round would be positive feedback.) The integral is forward Euler, I += p_PP'·Δt, and
    /// when the norm of the correction would exceed T_ICT the integral itself is scaled back
    /// onto the bound (so it does not wind up behind the saturation).
    ///
    /// S = D: (8) divides by ‖p_SD‖ = 0 and neither branch of (10) fires. The explicit rule is
    /// LOS to D: the target is D, no correction, and the integral is held (neither integrated
    /// nor reset).
    pub fn step(
        &mut self,
        p: &Vector2<f64>,
        s: &Vector2<f64>,
        d: &Vector2<f64>,
        params: &TrackParams,
        dt_s: f64,
    ) -> TrackStep {
        let range_to_go_m = (d - p).norm();
        let p_sd = d - s;
        let len = p_sd.norm();
        if len < MIN_TRACK_LENGTH_M {
            return TrackStep {
                target: *d,
                range_to_go_m,
                cross_track_m: None,
                correction: Vector2::zeros(),
            };
        }
        let along_dir = p_sd / len;
        let p_sp = p - s;
        let along = along_dir.dot(&p_sp);
        // (8)
        let target = s + along_dir * (params.look_ahead_m + along);
        // Projection P' and the cross-track vector p_PP' = p_P' − p_P.
        let projection = s + along_dir * along;
        let p_pp = projection - p;
        // Starboard normal of the track: the along-track direction turned +90° about down.
        let starboard = Vector2::new(-along_dir[1], along_dir[0]);
        let cross_track = starboard.dot(&p_sp);
        // (9)
        let k = params.integral_gain_per_s;
        let correction = if k > 0.0 {
            self.integral += p_pp * dt_s;
            let c = self.integral * k;
            let n = c.norm();
            if n > params.integral_limit_m {
                let scale = params.integral_limit_m / n;
                self.integral *= scale;
                c * scale
            } else {
                c
            }
        } else {
            Vector2::zeros()
        };
        let target_corrected = target + correction;
        // (10)
        let target = if p_sd.dot(&(target_corrected - s)) < 0.0 {
            *s
        } else if p_sd.dot(&(target_corrected - d)) > 0.0 {
            *d
        } else {
            target_corrected
        };
        TrackStep {
            target,
            range_to_go_m,
            cross_track_m: Some(cross_track),
            correction,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn v(n: f64, e: f64) -> Vector2<f64> {
        Vector2::new(n, e)
    }

    const NO_ICT: TrackParams = TrackParams {
        look_ahead_m: 50.0,
        integral_gain_per_s: 0.0,
        integral_limit_m: 10.0,
    };

    #[test]
    fn eq8_target_on_worked_numbers() {
        // S = (0, 0), D = (100, 0) (due north), P = (20, 5), l = 50.
        // p_SD = (100, 0), p̄_SD = (1, 0), p_SDᵀ·p_SP/‖p_SD‖ = 100·20/100 = 20
        // → p_T = (0, 0) + (1, 0)·(50 + 20) = (70, 0).
        // P is 5 m east of a northbound track: starboard, cross-track +5.
        // r_togo = ‖(100, 0) − (20, 5)‖ = √(80² + 5²) = 80.1561.
        let mut t = TrackFollower::new();
        let r = t.step(&v(20.0, 5.0), &v(0.0, 0.0), &v(100.0, 0.0), &NO_ICT, 1.0);
        assert_relative_eq!(r.target, v(70.0, 0.0), epsilon = 1e-12);
        assert_relative_eq!(r.cross_track_m.unwrap(), 5.0, epsilon = 1e-12);
        assert_relative_eq!(r.range_to_go_m, 80.156_097_7, epsilon = 1e-6);
    }

    #[test]
    fn eq8_on_a_diagonal_track_to_port() {
        // S = (0, 0), D = (30, 40) (‖p_SD‖ = 50, p̄_SD = (0.6, 0.8)), P = (0, 10), l = 10.
        // along = (0.6·0 + 0.8·10) = 8 → p_T = (0.6, 0.8)·18 = (10.8, 14.4).
        // starboard normal = (−0.8, 0.6): cross = −0.8·0 + 0.6·10 = +6 (P is to starboard).
        let params = TrackParams {
            look_ahead_m: 10.0,
            ..NO_ICT
        };
        let mut t = TrackFollower::new();
        let r = t.step(&v(0.0, 10.0), &v(0.0, 0.0), &v(30.0, 40.0), &params, 1.0);
        assert_relative_eq!(r.target, v(10.8, 14.4), epsilon = 1e-12);
        assert_relative_eq!(r.cross_track_m.unwrap(), 6.0, epsilon = 1e-12);
        // P = (10, 0) is to port of the same track: cross = −0.8·10 = −8.
        let r = t.step(&v(10.0, 0.0), &v(0.0, 0.0), &v(30.0, 40.0), &params, 1.0);
        assert_relative_eq!(r.cross_track_m.unwrap(), -8.0, epsilon = 1e-12);
    }

    #[test]
    fn eq9_integral_pulls_the_target_against_the_drift() {
        // As above, P = (20, 5) starboard of a northbound track; k_ICT = 0.01 /s, Δt = 1 s.
        // p_PP' = (20, 0) − (20, 5) = (0, −5): points back to the track (westwards).
        // Step 1: ∫ = (0, −5) m·s, correction = 0.01·(0, −5) = (0, −0.05) → p_T' = (70, −0.05).
        // Step 2: ∫ = (0, −10), correction (0, −0.1) → p_T' = (70, −0.1).
        let params = TrackParams {
            integral_gain_per_s: 0.01,
            ..NO_ICT
        };
        let mut t = TrackFollower::new();
        let (p, s, d) = (v(20.0, 5.0), v(0.0, 0.0), v(100.0, 0.0));
        let r = t.step(&p, &s, &d, &params, 1.0);
        assert_relative_eq!(r.target, v(70.0, -0.05), epsilon = 1e-12);
        let r = t.step(&p, &s, &d, &params, 1.0);
        assert_relative_eq!(r.target, v(70.0, -0.1), epsilon = 1e-12);
        // The target moved to port: the heading demand turns further towards the track.
        t.reset();
        assert_eq!(t.integral(), Vector2::zeros());
    }

    #[test]
    fn eq9_correction_norm_saturates_at_t_ict() {
        // k_ICT = 0.1, T_ICT = 1 m, p_PP' = (0, −5) for 10 s: unsaturated it would be
        // 0.1·(0, −50) = (0, −5); saturated at norm 1 → (0, −1), p_T' = (70, −1).
        // The integral itself is held on the bound: ∫ = (0, −10) m·s.
        let params = TrackParams {
            integral_gain_per_s: 0.1,
            integral_limit_m: 1.0,
            ..NO_ICT
        };
        let mut t = TrackFollower::new();
        let mut r = None;
        for _ in 0..10 {
            r = Some(t.step(&v(20.0, 5.0), &v(0.0, 0.0), &v(100.0, 0.0), &params, 1.0));
        }
        let r = r.unwrap();
        assert_relative_eq!(r.correction.norm(), 1.0, epsilon = 1e-12);
        assert_relative_eq!(r.target, v(70.0, -1.0), epsilon = 1e-12);
        assert_relative_eq!(t.integral(), v(0.0, -10.0), epsilon = 1e-12);
    }

    #[test]
    fn eq10_consistency_check_clamps_to_the_ends() {
        let (s, d) = (v(0.0, 0.0), v(100.0, 0.0));
        let mut t = TrackFollower::new();
        // P = (140, 0): p_T = (190, 0), p_SDᵀ·p_DT' = 100·90 > 0 → p_D.
        let r = t.step(&v(140.0, 0.0), &s, &d, &NO_ICT, 1.0);
        assert_eq!(r.target, d);
        // P = (−80, 3): along = −80, p_T = (−30, 0), p_SDᵀ·p_ST' = 100·(−30) < 0 → p_S.
        let r = t.step(&v(-80.0, 3.0), &s, &d, &NO_ICT, 1.0);
        assert_eq!(r.target, s);
        // P = (60, 0): p_T = (110, 0), beyond the end → D (the last 50 m aim at D itself).
        let r = t.step(&v(60.0, 0.0), &s, &d, &NO_ICT, 1.0);
        assert_eq!(r.target, d);
    }

    #[test]
    fn s_equals_d_targets_d_and_holds_the_integral() {
        let params = TrackParams {
            integral_gain_per_s: 0.01,
            ..NO_ICT
        };
        let mut t = TrackFollower::new();
        // Build some integral on a real track first: ∫ = (0, −5).
        t.step(&v(20.0, 5.0), &v(0.0, 0.0), &v(100.0, 0.0), &params, 1.0);
        let before = t.integral();
        // S = D = (50, 50), P = (0, 0): target D, no correction, no cross-track,
        // r_togo = √(50² + 50²) = 70.7107.
        let w = v(50.0, 50.0);
        let r = t.step(&v(0.0, 0.0), &w, &w, &params, 1.0);
        assert_eq!(r.target, w);
        assert_eq!(r.correction, Vector2::zeros());
        assert_eq!(r.cross_track_m, None);
        assert_relative_eq!(r.range_to_go_m, 70.710_678_1, epsilon = 1e-6);
        assert_eq!(t.integral(), before);
    }

    proptest! {
        /// The selected target always lies on the segment S–D when the correction is off, and
        /// never beyond either end along the track when it is on.
        #[test]
        fn target_stays_within_the_track_ends(
            p in prop::array::uniform2(-500.0f64..500.0),
            s in prop::array::uniform2(-500.0f64..500.0),
            d in prop::array::uniform2(-500.0f64..500.0),
            l in 0.1f64..200.0, k in 0.0f64..0.1, lim in 0.0f64..50.0,
        ) {
            let (p, s, d) = (Vector2::from(p), Vector2::from(s), Vector2::from(d));
            prop_assume!((d - s).norm() > 1.0);
            let params = TrackParams { look_ahead_m: l, integral_gain_per_s: k, integral_limit_m: lim };
            let mut t = TrackFollower::new();
            for _ in 0..5 {
                let r = t.step(&p, &s, &d, &params, 1.0);
                let sd = d - s;
                let along = sd.dot(&(r.target - s)) / sd.norm_squared();
                prop_assert!((-1e-9..=1.0 + 1e-9).contains(&along));
                prop_assert!(r.correction.norm() <= lim + 1e-9);
            }
        }
    }
}
