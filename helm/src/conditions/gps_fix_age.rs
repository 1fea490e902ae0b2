//! `gps_fix_age`: SUCCESS when the last GPS fix is at most `max` seconds old. With no fix yet
//! the age is +∞ and the condition fails.

use super::status;
use crate::{HelmInputs, Status};

pub(crate) fn check(inp: &HelmInputs, max_s: f64) -> Status {
    status(inp.gps_fix_age_s <= max_s)
}
