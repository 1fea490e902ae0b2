//! Horizontal plane, track-following (Sec. 4.3.3, Fig. 7(a), Fig. 8): target selection
//! (8)–(10) with the optional integral cross-track correction (9), then LOS (11):
//!
//! ```text
//! u_d = s_cr (active),   v_d inactive,   ψ_d = atan2(e_PT'', n_PT'')
//! ```
//!
//! Choices where the paper leaves one open (see `seahelm_gnc::track` for the formulas):
//! - (9) is read with p_PP' = p_P' − p_P, pointing from the vehicle to its projection on the
//!   track, so a positive k_ICT (`integral_gain_per_s`) cancels a steady lateral drift; the
//!   norm of the correction saturates at T_ICT (`integral_limit_m`), and the integral is
//!   held on the bound.
//! - S = D: LOS to D — the target is D, no correction, the integral held. Cross-track is not
//!   reported (there is no track line).
//! - The integral belongs to one track: it is reset by `reset()` (the host calls it when the
//!   mode becomes active) and whenever this mode sees S or D differ from the
//!   previous step, so a new leg never inherits the previous leg's drift estimate.
//! - On the target itself (P = T'') the bearing is undefined; the current heading is held.

use seahelm_gnc::los::los_heading;
use seahelm_gnc::track::{TrackFollower, TrackParams, TrackStep};
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;

/// Parameters shared by the two track-following modes.
pub const TRACK_PARAMS: &[ParamSpec] = &[
    ParamSpec::number(
        "look_ahead_m",
        "m",
        50.0,
        0.1,
        10_000.0,
        "look-ahead distance l of (8) (Autosub5, ALR: 50 m; AH-1: 5 m)",
    ),
    ParamSpec::number(
        "integral_gain_per_s",
        "1/s",
        0.0,
        0.0,
        10.0,
        "integral cross-track gain k_ICT of (9); 0 disables the correction",
    ),
    ParamSpec::number(
        "integral_limit_m",
        "m",
        20.0,
        0.0,
        10_000.0,
        "saturation T_ICT of the norm of the cross-track correction of (9)",
    ),
];

/// Target selection with the track it belongs to; shared by both horizontal modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackCore {
    params: TrackParams,
    follower: TrackFollower,
    track: Option<([f64; 2], [f64; 2])>,
}

/// One step of the core: the target T'' and the feedback for the helm.
pub struct CoreStep {
    pub step: TrackStep,
    /// LOS bearing from the vehicle to T'', rad: ψ_d of (11), or γ of (12).
    pub bearing_rad: f64,
    pub feedback: GuidanceFeedback,
}

impl TrackCore {
    pub fn from_params(p: &Params) -> Result<TrackCore, PluginError> {
        Ok(TrackCore {
            params: TrackParams {
                look_ahead_m: p.f64("look_ahead_m")?,
                integral_gain_per_s: p.f64("integral_gain_per_s")?,
                integral_limit_m: p.f64("integral_limit_m")?,
            },
            follower: TrackFollower::new(),
            track: None,
        })
    }

    pub fn step(&mut self, input: &GuidanceInput) -> Result<CoreStep, PluginError> {
        let dt = crate::step_dt(input.dt_s)?;
        let g = &input.goal;
        for (name, x) in [
            ("goal.start_ne_m[0]", g.start_ne_m[0]),
            ("goal.start_ne_m[1]", g.start_ne_m[1]),
            ("goal.destination_ne_m[0]", g.destination_ne_m[0]),
            ("goal.destination_ne_m[1]", g.destination_ne_m[1]),
            ("nav north", input.nav.position_ned_m[0]),
            ("nav east", input.nav.position_ned_m[1]),
            ("nav yaw", input.nav.euler_rad[2]),
        ] {
            crate::finite(name, x)?;
        }
        let track = (g.start_ne_m, g.destination_ne_m);
        if self.track != Some(track) {
            self.follower.reset();
            self.track = Some(track);
        }
        let p = v2(input.nav.ne_m());
        let step = self.follower.step(
            &p,
            &v2(g.start_ne_m),
            &v2(g.destination_ne_m),
            &self.params,
            dt,
        );
        let bearing_rad = los_heading(&p, &step.target, input.nav.euler_rad[2]);
        let feedback = GuidanceFeedback {
            depth_error_m: ROption::RNone,
            range_to_go_m: ROption::RSome(step.range_to_go_m),
            cross_track_m: step.cross_track_m.into(),
        };
        Ok(CoreStep {
            step,
            bearing_rad,
            feedback,
        })
    }

    /// ∫p_PP' dτ, m·s, [north, east].
    pub fn integral(&self) -> [f64; 2] {
        let i = self.follower.integral();
        [i[0], i[1]]
    }

    pub fn reset(&mut self) {
        self.follower.reset();
        self.track = None;
    }
}

pub struct TrackFollowing {
    core: TrackCore,
}

impl TrackFollowing {
    /// ∫p_PP' dτ, m·s, [north, east] (for tests and telemetry).
    pub fn integral(&self) -> [f64; 2] {
        self.core.integral()
    }
}

impl Plugin for TrackFollowing {
    const ID: &'static str = "seahelm.guidance.track_following";
    const ROLE: PluginRole = PluginRole::GuidanceHorizontal;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Track-following (8)-(11) with integral cross-track correction (9): surge at cruise speed, LOS heading";
    const PARAMS: &'static [ParamSpec] = TRACK_PARAMS;

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(TrackFollowing {
            core: TrackCore::from_params(params)?,
        })
    }
}

