//! `altitude`: SUCCESS when min ≤ ĥ ≤ max (altitude above the seabed, m). FAILURE when the DVL
//! has no bottom lock: an unknown altitude is never assumed safe.

use super::status;
use crate::{HelmInputs, Status};
use abi_stable::std_types::ROption;

pub(crate) fn check(inp: &HelmInputs, min_m: f64, max_m: f64) -> Status {
    match inp.nav.altitude_m {
        ROption::RSome(h) => status(h >= min_m && h <= max_m),
        ROption::RNone => Status::Failure,
    }
}
