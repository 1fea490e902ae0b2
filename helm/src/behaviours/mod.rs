//! Behaviours: the leaves that fly. While RUNNING a behaviour writes the goal (track S→D,
//! target depth, cruise speed, optional heading, roll), the constraints and the triplet of
//! guidance modes into the helm output. It completes per (1)–(3):
//!
//! > timeout expired, or (depth achieved (2): |d̄| ≤ d_tol, and track completed (3): r_togo ≤ R_tol)
//!
//! with each kind deciding which of (2), (3) applies (see its file). An expired timeout is
//! logged as `behaviour_timeout` and counts as SUCCESS (the paper's rule) unless the behaviour
//! says `on_timeout: failure`. A behaviour never fails otherwise.
//!
//! Inputs of the completion tests:
//! - r_togo = ‖p_D − p̂‖ on the horizontal plane, computed here from the navigation estimate,
//!   so it always refers to this behaviour's D;
//! - d̄ is the guidance feedback's depth error once the behaviour has been ticked before (the
//!   feedback of its first tick was computed for the previous goal), else d_des − d̂. Using the
//!   feedback matters under (6): the guidance sees the depth demand after the
//!   minimum-altitude saturation, and "depth achieved" must refer to that demand.
//!
//! Halt: logs the behaviour as halted and forgets its state; a later run starts afresh.

pub mod dive;
pub mod hover;
pub mod profile;
pub mod surface;
pub mod track;
pub mod wait_gps_fix;

use super::events::{BehaviourRecord, EndStatus};
use super::tree::Ctx;
use super::Status;
use abi_stable::std_types::ROption;
use seahelm_common::events::{Event, NodeId};
use seahelm_mission::plan::{Behaviour, BehaviourKind, OnTimeout};
use seahelm_plugin_api::Goal;

/// Run state of one behaviour node.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BehaviourState {
    pub running: bool,
    pub start_s: f64,
    /// Ticks completed in this run.
    pub ticks: u32,
    /// Track start S and destination D, [north, east] m.
    pub from: [f64; 2],
    pub to: [f64; 2],
    /// Heading held by on-the-spot behaviours (the heading at start), rad.
    pub hold_heading: f64,
    /// Profile: current depth demand, m.
    pub target_m: f64,
    /// Profile: true while the demand is the lower (deeper) depth.
    pub descending: bool,
    /// Profile: time the current depth was achieved (2), NaN while changing depth. Surface:
    /// time the surface was reached, NaN before.
    pub holding_since: f64,
}

/// r_togo of (3): horizontal distance from the vehicle to D, m.
pub(crate) fn range_to_go(ctx: &Ctx, to: [f64; 2]) -> f64 {
    let [n, e] = ctx.inp.nav.ne_m();
    (to[0] - n).hypot(to[1] - e)
}

/// d̄ of (2) for a behaviour whose depth demand has not changed since its previous tick.
pub(crate) fn depth_error(ctx: &Ctx, st: &BehaviourState, target_m: f64) -> f64 {
    match ctx.inp.feedback.depth_error_m {
        ROption::RSome(e) if st.ticks > 0 && e.is_finite() => e,
        _ => target_m - ctx.inp.nav.depth_m(),
    }
}

fn start(b: &Behaviour, st: &mut BehaviourState, id: u32, ctx: &mut Ctx) {
    let p0 = ctx.inp.nav.ne_m();
    *st = BehaviourState {
        running: true,
        start_s: ctx.inp.t,
        ticks: 0,
        from: p0,
        to: p0,
        hold_heading: ctx.inp.nav.euler_rad[2],
        target_m: b.depth_m,
        descending: false,
        holding_since: f64::NAN,
    };
    let previous = ctx.sh.last_destination.unwrap_or(p0);
    match &b.kind {
        BehaviourKind::Track { from, to } => {
            st.from = from.unwrap_or(previous);
            st.to = *to;
        }
        BehaviourKind::Profile { from, to, .. } => {
            st.from = from.unwrap_or(previous);
            st.to = *to;
            profile::start(b, st, ctx);
        }
        BehaviourKind::Hover { at: Some(p), .. } => {
            st.from = *p;
            st.to = *p;
        }
        _ => {}
    }
    if goes_somewhere(b) {
        // Until it gets there, there is no destination for the next track to start from.
        ctx.sh.last_destination = None;
    }
    ctx.sh
        .logs
        .event(ctx.inp.t, Event::BehaviourStarted { node: NodeId(id) });
}

