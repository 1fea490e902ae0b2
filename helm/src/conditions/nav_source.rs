//! `nav_source`: SUCCESS when the navigation solution comes from one of the listed levels of
//! the hierarchy (Sec. 4.1).

use super::status;
use crate::{HelmInputs, Status};
use seahelm_plugin_api::NavSource;

/// Bit of a source in the mask built at load.
pub fn bit(s: NavSource) -> u8 {
    1 << match s {
        NavSource::Ins => 0,
        NavSource::DeadReckoningDvl => 1,
        NavSource::DeadReckoningModel => 2,
        NavSource::Invalid => 3,
    }
}

pub(crate) fn check(inp: &HelmInputs, mask: u8) -> Status {
    status(mask & bit(inp.nav.source) != 0)
}
