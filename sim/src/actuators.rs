//! Actuator dynamics and actuator faults (Sec. 4.5).
//!
//! Each healthy actuator follows its command by the vehicle's actuator law
//! ([`seahelm_vehicle::actuator`]: a first-order lag with a rate limit, within its bounds).
//! Positions are held over one RK4 step.
//!
//! The simulator does not decide availability: it reports the measured positions (with the
//! noise of `sensors.actuator_feedback`), and the executive's fault detection
//!  compares them with its own reference model of each healthy actuator.

use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::{ActuatorModel, Effector, EffectorPhysics};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActuatorFault {
    None,
    Dead,
    Stuck(f64),
}

#[derive(Debug, Clone, Copy)]
pub struct Actuator {
    /// The law it follows while healthy.
    pub law: ActuatorModel,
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
        let law = ActuatorModel::from_effector(e);
        Actuator {
            law,
            thruster: matches!(e.physics, EffectorPhysics::Thruster(_)),
            position: law.neutral(),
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
            self.gain = self.law.lag_gain(dt);
        }
        self.gain
    }

    /// Advances one step under command `cmd` (non-finite commands are ignored: the actuator
    /// holds its position, as a driver rejecting a bad packet would).
    pub fn step(&mut self, cmd: f64, dt: f64) {
        let cmd = if cmd.is_finite() { cmd } else { self.position };
        let g = self.lag_gain(dt);
        self.position = match self.fault {
            ActuatorFault::None => self.law.follow(self.position, cmd, dt, g),
            ActuatorFault::Dead if self.thruster => self.law.follow(self.position, 0.0, dt, g),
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
            law: ActuatorModel::NONE,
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
            law: ActuatorModel {
                bounds: [-0.35, 0.35],
                rate: 0.2,
                tau: 0.5,
            },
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
        let mut b = surface();
        b.law.rate = 100.0;
        b.step(0.3, 0.01);
        assert!((b.position - 0.3 * (1.0 - (-0.02f64).exp())).abs() < 1e-15);
        // bounds
        let mut c = surface();
        c.law.rate = 100.0;
        c.law.tau = 0.0;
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
