//! The actuator law every part of Seahelm uses for a healthy actuator: a first-order lag with a
//! rate limit, within the actuator's bounds, from the vehicle file's `time_constant_s` T,
//! `rate_limit` ρ and bounds [u_min, u_max]:
//!
//! u̇ = clamp((u_cmd − u)/T, −ρ, ρ), discretised exactly for the lag over a step h
//! (u += (u_cmd − u)(1 − e^(−h/T))), then rate-clamped to ρ·h, and always kept within the
//! bounds. The simulator's actuators and the fault detection's reference model are this law.

use crate::Effector;

/// The largest sub-step the law is advanced by, s (the simulator's physics step).
pub const MODEL_STEP_S: f64 = 0.01;

/// The law of one healthy actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorModel {
    /// [u_min, u_max], rad or rad/s.
    pub bounds: [f64; 2],
    /// ρ, rad/s or rad/s².
    pub rate: f64,
    /// T, s (0: no lag).
    pub tau: f64,
}

impl ActuatorModel {
    /// A model whose bounds, rate and lag are all zero (an unused effector slot).
    pub const NONE: ActuatorModel = ActuatorModel {
        bounds: [0.0, 0.0],
        rate: 0.0,
        tau: 0.0,
    };

    pub fn from_effector(e: &Effector) -> ActuatorModel {
        ActuatorModel {
            bounds: e.bounds,
            rate: e.rate_limit,
            tau: e.time_constant_s,
        }
    }

    /// The lag's step gain 1 − e^(−h/T) (1 without a lag).
    #[inline]
    pub fn lag_gain(&self, h: f64) -> f64 {
        if self.tau > 0.0 {
            1.0 - (-h / self.tau).exp()
        } else {
            1.0
        }
    }

    /// One step of h s from `from` towards `cmd`, with `gain` = [`Self::lag_gain`]`(h)`.
    #[inline]
    pub fn follow(&self, from: f64, cmd: f64, h: f64, gain: f64) -> f64 {
        let target = cmd.clamp(self.bounds[0], self.bounds[1]);
        let max = self.rate * h;
        (from + ((target - from) * gain).clamp(-max, max)).clamp(self.bounds[0], self.bounds[1])
    }

    /// u after `dt` s under `cmd` from `from`, in sub-steps h ≤ [`MODEL_STEP_S`]; a
    /// non-finite command holds the position (as the actuator's driver rejects it).
    #[inline]
    pub fn advance(&self, from: f64, cmd: f64, dt: f64) -> f64 {
        if !(dt.is_finite() && dt > 0.0) {
            return from;
        }
        let cmd = if cmd.is_finite() { cmd } else { from };
        let steps = (dt / MODEL_STEP_S - 1e-9).ceil().max(1.0);
        let h = dt / steps;
        let gain = self.lag_gain(h);
        let mut u = from;
        for _ in 0..steps as usize {
            u = self.follow(u, cmd, h, gain);
        }
        u
    }

    pub fn range(&self) -> f64 {
        self.bounds[1] - self.bounds[0]
    }

    /// u₀: zero clamped into the bounds.
    pub fn neutral(&self) -> f64 {
        0.0f64.clamp(self.bounds[0], self.bounds[1])
    }
}
