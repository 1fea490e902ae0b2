//! `nav_source`: SUCCESS when the navigation solution comes from one of the listed levels of
//! the hierarchy (Sec. 4.1).

use super::status;
use crate::{HelmInputs, Status};
use seahelm_mission::plan::NavSourceName;

pub(crate) fn check(inp: &HelmInputs, any_of: &[NavSourceName]) -> Status {
    status(any_of.contains(&NavSourceName::of(inp.nav.source)))
}
