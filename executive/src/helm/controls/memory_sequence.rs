//! `memory_sequence`: a sequence that keeps its place when halted (BehaviorTree.CPP's
//! SequenceWithMemory). Under a reactive guard, a survey interrupted at leg 3 resumes at leg 3
//! — the leg itself starts afresh — instead of starting again from leg 1.
//!
//! - child SUCCESS: go on to the next child in the same tick; after the last, SUCCESS and the
//!   place is reset to the first child.
//! - child FAILURE: FAILURE; the place stays on the failed child, which is retried first when
//!   the sequence runs again.
//! - child RUNNING: RUNNING; the next tick resumes at this child.
//!
//! Halt: halts the running child but keeps the place.

use crate::helm::tree::{Ctx, Tree};
use crate::helm::Status;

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
    t.reset(i);
    Status::Success
}
