//! `wait_gps_fix`: stay at the surface on the spot, at zero speed, until a GPS fix arrives.
//! SUCCESS when the fix age is at most `max_age` and younger than the behaviour (the fix came
//! after the start, so it really resets the navigation error, Sec. 5.2).

use super::BehaviourState;
use crate::tree::Ctx;
use crate::Status;
use abi_stable::std_types::ROption;
use seahelm_plugin_api::Goal;

pub(crate) fn step(
    st: &BehaviourState,
    ctx: &Ctx,
    max_age_s: f64,
    goal: &mut Goal,
) -> Option<Status> {
    goal.target_depth_m = 0.0;
    goal.cruise_speed_mps = 0.0;
    goal.heading_rad = ROption::RSome(st.hold_heading);
    let age = ctx.inp.gps_fix_age_s;
    let since_start = ctx.inp.t - st.start_s;
    (age <= max_age_s && age <= since_start).then_some(Status::Success)
}
