//! `reactive_sequence`: re-checks every child from the first on every tick — the guards
//! before a running behaviour are evaluated again each time.
//!
//! - child SUCCESS: go on to the next child; after the last, SUCCESS.
//! - child FAILURE: halt every other child (so a running behaviour after a failed guard is
//!   halted), FAILURE.
//! - child RUNNING: halt the children after it (one that was running before stops), RUNNING.
//!
//! Halt: halts every running child.

use crate::tree::{Ctx, Tree};
use crate::Status;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx) -> Status {
    t.state(i).running = true;
    for k in 0..t.len_children(i) {
        let c = t.child(i, k);
        match t.tick(c, ctx) {
            Status::Success => {}
            Status::Failure => {
                t.halt(i, ctx);
                return Status::Failure;
            }
            Status::Running => {
                t.halt_children_from(i, k + 1, ctx);
                return Status::Running;
            }
        }
    }
    t.halt(i, ctx);
    Status::Success
}
