//! The optional `simulation:` section: environment and injected faults. Plain serde types;
//! the lead maps them onto the simulator's runtime types.

use super::units::{Angle, Distance, Duration, Num, Speed};
use schemars::JsonSchema;
use serde::Deserialize;

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    #[serde(default)]
    pub current: Option<CurrentSpec>,
    #[serde(default)]
    pub seabed: Option<SeabedSpec>,
    #[serde(default)]
    pub faults: Vec<FaultSpec>,
    /// Stop the simulation at this mission time (default: the lead's choice).
    #[serde(default)]
    pub max_time: Option<Duration>,
}

/// Water current in {n}. `towards` is the direction the water flows to (0 deg = to the north,
/// so "running north to south" is `towards: 180 deg`).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CurrentSpec {
    Constant(CurrentVector),
    /// Piecewise-linear in depth, sorted by depth.
    Profile(Vec<CurrentLayer>),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurrentVector {
    pub speed: Speed,
    pub towards: Angle,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurrentLayer {
    pub depth: Distance,
    pub speed: Speed,
    pub towards: Angle,
}

/// Seabed depth below the surface, m, positive down.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SeabedSpec {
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
    pub depth: Distance,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SlopeSeabed {
    pub depth: Distance,
    pub gradient: Num,
    pub downhill: Angle,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GridSeabed {
    pub file: String,
}

/// One fault, injected at mission time `at`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    pub at: Duration,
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
    SensorFrozen(SensorFault),
    SensorNan(SensorFault),
    SensorDropout(SensorFault),
    SensorJump(SensorJump),
    CurrentChange(CurrentSpec),
    Leak(LeakFault),
    /// The named plugin starts returning faults (NaN outputs).
    PluginFault(PluginFault),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFault {
    pub index: u8,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorStuck {
    pub index: u8,
    #[serde(default)]
    pub value: Option<Num>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorReduced {
    pub index: u8,
    pub factor: Num,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SensorName {
    Depth,
    Dvl,
    Gps,
    Ahrs,
    Ins,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorFault {
    pub sensor: SensorName,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorJump {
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
