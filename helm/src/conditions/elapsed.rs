//! `elapsed`: SUCCESS when at_least ≤ t − t_start < less_than, with t_start the time of the
//! helm's first tick.

use super::status;
use crate::{HelmInputs, Status};

pub(crate) fn check(inp: &HelmInputs, t_start: f64, at_least_s: f64, less_than_s: f64) -> Status {
    let e = inp.t - t_start;
    status(e >= at_least_s && e < less_than_s)
}
