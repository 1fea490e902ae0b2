//! The plugin inputs the call benches share: one guidance and one regulator step of a
//! vehicle on a track (NED, body FRD, SI units). Each bench uses the ones it calls.
#![allow(dead_code)]

use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::{
    Constraints, Goal, GuidanceInput, NavState, RegulatorInput, Setpoint, Setpoints,
};

/// A vehicle 5 m starboard of a 1 km northbound track, 5 m above its target depth.
pub fn guidance_input() -> GuidanceInput {
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [200.0, 5.0, 95.0];
    nav.euler_rad = [0.01, -0.05, 0.1];
    nav.velocity_body_mps = [1.1, 0.02, 0.01];
    let mut goal = Goal::IDLE;
    goal.destination_ne_m = [1000.0, 0.0];
    goal.target_depth_m = 100.0;
    goal.cruise_speed_mps = 1.1;
    goal.heading_rad = ROption::RSome(0.5);
    GuidanceInput {
        nav,
        goal,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    }
}

/// Surge 1.5 m/s and heave 0.1 m/s demanded of a vehicle at 1.2 m/s surge.
pub fn regulator_input() -> RegulatorInput {
    let mut setpoints = Setpoints::INACTIVE;
    setpoints.linear = [
        Setpoint::active(1.5),
        Setpoint::active(0.0),
        Setpoint::active(0.1),
    ];
    let mut nav = NavState::AT_ORIGIN;
    nav.velocity_body_mps = [1.2, 0.05, 0.0];
    RegulatorInput {
        nav,
        setpoints,
        dt_s: 0.1,
    }
}
