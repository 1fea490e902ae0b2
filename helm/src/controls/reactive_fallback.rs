//! `reactive_fallback`: re-tries every child from the first on every tick, so a
//! higher-priority child that starts to succeed pre-empts a lower one that was running.
//!
//! - child FAILURE: go on to the next child; after the last, FAILURE.
//! - child SUCCESS: halt every other child, SUCCESS.
//! - child RUNNING: halt the children after it, RUNNING.
//!
//! Halt: halts every running child.

use crate::tree::{Ctx, Tree};
use crate::Status;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx) -> Status {
    t.state(i).running = true;
    for k in 0..t.len_children(i) {
        let c = t.child(i, k);
        match t.tick(c, ctx) {
            Status::Failure => {}
            Status::Success => {
                t.halt(i, ctx);
                return Status::Success;
            }
            Status::Running => {
                t.halt_children_from(i, k + 1, ctx);
                return Status::Running;
            }
        }
    }
    t.halt(i, ctx);
    Status::Failure
}
