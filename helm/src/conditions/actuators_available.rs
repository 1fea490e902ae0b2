//! `actuators_available`: SUCCESS when every listed effector (vehicle-file order) is
//! available.

use super::status;
use crate::{HelmInputs, Status};

use seahelm_mission::plan::effector_mask;

/// Bit mask of the available effectors.
fn mask(available: &[bool; seahelm_plugin_api::MAX_EFFECTORS]) -> u16 {
    available
        .iter()
        .enumerate()
        .fold(0u16, |m, (i, &a)| if a { m | (1 << i) } else { m })
}

/// Whether every effector of `required` (a bit mask, bit i for effector i) is available:
/// this condition, and the `actuators` health check's opposite.
pub(crate) fn all_available(inp: &HelmInputs, required: u16) -> bool {
    mask(&inp.actuators_available) & required == required
}

pub(crate) fn check(inp: &HelmInputs, indices: &[u8]) -> Status {
    status(all_available(inp, effector_mask(indices)))
}
