//! `sequence`: ticks its children in order, remembering the running one.
//!
//! - child SUCCESS: go on to the next child in the same tick; after the last, SUCCESS.
//! - child FAILURE: FAILURE; the next run starts again from the first child.
//! - child RUNNING: RUNNING; the next tick resumes at this child (earlier children are not
//!   re-ticked — the memory that makes a list of legs advance).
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
            Status::Failure => {
                t.halt(i, ctx);
                return Status::Failure;
            }
            Status::Success => t.state(i).cursor += 1,
        }
    }
    t.halt(i, ctx);
    Status::Success
}
