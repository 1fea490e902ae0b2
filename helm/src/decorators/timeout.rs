//! `timeout`: lets its child run for at most `after` seconds of mission time, counted from
//! the decorator's first tick in this run.
//!
//! - time left: tick the child and return its status (SUCCESS/FAILURE end the run);
//! - time up (t − t₀ ≥ after): halt the child, log `timeout_expired`, FAILURE.
//!
//! (A behaviour's own `timeout:` field is different: it ends the behaviour per (1), counted as
//! success by default.) Halt: halts the child and forgets t₀.

use crate::tree::{Ctx, Tree};
use crate::Status;
use seahelm_common::events::Event;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx, after_s: f64) -> Status {
    let now = ctx.inp.t;
    if !t.state(i).running {
        let st = t.state(i);
        st.running = true;
        st.t0 = now;
    }
    if now - t.state(i).t0 >= after_s {
        t.event(i, ctx, |node| Event::TimeoutExpired { node, after_s });
        t.halt(i, ctx);
        return Status::Failure;
    }
    let c = t.child(i, 0);
    let s = t.tick(c, ctx);
    if s != Status::Running {
        t.halt(i, ctx);
    }
    s
}
