//! Seahelm's vehicle link over Zenoh, the ROS 2 way (`docs/LINK.md`): the executive's side,
//! [`LinkedVehicle`], a [`seahelm_vehicle_io::VehicleIo`] whose readings arrive from the link
//! and whose commands leave on it; and the vehicle's side, [`VehicleEndpoint`], which a
//! simulator in its own process (`seahelm sim --listen`) or a vehicle team's bridge uses.
//!
//! The wire itself — messages, frames, key expressions, attachments, liveliness tokens, and
//! the checks on what arrives — is `seahelm-link`'s; this crate adds only the transport.
//!
//! The session is never left to discover peers by itself: multicast scouting is off, gossip
//! never connects to an address it hears of, a side that connects listens nowhere, and a side that listens does so only on the
//! endpoint it is given. Nothing is sent to any address but the one named.

mod executive;
mod node;
mod timing;
mod vehicle;

pub use executive::{Clocking, LinkedVehicle};
pub use node::{Endpoint, LinkOptions, Role};
pub use timing::TickTimer;
pub use vehicle::{Command, VehicleEndpoint};

/// A timeout of `s` seconds as a [`std::time::Duration`]: clamped to [0 s, 24 h], and 0 for
/// a NaN or an infinity, so a setting from a file or a flag can never panic here.
pub fn timeout(s: f64) -> std::time::Duration {
    std::time::Duration::from_secs_f64(if s.is_finite() {
        s.clamp(0.0, 86_400.0)
    } else {
        0.0
    })
}

/// Why the link could not start or went down.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// An endpoint that is not `tcp/HOST:PORT`.
    #[error("`{0}` is not a link endpoint: expected tcp/HOST:PORT, e.g. tcp/127.0.0.1:7447")]
    Endpoint(String),
    /// The Zenoh session could not open (a port in use, an address not of this machine).
    #[error("the link on {endpoint} cannot start: {reason}")]
    Start { endpoint: String, reason: String },
    /// Nothing answered within the start-up time.
    #[error("no {what} on {endpoint} within {timeout_s} s")]
    NoPeer {
        what: &'static str,
        endpoint: String,
        timeout_s: f64,
    },
    /// The vehicle answered, but not on every topic the mission relies on.
    #[error("the vehicle on {endpoint} sent nothing valid on {} within {timeout_s} s; the mission relies on them (pre-dive check)", missing.join(", "))]
    MissingReadings {
        endpoint: String,
        timeout_s: f64,
        missing: Vec<String>,
    },
    #[error("the link's topic names: {0}")]
    Names(String),
}
