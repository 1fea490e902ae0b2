//! Minimum-altitude reactive strategy, paper (6): the default OAS strategy, which turns an
//! altitude constraint into a depth constraint (terrain following on Autosub5, Sec. 5.1).
//!
//! ```text
//! d_out = min(d_des, max(0, d̂ + ĥ − h_des))      (m, depth positive down)
//! ```
//!
//! with d̂ the vehicle depth, ĥ the DVL altitude and h_des the goal constraints' minimum
//! altitude. It is a saturation, not an assignment: the demand only ever gets shallower, so
//! the output is never less safe than the input. Status, per tick:
//!
//! | situation | goal out | status |
//! |---|---|---|
//! | h_des = 0 (constraint off), or no altitude (no bottom lock) | unchanged | `Clear` |
//! | d_des already at or above the safe depth | unchanged | `Clear` |
//! | d_des deeper than the safe depth | depth = safe depth | `Modified` |
//! | safe depth above the surface (ĥ + d̂ < h_des) | depth = 0 (surface) | `Failure` |
//!
//! Without bottom lock the strategy cannot know the seabed, so it passes the goal through:
//! holding a stale altitude would be a guess, and a prolonged loss of bottom lock is the helm's
//! health checks' business. `Failure` asks the deliberative strategies for a path; the demand
//! written with it is still the safest available one (the surface). Constraints pass through
//! unchanged.

use seahelm_gnc::altitude::saturate_depth;
use seahelm_plugin_api::*;

pub struct MinAltitude;

impl Plugin for MinAltitude {
    const ID: &'static str = "seahelm.avoidance.min_altitude";
    const ROLE: PluginRole = PluginRole::AvoidanceReactive;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Minimum altitude (6): saturates the depth demand so the vehicle keeps h_des above the seabed";
    const PARAMS: &'static [ParamSpec] = &[];

    fn new(_: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(MinAltitude)
    }
}

impl Avoidance for MinAltitude {
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> Result<(), PluginError> {
        out.goal = input.goal;
        out.constraints = input.constraints;
        out.status = AvoidanceStatus::Clear;
        // A non-finite goal or constraint is refused whether or not (6) applies: passing it on would hand
        // guidance a NaN track or depth.
        crate::zones::check_goal_finite(input)?;
        let h_des = input.constraints.min_altitude_m;
        let altitude = input.nav.altitude_m.into_option();
        let (Some(h_hat), true) = (altitude, h_des > 0.0) else {
            return Ok(());
        };
        for (name, x) in [
            ("altitude", h_hat),
            ("nav depth", input.nav.depth_m()),
            ("goal.target_depth_m", input.goal.target_depth_m),
            ("constraints.min_altitude_m", h_des),
        ] {
            if !x.is_finite() {
                return Err(PluginError::invalid_input(format!("{name} is {x}")));
            }
        }
        let s = saturate_depth(input.goal.target_depth_m, input.nav.depth_m(), h_hat, h_des);
        out.goal.target_depth_m = s.depth_m;
        out.status = if s.unsafe_goal {
            AvoidanceStatus::Failure
        } else if s.modified {
            AvoidanceStatus::Modified
        } else {
            AvoidanceStatus::Clear
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use seahelm_plugin_api::abi_stable::std_types::ROption;

    fn input(d_des: f64, d_hat: f64, h_hat: Option<f64>, h_des: f64) -> AvoidanceInput {
        let mut nav = NavState::AT_ORIGIN;
        nav.position_ned_m[2] = d_hat;
        nav.altitude_m = h_hat.into();
        let mut goal = Goal::IDLE;
        goal.target_depth_m = d_des;
        goal.destination_ne_m = [100.0, 0.0];
        let mut constraints = Constraints::DEFAULT;
        constraints.min_altitude_m = h_des;
        AvoidanceInput {
            nav,
            goal,
            constraints,
        }
    }

    fn run(i: &AvoidanceInput) -> AvoidanceOutput {
        let mut out = AvoidanceOutput {
            goal: Goal::IDLE,
            constraints: Constraints::DEFAULT,
            status: AvoidanceStatus::Failure,
        };
        MinAltitude.react(i, &mut out).unwrap();
        out
    }

    #[test]
    fn eq6_saturates_on_worked_numbers() {
        // d̂ = 120 m, ĥ = 40 m → seabed at 160 m; h_des = 50 m → safe depth 110 m.
        // d_des = 150 m is deeper: out 110 m, Modified. The track is untouched.
        let i = input(150.0, 120.0, Some(40.0), 50.0);
        let o = run(&i);
        assert_eq!(o.goal.target_depth_m, 110.0);
        assert_eq!(o.status, AvoidanceStatus::Modified);
        assert_eq!(o.goal.destination_ne_m, i.goal.destination_ne_m);
        assert_eq!(o.constraints, i.constraints);
        // d_des = 100 m is shallower than 110 m: unchanged, Clear.
        let o = run(&input(100.0, 120.0, Some(40.0), 50.0));
        assert_eq!(
            (o.goal.target_depth_m, o.status),
            (100.0, AvoidanceStatus::Clear)
        );
    }

    #[test]
    fn seabed_too_shallow_surfaces_and_fails() {
        // d̂ = 10 m, ĥ = 15 m → seabed 25 m < h_des = 30 m: safe depth −5 m → 0 m, Failure.
        let o = run(&input(20.0, 10.0, Some(15.0), 30.0));
        assert_eq!(o.goal.target_depth_m, 0.0);
        assert_eq!(o.status, AvoidanceStatus::Failure);
    }

    #[test]
    fn passes_through_without_altitude_or_constraint() {
        let i = input(150.0, 120.0, None, 50.0);
        let o = run(&i);
        assert_eq!((o.goal, o.status), (i.goal, AvoidanceStatus::Clear));
        let i = input(150.0, 120.0, Some(5.0), 0.0);
        let o = run(&i);
        assert_eq!((o.goal, o.status), (i.goal, AvoidanceStatus::Clear));
        let mut i = input(150.0, 120.0, Some(5.0), 10.0);
        i.nav.altitude_m = ROption::RSome(f64::NAN);
        let mut out = run(&input(0.0, 0.0, None, 0.0));
        assert!(MinAltitude.react(&i, &mut out).is_err());
    }

    #[test]
    fn deliberative_pass_has_nothing_to_propose() {
        let mut p = Path::EMPTY;
        assert!(!MinAltitude
            .propose(&input(1.0, 1.0, None, 0.0), &mut p)
            .unwrap());
    }

    proptest! {
        /// Never less safe than the input: never deeper, never above the surface unless the
        /// input was, and the altitude at the demanded depth is ≥ h_des unless Failure.
        #[test]
        fn never_less_safe_than_the_input(
            d_des in 0.0f64..2000.0, d_hat in 0.0f64..2000.0,
            h_hat in prop::option::of(0.0f64..300.0), h_des in 0.0f64..100.0,
        ) {
            let o = run(&input(d_des, d_hat, h_hat, h_des));
            prop_assert!(o.goal.target_depth_m <= d_des);
            prop_assert!(o.goal.target_depth_m >= 0.0);
            if let (Some(h), true) = (h_hat, h_des > 0.0) {
                if o.status != AvoidanceStatus::Failure {
                    prop_assert!(d_hat + h - o.goal.target_depth_m >= h_des - 1e-9);
                }
            }
        }
    }
}
