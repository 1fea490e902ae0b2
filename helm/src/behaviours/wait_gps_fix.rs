//! `wait_gps_fix`: stay at the surface on the spot, at zero speed, until the GPS fixes have
//! reset the navigation error (Sec. 5.2). SUCCESS on a fix at most `max_age` old, younger than
//! the behaviour, that landed within `converged_within` of the estimate. The first fix after a
//! long dead-reckoned leg lands far off (its innovation is the drift), and the navigation takes
//! nearly all of it (the gain of (5) follows the grown dead-reckoning uncertainty, see
//! NAVIGATION.md); the behaviour waits for a fix that confirms it, one that lands within the
//! bound. A navigation that does not fuse fixes (an INS solution) reports no innovation: its
//! first fresh fix completes.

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
    converged(st, ctx, max_age_s, converged_within_m).then_some(Status::Success)
}

/// A fix at most `max_age_s` old, younger than the behaviour, landed within
/// `converged_within_m` of the estimate (or was not fused: no innovation).
pub(crate) fn converged(
    st: &BehaviourState,
    ctx: &Ctx,
    max_age_s: f64,
    converged_within_m: f64,
) -> bool {
    let age = ctx.inp.gps_fix_age_s;
    let since_start = ctx.inp.t - st.start_s;
    let innovation = ctx.inp.gps_fix_innovation_m;
    let converged = innovation.is_nan() || innovation <= converged_within_m;
    age <= max_age_s && age <= since_start && converged
}