impl Guidance for TrackFollowing {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        let speed = crate::finite("goal.cruise_speed_mps", input.goal.cruise_speed_mps)?;
        let s = self.core.step(input)?;
        *out = PlaneOutput::INACTIVE;
        // (11)
        out.setpoints.linear[0] = Setpoint::active(speed);
        out.setpoints.angular[2] = Setpoint::active(s.bearing_rad);
        out.feedback = s.feedback;
        Ok(())
    }

    fn reset(&mut self) {
        self.core.reset();
    }
}

fn v2(p: [f64; 2]) -> seahelm_gnc::track::Point {
    seahelm_gnc::track::Point::from(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::*;
    use approx::assert_relative_eq;

    fn leg(p: [f64; 2]) -> GuidanceInput {
        let mut i = input();
        i.nav.position_ned_m = [p[0], p[1], 10.0];
        i.goal.start_ne_m = [0.0, 0.0];
        i.goal.destination_ne_m = [100.0, 0.0];
        i.goal.cruise_speed_mps = 1.1;
        i
    }

    #[test]
    fn eq11_heading_and_surge_on_worked_numbers() {
        // S = (0, 0), D = (100, 0), P = (20, 5), l = 50: p_T = (70, 0) by (8);
        // ψ_d = atan2(0 − 5, 70 − 20) = atan2(−5, 50) = −0.0996687 rad; u_d = s_cr = 1.1 m/s.
        let mut g = make::<TrackFollowing>("");
        let mut out = PlaneOutput::INACTIVE;
        g.step(&leg([20.0, 5.0]), &mut out).unwrap();
        assert_relative_eq!(
            out.setpoints.angular[2].value,
            -0.099_668_65,
            epsilon = 1e-8
        );
        assert_eq!(out.setpoints.linear[0], Setpoint::active(1.1));
        assert!(!out.setpoints.linear[1].active, "sway must be inactive");
        assert!(!out.setpoints.angular[1].active && !out.setpoints.linear[2].active);
        // r_togo = √(80² + 5²) = 80.1561; cross-track +5 m (starboard of a northbound track).
        assert_relative_eq!(
            out.feedback.range_to_go_m.unwrap(),
            80.156_097_7,
            epsilon = 1e-6
        );
        assert_relative_eq!(out.feedback.cross_track_m.unwrap(), 5.0, epsilon = 1e-12);
        assert_eq!(out.feedback.depth_error_m, ROption::RNone);
    }

    #[test]
    fn eq9_correction_turns_further_towards_the_track() {
        // k_ICT = 0.01 /s: after one 1 s step, ∫p_PP' = (0, −5), p_T' = (70, −0.05):
        // ψ_d = atan2(−5.05, 50) = −0.1006587 rad, more to port than without correction.
        let mut g = make::<TrackFollowing>(r#"{"integral_gain_per_s": 0.01}"#);
        let mut out = PlaneOutput::INACTIVE;
        g.step(&leg([20.0, 5.0]), &mut out).unwrap();
        assert_relative_eq!(
            out.setpoints.angular[2].value,
            -0.100_658_65,
            epsilon = 1e-8
        );
        assert_eq!(g.integral(), [0.0, -5.0]);
    }

    #[test]
    fn integral_is_reset_by_reset_and_by_a_new_track() {
        let mut g = make::<TrackFollowing>(r#"{"integral_gain_per_s": 0.01}"#);
        let mut out = PlaneOutput::INACTIVE;
        g.step(&leg([20.0, 5.0]), &mut out).unwrap();
        g.step(&leg([20.0, 5.0]), &mut out).unwrap();
        assert_eq!(g.integral(), [0.0, -10.0]);
        g.reset();
        assert_eq!(g.integral(), [0.0, 0.0]);
        g.step(&leg([20.0, 5.0]), &mut out).unwrap();
        // Next leg, without a host reset: the integral starts again from zero (∫ = p_PP'·Δt).
        let mut next = leg([20.0, 5.0]);
        next.goal.start_ne_m = [0.0, 50.0];
        next.goal.destination_ne_m = [100.0, 50.0];
        g.step(&next, &mut out).unwrap();
        // P = (20, 5) is 45 m to port of the new northbound track at e = 50: p_PP' = (0, 45).
        assert_eq!(g.integral(), [0.0, 45.0]);
    }

    #[test]
    fn s_equals_d_is_los_to_d() {
        // S = D = (30, 40), P at the origin: ψ_d = atan2(40, 30) = 0.9272952 rad,
        // r_togo = 50 m, no cross-track.
        let mut g = make::<TrackFollowing>(r#"{"integral_gain_per_s": 0.01}"#);
        let mut i = leg([0.0, 0.0]);
        i.goal.start_ne_m = [30.0, 40.0];
        i.goal.destination_ne_m = [30.0, 40.0];
        let mut out = PlaneOutput::INACTIVE;
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[2].value, 0.927_295_2, epsilon = 1e-7);
        assert_relative_eq!(out.feedback.range_to_go_m.unwrap(), 50.0, epsilon = 1e-12);
        assert_eq!(out.feedback.cross_track_m, ROption::RNone);
        assert_eq!(g.integral(), [0.0, 0.0]);
        // On the point itself the heading is held (nav yaw 0.3), not snapped to North.
        i.nav.position_ned_m = [30.0, 40.0, 0.0];
        i.nav.euler_rad[2] = 0.3;
        g.step(&i, &mut out).unwrap();
        assert_eq!(out.setpoints.angular[2].value, 0.3);
    }

    #[test]
    fn non_finite_position_is_an_input_error() {
        let mut g = make::<TrackFollowing>("");
        let mut i = leg([0.0, 0.0]);
        i.nav.position_ned_m[1] = f64::NAN;
        let mut out = PlaneOutput::INACTIVE;
        let e = g.step(&i, &mut out).unwrap_err();
        assert!(e.message.contains("nav east"), "{}", e.message);
    }
}
