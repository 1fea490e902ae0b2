//! `acme.guidance.pure_pursuit`: pure-pursuit guidance on the horizontal plane, an example of
//! a third-party Seahelm plugin (see README.md).
//!
//! Frames: positions [north, east] in the local NED frame {n}, m; yaw from North towards East,
//! rad. On track S→D the vehicle P aims at the point T on the segment a look-ahead distance L
//! beyond its projection P' (clamped at D), so that
//!
//! ```text
//! u_d = s_cr,      ψ_d = atan2(e_T − e_P, n_T − n_P),      r_togo = ‖p_D − p_P‖  (paper (3))
//! ```
//!
//! Pure pursuit has no integral state, so `reset` has nothing to forget. With S = D the
//! target is D. On the target itself the bearing is undefined and the current heading is held.
//! The signed cross-track error is positive to starboard of the track looking from S to D.

use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;

pub struct PurePursuit {
    look_ahead_m: f64,
}

impl Plugin for PurePursuit {
    const ID: &'static str = "acme.guidance.pure_pursuit";
    const ROLE: PluginRole = PluginRole::GuidanceHorizontal;
    const VERSION: &'static str = "0.1.0";
    const DESCRIPTION: &'static str =
        "Pure pursuit: aim at the track point a look-ahead distance beyond the vehicle's projection";
    const PARAMS: &'static [ParamSpec] = &[ParamSpec::number(
        "look_ahead_m",
        "m",
        20.0,
        0.5,
        1000.0,
        "look-ahead distance L along the track",
    )];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(PurePursuit {
            look_ahead_m: params.f64("look_ahead_m")?,
        })
    }
}

impl Guidance for PurePursuit {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        let [pn, pe, _] = input.nav.position_ned_m;
        let [sn, se] = input.goal.start_ne_m;
        let [dn, de] = input.goal.destination_ne_m;
        let speed = input.goal.cruise_speed_mps;
        let yaw = input.nav.euler_rad[2];
        // Error path only: the message allocates, the success path does not.
        if ![pn, pe, sn, se, dn, de, speed, yaw]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(PluginError::invalid_input(
                "position, track, cruise speed and yaw must be finite",
            ));
        }
        let (tn, te) = (dn - sn, de - se);
        let len = tn.hypot(te);
        let (target, cross) = if len > 0.0 {
            let (un, ue) = (tn / len, te / len);
            // Along-track distance of the projection P', then L further on, clamped to [0, |SD|].
            let along = (pn - sn) * un + (pe - se) * ue;
            let s = (along + self.look_ahead_m).clamp(0.0, len);
            // Starboard of a track heading (un, ue) is (−ue, un).
            let cross = -(pn - sn) * ue + (pe - se) * un;
            ([sn + s * un, se + s * ue], ROption::RSome(cross))
        } else {
            ([dn, de], ROption::RNone)
        };
        let (bn, be) = (target[0] - pn, target[1] - pe);
        let heading = if bn == 0.0 && be == 0.0 {
            yaw
        } else {
            be.atan2(bn)
        };
        *out = PlaneOutput::INACTIVE;
        out.setpoints.linear[0] = Setpoint::active(speed);
        out.setpoints.angular[2] = Setpoint::active(heading);
        out.feedback.range_to_go_m = ROption::RSome((dn - pn).hypot(de - pe));
        out.feedback.cross_track_m = cross;
        Ok(())
    }
}

export_plugins! {
    guidance: PurePursuit,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn make() -> PurePursuit {
        let ctx = Context {
            log: Logger::new(HostServices::SILENT, "test"),
        };
        PurePursuit::new(&Params::parse("", PurePursuit::PARAMS).unwrap(), &ctx).unwrap()
    }

    fn input(p: [f64; 2]) -> GuidanceInput {
        let mut nav = NavState::AT_ORIGIN;
        nav.position_ned_m = [p[0], p[1], 10.0];
        let mut goal = Goal::IDLE;
        goal.start_ne_m = [0.0, 0.0];
        goal.destination_ne_m = [100.0, 0.0];
        goal.cruise_speed_mps = 1.5;
        GuidanceInput {
            nav,
            goal,
            constraints: Constraints::DEFAULT,
            dt_s: 0.1,
        }
    }

    #[test]
    fn aims_at_the_look_ahead_point_on_worked_numbers() {
        // Track north from (0,0) to (100,0); P = (30, 15), 15 m to starboard (east).
        // P' = (30, 0), T = (50, 0): ψ_d = atan2(0 − 15, 50 − 30) = atan2(−15, 20) = −0.6435011 rad.
        let mut out = PlaneOutput::INACTIVE;
        make().step(&input([30.0, 15.0]), &mut out).unwrap();
        assert!((out.setpoints.angular[2].value - (-0.643_501_108_8)).abs() < 1e-9);
        assert_eq!(out.setpoints.linear[0], Setpoint::active(1.5));
        // r_togo = √(70² + 15²) = 71.5891 m; cross-track +15 m (starboard).
        assert!((out.feedback.range_to_go_m.unwrap() - 71.589_105_6).abs() < 1e-6);
        assert_eq!(out.feedback.cross_track_m, ROption::RSome(15.0));
    }

    #[test]
    fn near_the_destination_the_target_is_d() {
        // P = (95, 0): P' + L = 115 m is clamped to D = (100, 0): straight ahead, ψ_d = 0.
        let mut out = PlaneOutput::INACTIVE;
        make().step(&input([95.0, 0.0]), &mut out).unwrap();
        assert_eq!(out.setpoints.angular[2].value, 0.0);
    }
}
