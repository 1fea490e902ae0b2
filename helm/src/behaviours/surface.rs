//! `surface`: go to 0 m on the spot (S = D = the position at start), holding the heading at
//! start unless one is given. The lower pitch limit is raised to at least 0 (never nose down
//! on the way up). Once the depth is achieved (2), d̂ ≤ d_tol, it stays at the surface at zero
//! speed for a GPS fix: SUCCESS on the first fix that completes `wait_gps_fix` with its
//! defaults (newer than the behaviour, at most 5 s old, landing within 5 m of the estimate),
//! or when `await_fix` has passed at the surface without one (the vehicle is up either way).
//! With `await_fix` = 0 it completes on (2) alone.
//!
//! The wait is what makes the surfaced estimate good: the GPS gives no fix until the antenna
//! has been clear of the water for its acquisition time, so a `surface` that completed on the
//! depth would end a mission with the whole dead-reckoning drift still in the estimate.

use super::{depth_error, wait_gps_fix, BehaviourState};
use crate::tree::Ctx;
use crate::Status;
use abi_stable::std_types::ROption;
use seahelm_mission::plan::{Behaviour, SURFACE_FIX_CONVERGED_WITHIN_M, SURFACE_FIX_MAX_AGE_S};
use seahelm_plugin_api::{Constraints, Goal};

pub(crate) fn step(
    b: &Behaviour,
    st: &mut BehaviourState,
    ctx: &Ctx,
    await_fix_s: f64,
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
    if st.holding_since.is_nan() {
        if depth_error(ctx, st, 0.0).abs() > c.depth_tolerance_m {
            return None;
        }
        if await_fix_s <= 0.0 {
            return Some(Status::Success);
        }
        st.holding_since = ctx.inp.t;
    }
    goal.cruise_speed_mps = 0.0;
    let fixed = wait_gps_fix::converged(
        st,
        ctx,
        SURFACE_FIX_MAX_AGE_S,
        SURFACE_FIX_CONVERGED_WITHIN_M,
    );
    (fixed || ctx.inp.t - st.holding_since >= await_fix_s).then_some(Status::Success)
}