/// A behaviour with a destination of its own, where the next track starts when it gets there.
fn goes_somewhere(b: &Behaviour) -> bool {
    matches!(
        b.kind,
        BehaviourKind::Track { .. }
            | BehaviourKind::Profile { .. }
            | BehaviourKind::Hover { at: Some(_), .. }
    )
}

/// Ends a running behaviour: one behaviour-log record and one `behaviour_ended` event.
pub(crate) fn end(st: &mut BehaviourState, id: u32, status: EndStatus, ctx: &mut Ctx) {
    ctx.sh.logs.behaviours.push(BehaviourRecord {
        node: id,
        status,
        start_s: st.start_s,
        end_s: ctx.inp.t,
    });
    ctx.sh.logs.event(
        ctx.inp.t,
        Event::BehaviourEnded {
            node: NodeId(id),
            status,
        },
    );
    st.running = false;
}

/// Ticks a behaviour node: starts it if idle, writes the goal, constraints and modes, and
/// returns RUNNING or its completion.
pub(crate) fn tick(b: &Behaviour, st: &mut BehaviourState, id: u32, ctx: &mut Ctx) -> Status {
    if !st.running {
        start(b, st, id, ctx);
    }
    ctx.sh.out.active = Some(id);
    if ctx.sh.skip_pending {
        ctx.sh.skip_pending = false;
        ctx.sh
            .logs
            .event(ctx.inp.t, Event::BehaviourSkipped { node: NodeId(id) });
        end(st, id, EndStatus::Success, ctx);
        return Status::Success;
    }
    let mut goal = Goal {
        start_ne_m: st.from,
        destination_ne_m: st.to,
        target_depth_m: b.depth_m,
        cruise_speed_mps: b.speed_mps,
        heading_rad: match b.heading_rad {
            Some(h) => ROption::RSome(h),
            None => ROption::RNone,
        },
        roll_rad: b.roll_rad,
    };
    let mut c = b.constraints;
    let done = match &b.kind {
        BehaviourKind::Track { .. } => track::step(b, st, ctx),
        BehaviourKind::Profile { .. } => profile::step(b, st, ctx, &mut goal, &mut c),
        BehaviourKind::Hover { duration_s, .. } => hover::step(b, st, ctx, *duration_s, &mut goal),
        BehaviourKind::Dive => dive::step(b, st, ctx, &mut goal),
        BehaviourKind::Surface { await_fix_s } => {
            surface::step(b, st, ctx, *await_fix_s, &mut goal, &mut c)
        }
        BehaviourKind::WaitGpsFix {
            max_age_s,
            converged_within_m,
        } => wait_gps_fix::step(st, ctx, *max_age_s, *converged_within_m, &mut goal),
    };
    if done == Some(Status::Success) && goes_somewhere(b) {
        // Reached: the next track without a `from` starts at this destination. One that
        // timed out, was skipped or halted left the vehicle elsewhere, and the next starts
        // where the vehicle is (a track from the unreached point would begin with the whole
        // miss as cross-track error).
        ctx.sh.last_destination = Some(st.to);
    }
    let done = done.or_else(|| {
        (ctx.inp.t - st.start_s >= c.timeout_s).then(|| {
            let ok = b.on_timeout == OnTimeout::Success;
            let (counted_as, status) = if ok {
                (EndStatus::Success, Status::Success)
            } else {
                (EndStatus::Failure, Status::Failure)
            };
            ctx.sh.logs.event(
                ctx.inp.t,
                Event::BehaviourTimeout {
                    node: NodeId(id),
                    counted_as,
                },
            );
            status
        })
    });
    st.ticks = st.ticks.saturating_add(1);
    ctx.sh.out.goal = goal;
    ctx.sh.out.constraints = c;
    ctx.sh.out.modes = b.modes;
    match done {
        Some(s) => {
            end(st, id, super::events::end_status(s), ctx);
            s
        }
        None => Status::Running,
    }
}
