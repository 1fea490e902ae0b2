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

use crate::tree::{Ctx, Tree};
use crate::Status;

/// The walk is the plain sequence's; what differs is the halt (which keeps the place, see
/// `Tree::halt`) and that a completed run goes back to the first child.
pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx) -> Status {
    let s = super::sequence::tick(t, i, ctx);
    if s == Status::Success {
        t.reset(i);
    }
    s
}
