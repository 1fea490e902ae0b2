//! `distance_from`: SUCCESS when the horizontal distance from the vehicle to `point` is at
//! most `max` metres (a circular geofence).

use super::status;
use crate::{HelmInputs, Status};

pub(crate) fn check(inp: &HelmInputs, point: [f64; 2], max_m: f64) -> Status {
    let [n, e] = inp.nav.ne_m();
    status((n - point[0]).hypot(e - point[1]) <= max_m)
}
