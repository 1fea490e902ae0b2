//! Standard motion-control regulators (paper Sec. 4.4): two decoupled 3-DOF PIDs.
//!
//! | id | role | law |
//! |---|---|---|
//! | `seahelm.regulator.velocity_pid` | velocity | (13): forces from body-velocity errors |
//! | `seahelm.regulator.orientation_pid` | orientation | (14): moments from Euler-angle errors through J2ᵀ, or the decoupled form of ALR |
//!
//! Both take full (9 values, row-major) or diagonal (3 values) gain matrices, honour the active
//! flag of each set-point (an inactive DOF outputs 0 and its integral is reset), clamp the
//! integral element-wise (the anti-windup of Sec. 4.4), and put the derivative on the
//! *measurement*, not the error, so that a step in a set-point does not kick the output.
//! Optionally (`output_limit_*`, `anti_windup`) they saturate their output at the vehicle's
//! nominal authority and integrate conditionally or by back-calculation instead.

pub mod gains;
pub mod orientation_pid;
pub mod velocity_pid;

pub use orientation_pid::OrientationPid;
pub use velocity_pid::VelocityPid;

seahelm_plugin_api::export_plugins! {
    regulator: VelocityPid,
    regulator: OrientationPid,
}

#[cfg(test)]
pub(crate) mod testutil {
    use seahelm_plugin_api::*;

    pub fn make<T: Plugin>(json: &str) -> T {
        let ctx = Context {
            log: Logger::new(HostServices::SILENT, "test"),
        };
        T::new(&Params::parse(json, T::PARAMS).unwrap(), &ctx).unwrap()
    }

    pub fn input(dt_s: f64) -> RegulatorInput {
        RegulatorInput {
            nav: NavState::AT_ORIGIN,
            setpoints: Setpoints::INACTIVE,
            dt_s,
        }
    }
}

#[cfg(test)]
mod invariants {
    use crate::testutil::*;
    use crate::{OrientationPid, VelocityPid};
    use proptest::prelude::*;
    use seahelm_plugin_api::*;

    proptest! {
        /// Whatever the attitude (gimbal lock included), rates, demands, flags and full gains:
        /// outputs are finite and every inactive DOF comes out exactly 0.
        #[test]
        fn finite_and_inactive_is_zero(
            euler in prop::array::uniform3(-4.0f64..4.0),
            rates in prop::array::uniform3(-2.0f64..2.0),
            vel in prop::array::uniform3(-3.0f64..3.0),
            demand in prop::array::uniform3(-4.0f64..4.0),
            active in prop::array::uniform3(any::<bool>()),
            decoupled in any::<bool>(),
        ) {
            let gains = r#""kp": [5, 1, 0, 1, 5, 1, 0, 1, 5], "ki": [1, 1, 1], "kd": [2, 2, 2]"#;
            let mut o = make::<OrientationPid>(&format!("{{{gains}, \"decoupled\": {decoupled}}}"));
            let mut v = make::<VelocityPid>(&format!("{{{gains}}}"));
            let mut i = input(0.1);
            i.nav.euler_rad = euler;
            i.nav.angular_velocity_body_radps = rates;
            i.nav.velocity_body_mps = vel;
            for k in 0..3 {
                let s = if active[k] { Setpoint::active(demand[k]) } else { Setpoint::INACTIVE };
                i.setpoints.linear[k] = s;
                i.setpoints.angular[k] = s;
            }
            for _ in 0..3 {
                let m = o.step(&i).unwrap();
                let f = v.step(&i).unwrap();
                for k in 0..3 {
                    prop_assert!(m[k].is_finite() && f[k].is_finite());
                    if !active[k] {
                        prop_assert_eq!(m[k], 0.0);
                        prop_assert_eq!(f[k], 0.0);
                    }
                }
            }
        }
    }
}
