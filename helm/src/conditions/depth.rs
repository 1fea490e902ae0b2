//! `depth`: SUCCESS when min ≤ d̂ ≤ max (navigation depth, m, positive down). A NaN depth is
//! FAILURE.

use super::status;
use crate::{HelmInputs, Status};

pub(crate) fn check(inp: &HelmInputs, min_m: f64, max_m: f64) -> Status {
    let d = inp.nav.depth_m();
    status(d >= min_m && d <= max_m)
}
