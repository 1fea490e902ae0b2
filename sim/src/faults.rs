//! Fault injection: what breaks, and when. A list of [`Fault`]s comes from
//! the `simulation:` section of a mission or scenario file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::environment::Current;

/// One injected fault.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    /// Simulation time at which it starts, s.
    pub at_s: f64,
    /// How long a sensor fault lasts, s; absent = for the rest of the run. Actuator faults
    /// are permanent.
    #[serde(default)]
    pub duration_s: Option<f64>,
    pub kind: FaultKind,
}

/// Which sensor a sensor fault hits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SensorId {
    Depth,
    Ahrs,
    Dvl,
    Ins,
    Gps,
    Usbl,
    /// The effectors' health monitors (`sensors.actuator_health`), all of them at once:
    /// frozen, they keep their last report; dropped out or NaN, they report nothing.
    ActuatorHealth,
}

impl SensorId {
    /// The navigation sensors, each with its own noise stream.
    pub const ALL: [SensorId; 6] = [
        SensorId::Depth,
        SensorId::Ahrs,
        SensorId::Dvl,
        SensorId::Ins,
        SensorId::Gps,
        SensorId::Usbl,
    ];
    pub fn index(self) -> usize {
        self as usize
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultKind {
    /// The actuator stops responding: a thruster spins down to 0, a control surface stays
    /// where it was (unpowered, geared drive).
    ActuatorDead { effector: String },
    /// The actuator jams at a position: `value_deg` (surfaces) or `value_rad_s` (thrusters);
    /// neither = where it is at `at_s`.
    ActuatorStuck {
        effector: String,
        #[serde(default)]
        value_deg: Option<f64>,
        #[serde(default)]
        value_rad_s: Option<f64>,
    },
    /// The actuator follows its command but produces `factor` (0..1) of its force (fouled
    /// propeller, damaged fin). It moves normally, so the actuator fault detection, which
    /// watches positions, cannot see it: it stays available.
    ActuatorReduced { effector: String, factor: f64 },
    /// The sensor keeps reporting its last value.
    SensorFrozen { sensor: SensorId },
    /// The sensor reports NaN in every field.
    SensorNan { sensor: SensorId },
    /// The sensor stops reporting.
    SensorDropout { sensor: SensorId },
    /// A step `offset` is added to the sensor's primary quantity: m for depth (offset[0]),
    /// [north, east, down] m for INS/GPS/USBL positions, body m/s for the DVL, degrees
    /// [roll, pitch, heading] for the AHRS.
    SensorJump { sensor: SensorId, offset: [f64; 3] },
    /// The current changes to `current` from `at_s` on.
    CurrentChange { current: Current },
    /// The leak detector reports water from `at_s` on.
    Leak,
}
