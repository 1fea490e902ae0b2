//! Seahelm's link to a real vehicle, a hardware-in-the-loop rig or a simulator in another
//! process: the executive and the vehicle exchange standard ROS 2 messages over Zenoh, following
//! the wire conventions of `rmw_zenoh` so that a ROS 2 system sees Seahelm's topics.
//! `docs/LINK.md` is the user's description of the topics, types, frames, units and QoS.
//!
//! This crate is the wire, with no I/O of its own:
//! - [`cdr`]: the CDR encoding (XCDR1, little-endian, 4-byte encapsulation header), bounded: a
//!   truncated or malformed payload is an error value, never a panic;
//! - [`msg`]: exactly the ROS 2 message types the link uses, encoded and decoded by hand;
//! - [`type_hash`]: each type's REP-2011 description and its `RIHS01_…` hash;
//! - [`frames`]: ROS's ENU / FLU (REP 103, REP 105) against Seahelm's NED / FRD, converted here
//!   and nowhere else;
//! - [`readings`]: Seahelm's sensor readings and actuator commands as those messages and back,
//!   with the checks that keep a bad message from becoming a reading;
//! - [`topics`]: the link's topics, their names under the vehicle's prefix and their types;
//! - [`truth`]: a simulator's true state, for the telemetry of a simulated flight;
//! - [`inbox`]: both ends without the transport: a vehicle's messages for one tick, and the
//!   executive's checks and pairing of what arrives;
//! - [`rmw`]: `rmw_zenoh`'s key expressions, the sample attachment and the liveliness tokens.

pub mod cdr;
pub mod frames;
pub mod inbox;
pub mod msg;
pub mod readings;
pub mod rmw;
pub mod topics;
pub mod truth;
pub mod type_hash;
