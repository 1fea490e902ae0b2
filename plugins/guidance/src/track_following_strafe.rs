//! Horizontal plane, track-following strafe (Sec. 4.3.3, Fig. 7(b), Fig. 9): the
//! track-following target selection (8)–(10) gives the course γ (the LOS bearing to T''),
//! which the velocity generator (12) splits into surge and sway for a levelled vehicle, while
//! the heading holds the desired one:
//!
//! ```text
//! u_d = s_cr·cos(γ − ψ̂),   v_d = s_cr·sin(γ − ψ̂),   ψ_d = ψ_des
//! ```
//!
//! When the goal carries no heading ψ_des, ψ_d = γ: the vehicle faces along its course and
//! the mode degrades to track-following (v_d = 0 at steady state) rather than failing.
//! The cross-track integral and S = D rules are those of track-following.

use crate::track_following::{TrackCore, TRACK_PARAMS};
use seahelm_gnc::los::strafe_velocity;
use seahelm_plugin_api::*;

pub struct TrackFollowingStrafe {
    core: TrackCore,
}

impl Plugin for TrackFollowingStrafe {
    const ID: &'static str = "seahelm.guidance.track_following_strafe";
    const ROLE: PluginRole = PluginRole::GuidanceHorizontal;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Track-following strafe (12): course from track-following, split into surge and sway, heading held";
    const PARAMS: &'static [ParamSpec] = TRACK_PARAMS;

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(TrackFollowingStrafe {
            core: TrackCore::from_params(params)?,
        })
    }
}

impl Guidance for TrackFollowingStrafe {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        let speed = crate::finite("goal.cruise_speed_mps", input.goal.cruise_speed_mps)?;
        let s = self.core.step(input)?;
        let gamma = s.bearing_rad;
        let heading = match input.goal.heading_rad.into_option() {
            Some(h) => crate::finite("goal.heading_rad", h)?,
            None => gamma,
        };
        let (u, v) = strafe_velocity(gamma, input.nav.euler_rad[2], speed);
        *out = PlaneOutput::INACTIVE;
        out.setpoints.linear[0] = Setpoint::active(u);
        out.setpoints.linear[1] = Setpoint::active(v);
        out.setpoints.angular[2] = Setpoint::active(heading);
        out.feedback = s.feedback;
        Ok(())
    }

    fn reset(&mut self) {
        self.core.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::*;
    use approx::assert_relative_eq;
    use seahelm_plugin_api::abi_stable::std_types::ROption;

    #[test]
    fn eq12_surge_sway_and_heading_on_worked_numbers() {
        // Track (0, 0) → (100, 0), P = (20, 5), l = 50: γ = atan2(−5, 50) = −0.0996687 rad.
        // Facing east (ψ̂ = ψ_des = 90°), s_cr = 1:
        //   u_d = cos(γ − 90°) = sin γ = −5/√2525 = −0.0995037 (slightly astern),
        //   v_d = sin(γ − 90°) = −cos γ = −50/√2525 = −0.9950372 (to port, i.e. north).
        let mut g = make::<TrackFollowingStrafe>("");
        let mut i = input();
        i.nav.position_ned_m = [20.0, 5.0, 2.0];
        i.nav.euler_rad[2] = 90f64.to_radians();
        i.goal.destination_ne_m = [100.0, 0.0];
        i.goal.cruise_speed_mps = 1.0;
        i.goal.heading_rad = ROption::RSome(90f64.to_radians());
        let mut out = PlaneOutput::INACTIVE;
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(out.setpoints.linear[0].value, -0.099_503_7, epsilon = 1e-7);
        assert_relative_eq!(out.setpoints.linear[1].value, -0.995_037_2, epsilon = 1e-7);
        assert!(out.setpoints.linear[0].active && out.setpoints.linear[1].active);
        assert_eq!(
            out.setpoints.angular[2],
            Setpoint::active(90f64.to_radians())
        );
        assert_relative_eq!(out.feedback.cross_track_m.unwrap(), 5.0, epsilon = 1e-12);
        assert!(out.feedback.range_to_go_m.is_some());

        // No desired heading: face along the course γ; then u_d = s_cr·cos(γ − ψ̂) with ψ̂ = γ.
        i.goal.heading_rad = ROption::RNone;
        i.nav.euler_rad[2] = -0.099_668_652_491_162;
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(
            out.setpoints.angular[2].value,
            -0.099_668_65,
            epsilon = 1e-8
        );
        assert_relative_eq!(out.setpoints.linear[0].value, 1.0, epsilon = 1e-12);
        assert_relative_eq!(out.setpoints.linear[1].value, 0.0, epsilon = 1e-12);
    }
}
