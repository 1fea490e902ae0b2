//! `seahelm.guidance.integral_los`: integral line-of-sight guidance (ILOS).
//!
//! After E. Børhaug, A. Pavlov and K. Y. Pettersen, "Integral LOS control for path following
//! of underactuated marine surface vessels in the presence of constant ocean currents"
//! (IEEE CDC 2008), and W. Caharija et al., "Integral line-of-sight guidance and control of
//! underactuated marine vehicles: theory, simulations, and experiments" (IEEE TCST 2016).
//!
//! Frame {n} North-East, ψ from North towards East. With π_p the track angle and y_e the
//! cross-track error (positive to starboard of S→D, see [`crate::track::TrackError`]):
//!
//! ```text
//! ψ_d = π_p − atan((y_e + σ y_int) / Δ)            ẏ_int = Δ y_e / (Δ² + (y_e + σ y_int)²)
//! ```
//!
//! A vehicle to starboard (y_e > 0) is steered to port. Under a constant cross current the
//! integral y_int (unit s; σ y_int is in m) builds up the crab angle that plain LOS (σ = 0)
//! lacks, so the steady cross-track error goes to zero instead of Δ·tan(crab). The
//! denominator makes ẏ_int vanish as the argument grows: the law winds up slowly by design.
//! The integral belongs to one track and is reset when the track changes.

use crate::los::{Correction, LosMode};
use crate::track::TrackError;
use crate::{common_params, LOOK_AHEAD, MAX_HEADING_RATE};
use seahelm_plugin_api::*;

/// The ILOS correction: the integral state y_int and its gain σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ilos {
    /// σ, m/s.
    pub sigma: f64,
    /// y_int, s.
    pub y_int: f64,
}

impl Correction for Ilos {
    fn heading(&self, e: &TrackError, delta: f64) -> f64 {
        e.path_angle_rad - ((e.cross_track_m + self.sigma * self.y_int) / delta).atan()
    }

    fn integrate(&mut self, e: &TrackError, delta: f64, dt_s: f64) {
        let arg = e.cross_track_m + self.sigma * self.y_int;
        self.y_int += dt_s * delta * e.cross_track_m / (delta * delta + arg * arg);
    }

    fn reset(&mut self) {
        self.y_int = 0.0;
    }
}

/// The ILOS guidance mode.
#[derive(Debug, Clone)]
pub struct IntegralLos(pub LosMode<Ilos>);

impl IntegralLos {
    pub fn with(look_ahead_m: f64, sigma: f64, max_heading_rate_degps: f64) -> IntegralLos {
        IntegralLos(LosMode::new(
            look_ahead_m,
            max_heading_rate_degps,
            Ilos { sigma, y_int: 0.0 },
        ))
    }
}

impl Plugin for IntegralLos {
    const ID: &'static str = "seahelm.guidance.integral_los";
    const ROLE: PluginRole = PluginRole::GuidanceHorizontal;
    const VERSION: &'static str = "0.1.0";
    const DESCRIPTION: &'static str =
        "Integral line-of-sight track following (Børhaug 2008; Caharija 2016), heading-rate bounded";
    const PARAMS: &'static [ParamSpec] = &[
        LOOK_AHEAD,
        ParamSpec::number(
            "sigma_mps",
            "m/s",
            0.3,
            0.0,
            10.0,
            "integral gain σ; 0 gives plain LOS",
        ),
        MAX_HEADING_RATE,
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        let (look_ahead, rate) = common_params(params)?;
        Ok(IntegralLos::with(
            look_ahead,
            params.f64("sigma_mps")?,
            rate,
        ))
    }
}

impl Guidance for IntegralLos {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        self.0.step(input, out)
    }

    fn reset(&mut self) {
        self.0.reset();
    }
}
