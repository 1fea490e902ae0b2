//! `parallel`: ticks every child that has not yet completed, every tick.
//!
//! - SUCCESS once `success_threshold` children have succeeded (default: all);
//! - FAILURE once `failure_threshold` children have failed (default: 1), or when so many have
//!   completed that the success threshold can no longer be reached;
//! - otherwise RUNNING. Completed children are not ticked again in the same run.
//!
//! When it completes, or is halted, it halts the children still running and forgets which
//! had completed.
//!
//! Two behaviours in parallel both write the goal; the one ticked last (later in the list)
//! wins. Parallel is meant for a behaviour beside conditions or monitors.

use crate::tree::{Ctx, Tree};
use crate::Status;

pub(crate) fn tick(t: &mut Tree, i: usize, ctx: &mut Ctx, success: u32, failure: u32) -> Status {
    t.state(i).running = true;
    let n = t.len_children(i);
    let (mut ok, mut bad) = (0u32, 0u32);
    for k in 0..n {
        let c = t.child(i, k);
        let s = match t.state(c).done {
            Some(s) => s,
            None => {
                let s = t.tick(c, ctx);
                if s != Status::Running {
                    t.state(c).done = Some(s);
                }
                s
            }
        };
        match s {
            Status::Success => ok += 1,
            Status::Failure => bad += 1,
            Status::Running => {}
        }
    }
    let result = if ok >= success {
        Status::Success
    } else if bad >= failure || n - bad < success {
        Status::Failure
    } else {
        return Status::Running;
    };
    t.halt(i, ctx);
    // `halt` only visits a running node's children; clear the completion marks as well.
    for k in 0..n {
        let c = t.child(i, k);
        t.state(c).done = None;
    }
    result
}
