//! `wait_gps_fix`: stay at the surface on the spot, at zero speed, until the GPS fixes have
//! reset the navigation error (Sec. 5.2). SUCCESS on a fix at most `max_age` old, younger than
//! the behaviour, that landed within `converged_within` of the estimate. The complementary
//! filter (5) takes only 1 − α of each fix (10 % at α = 0.9), so the first fix after a long
//! dead-reckoned leg lands far off and leaves most of the error: the behaviour waits for the
//! fixes that follow, each removing another 1 − α, until one lands within the bound. A
//! navigation that does not fuse fixes (an INS solution) reports no innovation: its first
//! fresh fix completes.

use super::BehaviourState;
use crate::tree::Ctx;
use crate::Status;
use abi_stable::std_types::ROption;
use seahelm_plugin_api::Goal;

pub(crate) fn step(
    st: &BehaviourState,
    ctx: &Ctx,
    max_age_s: f64,
    converged_within_m: f64,
    goal: &mut Goal,
) -> Option<Status> {
    goal.target_depth_m = 0.0;
    goal.cruise_speed_mps = 0.0;
    goal.heading_rad = ROption::RSome(st.hold_heading);
    let age = ctx.inp.gps_fix_age_s;
    let since_start = ctx.inp.t - st.start_s;
    let innovation = ctx.inp.gps_fix_innovation_m;
    let converged = innovation.is_nan() || innovation <= converged_within_m;
    (age <= max_age_s && age <= since_start && converged).then_some(Status::Success)
}
