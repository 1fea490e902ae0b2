//! `actuators_available`: SUCCESS when every listed effector (vehicle-file order) is
//! available.

use super::status;
use crate::{HelmInputs, Status};

/// Bit mask of the available effectors.
pub fn mask(available: &[bool; seahelm_plugin_api::MAX_EFFECTORS]) -> u16 {
    available
        .iter()
        .enumerate()
        .fold(0u16, |m, (i, &a)| if a { m | (1 << i) } else { m })
}

pub(crate) fn check(inp: &HelmInputs, indices: &[u8]) -> Status {
    let available = |i: &u8| inp.actuators_available.get(usize::from(*i)) == Some(&true);
    status(indices.iter().all(available))
}
