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
