//! `track` and `waypoint`: follow S→D (a waypoint is S = D) at the target depth. SUCCESS when
//! the depth is achieved (2) and the track completed (3): |d̄| ≤ d_tol and r_togo ≤ R_tol.

use super::{depth_error, range_to_go, BehaviourState};
use crate::tree::Ctx;
use crate::Status;
use seahelm_mission::plan::Behaviour;

pub(crate) fn step(b: &Behaviour, st: &BehaviourState, ctx: &Ctx) -> Option<Status> {
    let c = &b.constraints;
    let depth_ok = depth_error(ctx, st, b.depth_m).abs() <= c.depth_tolerance_m;
    let track_ok = range_to_go(ctx, st.to) <= c.acceptance_radius_m;
    (depth_ok && track_ok).then_some(Status::Success)
}
