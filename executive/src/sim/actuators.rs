//! Actuator dynamics and actuator faults (Sec. 4.5).
//!
//! Each actuator follows its command through a first-order lag with a rate limit:
//! u̇ = clamp((u_cmd − u)/T, −ρ, ρ), discretised exactly for the lag (u += (u_cmd − u)(1 −
//! e^(−dt/T))) and then rate-clamped, and always kept within [u_min, u_max]. Positions are held
//! over one RK4 step.
//!
//! The simulator does not decide availability: it reports the measured positions (with the
//! noise of `sensors.actuator_feedback`), and the executive's fault detection
//! (`gnc/fdi.rs`) compares them with its own reference model of each healthy actuator.

use crate::vehicle::{Effector, EffectorPhysics};
use seahelm_plugin_api::MAX_EFFECTORS;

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
    pub fault: ActuatorFault,
    pub effectiveness: f64,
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
            fault: ActuatorFault::None,
            effectiveness: 1.0,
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
    /// holds its position, as a driver rejecting a bad packet would).
    pub fn step(&mut self, cmd: f64, dt: f64) {
        let cmd = if cmd.is_finite() { cmd } else { self.position };
        let g = self.lag_gain(dt);
        self.position = match self.fault {
            ActuatorFault::None => self.follow(self.position, cmd, dt, g),
            ActuatorFault::Dead if self.thruster => self.follow(self.position, 0.0, dt, g),
            ActuatorFault::Dead => self.position,
            ActuatorFault::Stuck(v) => v,
        };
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
            fault: ActuatorFault::None,
            effectiveness: 0.0,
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
            fault: ActuatorFault::None,
            effectiveness: 1.0,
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
    fn faults_on_worked_numbers() {
        // stuck: held at its value whatever the command
        let mut a = Actuator {
            fault: ActuatorFault::Stuck(0.1),
            ..surface()
        };
        a.step(-0.3, 0.01);
        assert_eq!(a.position, 0.1);
        // dead surface: stays where it was
        let mut b = Actuator {
            position: 0.05,
            fault: ActuatorFault::Dead,
            ..surface()
        };
        b.step(0.3, 0.01);
        assert_eq!(b.position, 0.05);
        // dead thruster: spins down towards 0 at the lag and rate limit (0.2·0.01 = 0.002)
        let mut c = Actuator {
            thruster: true,
            position: 0.3,
            fault: ActuatorFault::Dead,
            ..surface()
        };
        c.step(0.3, 0.01);
        assert!((c.position - 0.298).abs() < 1e-15);
    }
}
