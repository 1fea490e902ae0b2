//! `fallback`: tries its children in order until one succeeds, remembering the running one.
//!
//! - child FAILURE: go on to the next child in the same tick; after the last, FAILURE.
//! - child SUCCESS: SUCCESS; the next run starts again from the first child.
//! - child RUNNING: RUNNING; the next tick resumes at this child.
//!
//! Halt: halts the running child and forgets the position.

use crate::tree::{Ctx, Tree};
use crate::Status;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx) -> Status {
    t.state(i).running = true;
    while t.state(i).cursor < t.len_children(i) {
        let k = t.state(i).cursor;
        let c = t.child(i, k);
        match t.tick(c, ctx) {
            Status::Running => return Status::Running,
            Status::Success => {
                t.halt(i, ctx);
                return Status::Success;
            }
            Status::Failure => t.state(i).cursor += 1,
        }
    }
    t.halt(i, ctx);
    Status::Failure
}
