//! `force_failure`: FAILURE whenever its child completes (SUCCESS or FAILURE); RUNNING passes
//! through.
//!
//! Halt: halts the child.

use crate::tree::{Ctx, Tree};
use crate::Status;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx) -> Status {
    t.state(i).running = true;
    let c = t.child(i, 0);
    let s = match t.tick(c, ctx) {
        Status::Running => return Status::Running,
        Status::Success | Status::Failure => Status::Failure,
    };
    t.halt(i, ctx);
    s
}
