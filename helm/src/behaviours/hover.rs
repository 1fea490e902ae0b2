//! `hover` and `hold_position` (strafe-capable vehicles): keep station at a point — the given
//! one (hover) or the position at start (hold_position) — at the target depth, with the
//! given heading or else the heading at start. The goal is the waypoint S = D = that point.
//! SUCCESS after `duration` seconds.
//!
//! Station keeping needs a speed that falls to zero at the point: at the cruise speed s_cr
//! all the way in, the guidance would overshoot and come back at full speed for ever (a
//! limit cycle of the thrusters between their limits). Within the acceptance radius R_tol
//! of (3) the speed demand is s_cr·r/R_tol, r the distance to the point: a proportional
//! position loop of gain s_cr/R_tol, whose integral action is the velocity regulator's.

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
    let reach = b.constraints.acceptance_radius_m;
    if reach > 0.0 {
        let r = super::range_to_go(ctx, st.to);
        goal.cruise_speed_mps = b.speed_mps * (r / reach).min(1.0);
    }
    if b.heading_rad.is_none() {
        goal.heading_rad = ROption::RSome(st.hold_heading);
    }
    (ctx.inp.t - st.start_s >= duration_s).then_some(Status::Success)
}
