//! Conditions: SUCCESS when true, FAILURE when false, never RUNNING; nothing to halt. They read
//! only the tick's inputs, so they are the guards of reactive nodes.

pub mod actuators_available;
pub mod altitude;
pub mod depth;
pub mod distance_from;
pub mod elapsed;
pub mod gps_fix_age;
pub mod inside_polygon;
pub mod nav_source;

use crate::{HelmInputs, Status};
use seahelm_mission::plan::Condition;

/// The condition's status on this tick; `t_start` is the time of the helm's first tick.
pub(crate) fn check(c: &Condition, inp: &HelmInputs, t_start: f64) -> Status {
    match c {
        Condition::Depth { min_m, max_m } => depth::check(inp, *min_m, *max_m),
        Condition::Altitude { min_m, max_m } => altitude::check(inp, *min_m, *max_m),
        Condition::InsidePolygon { points } => inside_polygon::check(inp, points),
        Condition::DistanceFrom { point, max_m } => distance_from::check(inp, *point, *max_m),
        Condition::Elapsed {
            at_least_s,
            less_than_s,
        } => elapsed::check(inp, t_start, *at_least_s, *less_than_s),
        Condition::NavSource { any_of } => nav_source::check(inp, any_of),
        Condition::GpsFixAge { max_s } => gps_fix_age::check(inp, *max_s),
        Condition::ActuatorsAvailable { indices } => actuators_available::check(inp, indices),
    }
}

pub(crate) fn status(ok: bool) -> Status {
    if ok {
        Status::Success
    } else {
        Status::Failure
    }
}
