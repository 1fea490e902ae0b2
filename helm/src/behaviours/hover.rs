//! `hover` and `hold_position` (strafe-capable vehicles): keep station at a point — the given
//! one (hover) or the position at start (hold_position) — at the target depth, with the
//! given heading or else the heading at start. The goal is the waypoint S = D = that point.
//! SUCCESS after `duration` seconds.

use super::BehaviourState;
use crate::tree::Ctx;
use crate::Status;
use abi_stable::std_types::ROption;
use seahelm_mission::plan::Behaviour;
use seahelm_plugin_api::Goal;

pub(crate) fn step(
    b: &Behaviour,
    st: &BehaviourState,
    ctx: &Ctx,
    duration_s: f64,
    goal: &mut Goal,
) -> Option<Status> {
    goal.start_ne_m = st.to;
    if b.heading_rad.is_none() {
        goal.heading_rad = ROption::RSome(st.hold_heading);
    }
    (ctx.inp.t - st.start_s >= duration_s).then_some(Status::Success)
}
