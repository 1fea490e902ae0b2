//! `dive`: change depth on the spot (S = D = the position at start), holding the heading at
//! start unless one is given. SUCCESS when the depth is achieved (2), |d̄| ≤ d_tol.

use super::{depth_error, BehaviourState};
use crate::tree::Ctx;
use crate::Status;
use abi_stable::std_types::ROption;
use seahelm_mission::plan::Behaviour;
use seahelm_plugin_api::Goal;

pub(crate) fn step(
    b: &Behaviour,
    st: &BehaviourState,
    ctx: &Ctx,
    goal: &mut Goal,
) -> Option<Status> {
    if b.heading_rad.is_none() {
        goal.heading_rad = ROption::RSome(st.hold_heading);
    }
    (depth_error(ctx, st, b.depth_m).abs() <= b.constraints.depth_tolerance_m)
        .then_some(Status::Success)
}
