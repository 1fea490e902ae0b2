//! Standard guidance modes (paper Sec. 4.3), one plane each:
//!
//! | id | plane | writes |
//! |---|---|---|
//! | `seahelm.guidance.roll_passthrough` | frontal | φ_d = φ_des |
//! | `seahelm.guidance.frontal_disabled` | frontal | nothing |
//! | `seahelm.guidance.flight_depth` | vertical | θ_d from a depth PID; w_d inactive |
//! | `seahelm.guidance.hover_depth` | vertical | w_d from a depth PID; θ_d = 0 |
//! | `seahelm.guidance.vertical_disabled` | vertical | nothing |
//! | `seahelm.guidance.track_following` | horizontal | u_d, ψ_d by (8)–(11) |
//! | `seahelm.guidance.track_following_strafe` | horizontal | u_d, v_d, ψ_d by (12) |
//! | `seahelm.guidance.horizontal_disabled` | horizontal | nothing |
//!
//! Vertical modes report the depth error d̄ = d_des − d̂ (2); horizontal modes the range to go
//! (3) and the signed cross-track error (positive to starboard of the track looking S→D).

pub mod depth_pid;
pub mod disabled;
pub mod flight_depth;
pub mod hover_depth;
pub mod roll_passthrough;
pub mod track_following;
pub mod track_following_strafe;

pub use disabled::{FrontalDisabled, HorizontalDisabled, VerticalDisabled};
pub use flight_depth::FlightDepth;
pub use hover_depth::HoverDepth;
pub use roll_passthrough::RollPassthrough;
pub use track_following::TrackFollowing;
pub use track_following_strafe::TrackFollowingStrafe;

use seahelm_plugin_api::PluginError;

seahelm_plugin_api::export_plugins! {
    guidance: RollPassthrough,
    guidance: FrontalDisabled,
    guidance: FlightDepth,
    guidance: HoverDepth,
    guidance: VerticalDisabled,
    guidance: TrackFollowing,
    guidance: TrackFollowingStrafe,
    guidance: HorizontalDisabled,
}

/// Rejects a non-finite input value, naming it (error path only: allocates the message).
pub(crate) fn finite(name: &str, x: f64) -> Result<f64, PluginError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PluginError::invalid_input(format!("{name} is {x}")))
    }
}

/// The step Δt of an integrating mode: finite and > 0.
pub(crate) fn step_dt(dt_s: f64) -> Result<f64, PluginError> {
    if dt_s.is_finite() && dt_s > 0.0 {
        Ok(dt_s)
    } else {
        Err(PluginError::invalid_input(format!(
            "dt_s must be finite and > 0 s, found {dt_s}"
        )))
    }
}

/// Clamps to [lo, hi] without panicking; an empty interval (lo > hi) is an input error.
pub(crate) fn clamp_to(name: &str, x: f64, lo: f64, hi: f64) -> Result<f64, PluginError> {
    // NaN limits fail this test too.
    if lo
        .partial_cmp(&hi)
        .is_none_or(|o| o == std::cmp::Ordering::Greater)
    {
        return Err(PluginError::invalid_input(format!(
            "{name}: lower limit {lo} is above upper limit {hi}"
        )));
    }
    Ok(x.max(lo).min(hi))
}

#[cfg(test)]
pub(crate) mod testutil {
    use seahelm_plugin_api::*;

    pub fn ctx() -> Context {
        Context {
            log: Logger::new(HostServices::SILENT, "test"),
        }
    }

    pub fn make<T: Plugin>(json: &str) -> T {
        T::new(&Params::parse(json, T::PARAMS).unwrap(), &ctx()).unwrap()
    }

    pub fn input() -> GuidanceInput {
        GuidanceInput {
            nav: NavState::AT_ORIGIN,
            goal: Goal::IDLE,
            constraints: Constraints::DEFAULT,
            dt_s: 1.0,
        }
    }
}
