//! Actuator dynamics, actuator faults and each actuator's own health monitor (Sec. 4.5).
//!
//! Each actuator follows its command through a first-order lag with a rate limit:
//! u̇ = clamp((u_cmd − u)/T, −ρ, ρ), discretised exactly for the lag (u += (u_cmd − u)(1 −
//! e^(−dt/T))) and then rate-clamped, and always kept within [u_min, u_max]. Positions are held
//! over one RK4 step.
//!
//! The health monitor runs a reference model of the healthy actuator on the same commands
//! and declares the actuator unavailable (latched) when the measured position has differed
//! from the reference by more than 5 % of its range for 1 s: that catches a dead or a stuck
//! actuator as soon as it is commanded away from where it stopped. Reduced effectiveness
//! (a fouled propeller) moves normally and is, realistically, invisible to it.

use crate::vehicle::{Effector, EffectorPhysics};
use seahelm_plugin_api::MAX_EFFECTORS;

/// Fraction of the input range that counts as a tracking failure.
pub const HEALTH_TOLERANCE_FRACTION: f64 = 0.05;
/// How long the tracking failure must last, s.
pub const HEALTH_DETECTION_TIME_S: f64 = 1.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ActuatorFault {
    None,
    Dead,
    Stuck(f64),
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Actuator {
    pub bounds: [f64; 2],
    pub rate: f64,
    pub tau: f64,
    pub thruster: bool,
    pub position: f64,
    pub reference: f64,
    pub fault: ActuatorFault,
    pub effectiveness: f64,
    pub mismatch_s: f64,
    pub available: bool,
    /// Cached lag gain and the dt it is for.
    pub gain: f64,
    pub gain_dt: f64,
}

impl Actuator {
    pub fn new(e: &Effector) -> Actuator {
        let neutral = 0.0f64.clamp(e.bounds[0], e.bounds[1]);
        Actuator {
            bounds: e.bounds,
            rate: e.rate_limit,
            tau: e.time_constant_s,
            thruster: matches!(e.physics, EffectorPhysics::Thruster(_)),
            position: neutral,
            reference: neutral,
            fault: ActuatorFault::None,
            effectiveness: 1.0,
            mismatch_s: 0.0,
            available: true,
            gain: 0.0,
            gain_dt: f64::NAN,
        }
    }

    /// 1 − e^(−dt/T), cached for the last dt (the physics step is normally constant).
    fn lag_gain(&mut self, dt: f64) -> f64 {
        if dt != self.gain_dt {
            self.gain_dt = dt;
            self.gain = if self.tau > 0.0 {
                1.0 - (-dt / self.tau).exp()
            } else {
                1.0
            };
        }
        self.gain
    }

    fn follow(&self, from: f64, cmd: f64, dt: f64, gain: f64) -> f64 {
        let target = cmd.clamp(self.bounds[0], self.bounds[1]);
        let step = (target - from) * gain;
        let max = self.rate * dt;
        (from + step.clamp(-max, max)).clamp(self.bounds[0], self.bounds[1])
    }

    /// Advances one step under command `cmd` (non-finite commands are ignored: the actuator
    /// holds its command-side state, as a driver rejecting a bad packet would).
    pub fn step(&mut self, cmd: f64, dt: f64) {
        let cmd = if cmd.is_finite() { cmd } else { self.reference };
        let g = self.lag_gain(dt);
        self.reference = self.follow(self.reference, cmd, dt, g);
        self.position = match self.fault {
            ActuatorFault::None => self.follow(self.position, cmd, dt, g),
            ActuatorFault::Dead if self.thruster => self.follow(self.position, 0.0, dt, g),
            ActuatorFault::Dead => self.position,
            ActuatorFault::Stuck(v) => v,
        };
        let tol = HEALTH_TOLERANCE_FRACTION * (self.bounds[1] - self.bounds[0]);
        if (self.position - self.reference).abs() > tol {
            self.mismatch_s += dt;
            if self.mismatch_s >= HEALTH_DETECTION_TIME_S {
                self.available = false;
            }
        } else {
            self.mismatch_s = 0.0;
        }
    }
}

/// The actuators of one vehicle, fixed-size.
#[derive(Debug, Clone)]
pub(crate) struct Actuators {
    pub n: usize,
    pub a: [Actuator; MAX_EFFECTORS],
}

impl Actuators {
    pub fn new(effectors: &[Effector]) -> Actuators {
        let blank = Actuator {
            bounds: [0.0, 0.0],
            rate: 0.0,
            tau: 0.0,
            thruster: false,
            position: 0.0,
            reference: 0.0,
            fault: ActuatorFault::None,
            effectiveness: 0.0,
            mismatch_s: 0.0,
            available: false,
            gain: 0.0,
            gain_dt: f64::NAN,
        };
        let mut a = [blank; MAX_EFFECTORS];
        for (slot, e) in a.iter_mut().zip(effectors) {
            *slot = Actuator::new(e);
        }
        Actuators {
            n: effectors.len().min(MAX_EFFECTORS),
            a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface() -> Actuator {
        Actuator {
            bounds: [-0.35, 0.35],
            rate: 0.2,
            tau: 0.5,
            thruster: false,
            position: 0.0,
            reference: 0.0,
            fault: ActuatorFault::None,
            effectiveness: 1.0,
            mismatch_s: 0.0,
            available: true,
            gain: 0.0,
            gain_dt: f64::NAN,
        }
    }

    #[test]
    fn lag_then_rate_limit_on_worked_numbers() {
        let mut a = surface();
        // lag step: 0.3·(1 − e^(−0.01/0.5)) = 0.005941, rate cap 0.2·0.01 = 0.002
        a.step(0.3, 0.01);
        assert!((a.position - 0.002).abs() < 1e-15);
        let mut b = Actuator {
            rate: 100.0,
            ..surface()
        };
        b.step(0.3, 0.01);
        assert!((b.position - 0.3 * (1.0 - (-0.02f64).exp())).abs() < 1e-15);
        // bounds
        let mut c = Actuator {
            rate: 100.0,
            tau: 0.0,
            ..surface()
        };
        c.step(5.0, 0.01);
        assert_eq!(c.position, 0.35);
    }

    #[test]
    fn monitor_flags_a_stuck_actuator_after_one_second_of_mismatch_only() {
        let mut a = surface();
        a.fault = ActuatorFault::Stuck(0.0);
        // commanded to where it is stuck: no mismatch, stays available
        for _ in 0..500 {
            a.step(0.0, 0.01);
        }
        assert!(a.available);
        // commanded away: tolerance 0.035 rad is exceeded once the reference passes it
        // (0.035/0.2 = 0.175 s at the rate limit), then 1 s more
        let mut t = 0.0;
        while a.available && t < 5.0 {
            a.step(0.3, 0.01);
            t += 0.01;
        }
        assert!(!a.available);
        assert!(t > 1.1 && t < 1.3, "{t}");
        a.step(0.0, 0.01);
        assert!(!a.available, "latched");
    }

    #[test]
    fn reduced_effectiveness_is_invisible_to_the_monitor() {
        let mut a = surface();
        a.effectiveness = 0.3;
        for _ in 0..1000 {
            a.step(0.3, 0.01);
        }
        assert!(a.available);
    }
}
