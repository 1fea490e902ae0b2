//! `surface`: go to 0 m on the spot (S = D = the position at start), holding the heading at
//! start unless one is given. The lower pitch limit is raised to at least 0 (never nose down
//! on the way up). SUCCESS when the depth is achieved (2): d̂ ≤ d_tol.

use super::{depth_error, BehaviourState};
use crate::tree::Ctx;
use crate::Status;
use abi_stable::std_types::ROption;
use seahelm_mission::plan::Behaviour;
use seahelm_plugin_api::{Constraints, Goal};

pub(crate) fn step(
    b: &Behaviour,
    st: &BehaviourState,
    ctx: &Ctx,
    goal: &mut Goal,
    c: &mut Constraints,
) -> Option<Status> {
    goal.target_depth_m = 0.0;
    if b.heading_rad.is_none() {
        goal.heading_rad = ROption::RSome(st.hold_heading);
    }
    c.pitch_min_rad = c.pitch_min_rad.max(0.0);
    c.pitch_max_rad = c.pitch_max_rad.max(c.pitch_min_rad);
    c.min_altitude_m = 0.0;
    (depth_error(ctx, st, 0.0).abs() <= c.depth_tolerance_m).then_some(Status::Success)
}
