//! `seahelm.guidance.adaptive_los`: adaptive line-of-sight guidance (ALOS).
//!
//! After T. I. Fossen, "An adaptive line-of-sight (ALOS) guidance law for path following of
//! aircraft and marine craft" (IEEE TCST 2023).
//!
//! Frame {n} North-East, ψ from North towards East. With π_p the track angle and y_e the
//! cross-track error (positive to starboard of S→D, see [`crate::track::TrackError`]):
//!
//! ```text
//! ψ_d = π_p − β̂ − atan(y_e / Δ)                   β̂̇ = γ Δ y_e / √(Δ² + y_e²)
//! ```
//!
//! β̂ estimates the crab angle (course minus heading) that a cross current imposes; a
//! vehicle pushed to starboard builds up β̂ > 0 and heads to port of the track. The estimate
//! is projected onto |β̂| ≤ β_max (Fossen's parameter projection), which also bounds it
//! should the vehicle be held off the track. It belongs to one track and is reset when the
//! track changes.

use crate::los::{Correction, LosMode};
use crate::track::TrackError;
use crate::{common_params, LOOK_AHEAD, MAX_HEADING_RATE};
use seahelm_plugin_api::*;

/// The ALOS correction: the crab-angle estimate β̂ and its adaptation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alos {
    /// γ, 1/(m·s).
    pub gamma: f64,
    /// Projection bound β_max, rad.
    pub beta_max_rad: f64,
    /// β̂, rad.
    pub beta_hat: f64,
}

impl Correction for Alos {
    fn heading(&self, e: &TrackError, delta: f64) -> f64 {
        e.path_angle_rad - self.beta_hat - (e.cross_track_m / delta).atan()
    }

    fn integrate(&mut self, e: &TrackError, delta: f64, dt_s: f64) {
        let y = e.cross_track_m;
        let rate = self.gamma * delta * y / (delta * delta + y * y).sqrt();
        self.beta_hat = (self.beta_hat + dt_s * rate).clamp(-self.beta_max_rad, self.beta_max_rad);
    }

    fn reset(&mut self) {
        self.beta_hat = 0.0;
    }
}

/// The ALOS guidance mode.
#[derive(Debug, Clone)]
pub struct AdaptiveLos(pub LosMode<Alos>);

impl AdaptiveLos {
    pub fn with(
        look_ahead_m: f64,
        gamma: f64,
        beta_max_deg: f64,
        max_heading_rate_degps: f64,
    ) -> AdaptiveLos {
        AdaptiveLos(LosMode::new(
            look_ahead_m,
            max_heading_rate_degps,
            Alos {
                gamma,
                beta_max_rad: beta_max_deg.to_radians(),
                beta_hat: 0.0,
            },
        ))
    }
}

impl Plugin for AdaptiveLos {
    const ID: &'static str = "seahelm.guidance.adaptive_los";
    const ROLE: PluginRole = PluginRole::GuidanceHorizontal;
    const VERSION: &'static str = "0.1.0";
    const DESCRIPTION: &'static str =
        "Adaptive line-of-sight track following with crab-angle estimate (Fossen 2023), heading-rate bounded";
    const PARAMS: &'static [ParamSpec] = &[
        LOOK_AHEAD,
        ParamSpec::number(
            "adaptation_gain_per_m_s",
            "1/(m·s)",
            2e-4,
            0.0,
            1.0,
            "adaptation gain γ of the crab-angle estimate; 0 gives plain LOS",
        ),
        ParamSpec::number(
            "beta_max_deg",
            "deg",
            30.0,
            0.0,
            89.0,
            "projection bound on the crab-angle estimate |β̂|",
        ),
        MAX_HEADING_RATE,
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        let (look_ahead, rate) = common_params(params)?;
        Ok(AdaptiveLos::with(
            look_ahead,
            params.f64("adaptation_gain_per_m_s")?,
            params.f64("beta_max_deg")?,
            rate,
        ))
    }
}

impl Guidance for AdaptiveLos {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        self.0.step(input, out)
    }

    fn reset(&mut self) {
        self.0.reset();
    }
}
