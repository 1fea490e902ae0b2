//! Horizontal-plane guidance modes beyond the paper's track following (8)–(11):
//! integral LOS ([`integral_los`], Børhaug et al. 2008; Caharija et al. 2016) and adaptive
//! LOS ([`adaptive_los`], Fossen 2023).
//!
//! Both follow the track S→D of the goal on the North-East plane of {n}, with ψ measured from
//! North towards East, and write (role `GuidanceHorizontal`):
//! - surge u_d = cruise speed s_cr (active), as (11);
//! - yaw ψ_d (active), wrapped to (−π, π];
//! - sway inactive;
//! - feedback: range to go ‖p_D − p̂‖ (3), and the signed cross-track error y_e, positive when
//!   the vehicle is to starboard of the track looking from S to D.
//!
//! Waypoint switching is smooth: the heading demand never moves by more than
//! `max_heading_rate_degps · dt` from one tick to the next, across a track change too (the
//! limiter keeps its last output through `reset`). Each mode's correction state (the ILOS
//! integral, the ALOS crab estimate) belongs to one track: it is reset when the host calls
//! `reset` or when the mode sees S or D change. When S = D there is no track: the mode steers
//! straight at D (plain LOS), holds its correction state unused, and reports no cross-track
//! error — the same fallback the paper's (10) gives the track-following mode.

pub mod adaptive_los;
pub mod integral_los;
pub mod los;
pub mod track;

pub use adaptive_los::AdaptiveLos;
pub use integral_los::IntegralLos;
use seahelm_plugin_api::{ParamSpec, Params, PluginError};

/// Look-ahead distance Δ; 50 m is the paper's value for Autosub5 and ALR (Sec. 5).
pub(crate) const LOOK_AHEAD: ParamSpec = ParamSpec::number(
    "look_ahead_m",
    "m",
    50.0,
    0.1,
    10_000.0,
    "look-ahead distance Δ along the track",
);

/// The bound on the heading demand's rate of change.
pub(crate) const MAX_HEADING_RATE: ParamSpec = ParamSpec::number(
    "max_heading_rate_degps",
    "deg/s",
    10.0,
    0.01,
    3600.0,
    "largest rate of change of the heading demand (bounds the step at a waypoint switch)",
);

/// (look-ahead m, heading rate deg/s) from validated parameters.
pub(crate) fn common_params(p: &Params) -> Result<(f64, f64), PluginError> {
    Ok((p.f64("look_ahead_m")?, p.f64("max_heading_rate_degps")?))
}

seahelm_plugin_api::export_plugins! {
    guidance: IntegralLos,
    guidance: AdaptiveLos,
}
