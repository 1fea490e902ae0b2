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

use crate::Status;

pub(crate) fn status(ok: bool) -> Status {
    if ok {
        Status::Success
    } else {
        Status::Failure
    }
}
