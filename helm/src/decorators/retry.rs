//! `retry`: gives its child up to `times` attempts.
//!
//! - child SUCCESS: SUCCESS.
//! - child FAILURE: if attempts remain, log `retry` and return RUNNING — the child starts
//!   afresh on the next tick (never twice in one tick, so an instantly failing child cannot
//!   spin); after the last attempt, FAILURE.
//! - child RUNNING: RUNNING.
//!
//! Halt: halts the child and forgets the attempt count.

use crate::tree::{Ctx, Tree};
use crate::Status;
use seahelm_common::events::Event;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx, times: u32) -> Status {
    t.state(i).running = true;
    let c = t.child(i, 0);
    match t.tick(c, ctx) {
        Status::Running => Status::Running,
        Status::Success => {
            t.halt(i, ctx);
            Status::Success
        }
        Status::Failure => {
            let st = t.state(i);
            st.cursor += 1;
            if st.cursor >= times {
                t.halt(i, ctx);
                Status::Failure
            } else {
                let attempt = st.cursor + 1;
                t.event(i, ctx, |node| Event::Retry { node, attempt });
                Status::Running
            }
        }
    }
}
