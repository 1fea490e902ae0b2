//! `repeat`: runs its child to success `times` times.
//!
//! - child SUCCESS: count it; after `times` successes SUCCESS, otherwise RUNNING and the child
//!   starts again on the next tick.
//! - child FAILURE: FAILURE.
//! - child RUNNING: RUNNING.
//!
//! Halt: halts the child and forgets the count.

use crate::tree::{Ctx, Tree};
use crate::Status;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx, times: u32) -> Status {
    t.state(i).running = true;
    let c = t.child(i, 0);
    match t.tick(c, ctx) {
        Status::Running => Status::Running,
        Status::Failure => {
            t.halt(i, ctx);
            Status::Failure
        }
        Status::Success => {
            let st = t.state(i);
            st.cursor += 1;
            if st.cursor >= times {
                t.halt(i, ctx);
                Status::Success
            } else {
                Status::Running
            }
        }
    }
}
