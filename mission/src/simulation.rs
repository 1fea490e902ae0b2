//! The optional `simulation:` section: environment and injected faults. Plain serde types;
//! `run::scenario` maps them onto the simulator's runtime types.

use super::units::{Angle, Distance, Duration, Num, Speed};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Spanned;

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Water current (default: still water).
    #[serde(default)]
    #[schemars(with = "Option<CurrentSpec>")]
    pub current: Option<Spanned<CurrentSpec>>,
    /// Seabed under the vehicle, for the DVL altitude (default: none, no bottom lock).
    #[serde(default)]
    #[schemars(with = "Option<SeabedSpec>")]
    pub seabed: Option<Spanned<SeabedSpec>>,
    /// Faults to inject, each at its mission time (default: none).
    #[serde(default)]
    #[schemars(with = "Vec<FaultSpec>")]
    pub faults: Vec<Spanned<FaultSpec>>,
    /// Stop the simulation at this mission time (default 48 h).
    #[serde(default)]
    pub max_time: Option<Duration>,
}

/// Water current in {n}. `towards` is the direction the water flows to (0 deg = to the north,
/// so "running north to south" is `towards: 180 deg`).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CurrentSpec {
    /// The same current at every depth.
    Constant(CurrentVector),
    /// Piecewise-linear in depth, sorted by depth.
    Profile(Vec<CurrentLayer>),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurrentVector {
    /// Current speed over ground.
    pub speed: Speed,
    /// Direction the water flows to, from north, clockwise.
    pub towards: Angle,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurrentLayer {
    /// Depth of this layer, positive down.
    pub depth: Distance,
    /// Current speed over ground at that depth.
    pub speed: Speed,
    /// Direction the water flows to, from north, clockwise.
    pub towards: Angle,
}

/// Seabed depth below the surface, m, positive down.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SeabedSpec {
    /// The same depth everywhere.
    Flat(FlatSeabed),
    /// Depth `depth` at the origin, changing linearly by `gradient` (m of depth per m
    /// travelled) towards `downhill`.
    Slope(SlopeSeabed),
    /// A grid file (path relative to the mission file).
    Grid(GridSeabed),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FlatSeabed {
    /// Seabed depth, positive down.
    pub depth: Distance,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SlopeSeabed {
    /// Seabed depth at the origin, positive down.
    pub depth: Distance,
    /// Metres of depth gained per metre travelled towards `downhill` (0.02 = 2 %).
    pub gradient: Num,
    /// Direction in which the seabed deepens, from north, clockwise.
    pub downhill: Angle,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GridSeabed {
    /// The grid file, relative to the mission file.
    #[schemars(with = "String")]
    pub file: Spanned<String>,
}

/// One fault, injected at mission time `at`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// Mission time of the injection.
    pub at: Duration,
    /// What goes wrong.
    pub fault: FaultKind,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// Effector `index` (vehicle-file order) stops producing force.
    ActuatorDead(ActuatorFault),
    /// Effector stuck at its command at fault time (or `value`, in its input unit).
    ActuatorStuck(ActuatorStuck),
    /// Effector output scaled by `factor` in [0, 1].
    ActuatorReduced(ActuatorReduced),
    /// The sensor keeps repeating its last reading.
    SensorFrozen(SensorFault),
    /// The sensor reads NaN.
    SensorNan(SensorFault),
    /// The sensor stops producing readings.
    SensorDropout(SensorFault),
    /// A constant offset is added to the sensor's readings.
    SensorJump(SensorJump),
    /// The water current changes to this.
    CurrentChange(CurrentSpec),
    /// The leak detector trips.
    Leak(LeakFault),
    /// The named plugin starts returning faults (NaN outputs).
    PluginFault(PluginFault),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFault {
    /// Effector index, 0-based, in vehicle-file order.
    #[schemars(with = "u8")]
    pub index: Spanned<u8>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorStuck {
    /// Effector index, 0-based, in vehicle-file order.
    #[schemars(with = "u8")]
    pub index: Spanned<u8>,
    /// Input it sticks at, in the effector's input unit (default: its command at fault time).
    #[serde(default)]
    pub value: Option<Num>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorReduced {
    /// Effector index, 0-based, in vehicle-file order.
    #[schemars(with = "u8")]
    pub index: Spanned<u8>,
    /// Fraction of the modelled force it still produces, in [0, 1].
    pub factor: Num,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SensorName {
    /// Pressure depth sensor.
    Depth,
    /// Doppler velocity log (velocity over ground and altitude).
    Dvl,
    /// GPS receiver (fixes at the surface only).
    Gps,
    /// Attitude and heading reference.
    Ahrs,
    /// Inertial navigation system.
    Ins,
    /// The effectors' health monitors (the vehicle file's `sensors.actuator_health`).
    ActuatorHealth,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorFault {
    /// Which sensor.
    pub sensor: SensorName,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorJump {
    /// Which sensor.
    pub sensor: SensorName,
    /// Offset added to the reading from then on (m for depth).
    pub offset: Num,
}

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LeakFault {}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PluginFault {
    /// Plugin id or short name, e.g. `track_following`.
    pub plugin: String,
}
