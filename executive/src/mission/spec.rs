//! The mission file as written: plain serde types mirroring the YAML, one struct per mapping.
//! Every mapping denies unknown keys. Values keep their source location where a later check
//! may need to point at them ([`Node`], [`Position`], every [`Q`](super::units::Q)).

use super::units::{Angle, Distance, Duration, Num, RawScalar, Scalar, Speed};
use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::de::{self, Deserializer};
use serde::Deserialize;
use serde_saphyr::{Location, Spanned};
use std::borrow::Cow;
use std::collections::BTreeMap;

/// A whole mission file.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MissionFile {
    /// Short mission name, e.g. "AS5M062".
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub author: Option<String>,
    /// Vehicle file: a name resolved as `vehicles/<name>.yaml` (searched from the mission's
    /// folder upwards), or a path ending in `.yaml` relative to the mission file.
    #[schemars(with = "String")]
    pub vehicle: Spanned<String>,
    /// Origin of the local North-East-Down frame (tangent plane).
    pub origin: Origin,
    pub defaults: Defaults,
    /// Health checks, run every tick before the mission tree.
    #[serde(default)]
    #[schemars(with = "Vec<HealthSpec>")]
    pub health: Vec<Spanned<HealthSpec>>,
    /// What to do with a path recommended by a deliberative avoidance strategy (Sec. 4.2).
    #[serde(default)]
    pub avoidance: AvoidancePolicySpec,
    /// The mission tree.
    pub tree: Node,
    /// The safe abort branch: flown through the normal chain when a countermeasure aborts
    /// or the mission tree fails. Default: `surface` with the mission defaults.
    #[serde(default)]
    pub abort: Option<Node>,
    /// Reusable subtrees, called with `subtree: {name, args}`.
    #[serde(default)]
    pub subtrees: BTreeMap<String, SubtreeDef>,
    /// Environment and fault injection for `seahelm run` (ignored on a real vehicle).
    #[serde(default)]
    pub simulation: Option<super::simulation::SimulationSpec>,
}

/// Origin of {n}.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Latitude, degrees north, in [−90, 90].
    pub lat: Num,
    /// Longitude, degrees east, in [−180, 180].
    pub lon: Num,
}

/// The triplet of guidance modes {m_front, m_vert, m_horz} (Sec. 4.3). Each is a plugin id
/// (`seahelm.guidance.flight_depth`) or its short name (`flight_depth`).
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModesSpec {
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub frontal: Option<Spanned<String>>,
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub vertical: Option<Spanned<String>>,
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub horizontal: Option<Spanned<String>>,
}

/// Mission-wide defaults; each behaviour may override any of them.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Defaults {
    /// Cruise speed s_cr, m/s.
    pub speed: Speed,
    /// Target depth when a behaviour gives none, m (default 0).
    #[serde(default)]
    pub depth: Option<Distance>,
    /// Depth tolerance d_tol of (2), m.
    pub depth_tolerance: Distance,
    /// Acceptance radius R_tol of (3), m.
    pub acceptance_radius: Distance,
    /// Pitch limits θ_min, θ_max (negative nose down).
    pub pitch_min: Angle,
    pub pitch_max: Angle,
    /// Heave limits w_min (negative up), w_max, m/s. Default ±0.5 m/s.
    #[serde(default)]
    pub heave_min: Option<Speed>,
    #[serde(default)]
    pub heave_max: Option<Speed>,
    /// Minimum altitude h_des of (6), m. Default 0 (off).
    #[serde(default)]
    pub min_altitude: Option<Distance>,
    /// Roll demand φ_des (default 0 deg).
    #[serde(default)]
    pub roll: Option<Angle>,
    /// Guidance look-ahead distance l of (8), m. Passed to the horizontal mode.
    #[serde(default)]
    pub look_ahead: Option<Distance>,
    /// Integral cross-track term of (9) on or off (default off).
    #[serde(default)]
    pub integral_cross_track: Option<bool>,
    /// The triplet of guidance modes; all three are required here.
    #[schemars(with = "ModesSpec")]
    pub modes: Spanned<ModesSpec>,
}

/// A horizontal position: `{north, east}` in metres from the origin, or `{lat, lon}` degrees.
#[derive(Debug, Clone)]
pub struct Position {
    pub kind: PositionKind,
    pub at: Location,
}

#[derive(Debug, Clone, PartialEq)]
pub enum PositionKind {
    Local { north: Distance, east: Distance },
    Geodetic { lat: Num, lon: Num },
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct RawPosition {
    #[serde(default)]
    north: Option<Distance>,
    #[serde(default)]
    east: Option<Distance>,
    #[serde(default)]
    lat: Option<Num>,
    #[serde(default)]
    lon: Option<Num>,
}

impl<'de> Deserialize<'de> for Position {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = Spanned::<RawPosition>::deserialize(d)?;
        let at = s.referenced;
        let r = s.value;
        let kind = match (r.north, r.east, r.lat, r.lon) {
            (Some(north), Some(east), None, None) => PositionKind::Local { north, east },
            (None, None, Some(lat), Some(lon)) => PositionKind::Geodetic { lat, lon },
            _ => {
                return Err(de::Error::custom(
                    "a position is either {north, east} in metres or {lat, lon} in degrees",
                ))
            }
        };
        Ok(Position { kind, at })
    }
}

impl JsonSchema for Position {
    fn schema_name() -> Cow<'static, str> {
        "Position".into()
    }
    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        let d = g.subschema_for::<Distance>();
        let n = g.subschema_for::<Num>();
        schemars::json_schema!({
            "description": "{north, east} metres from the origin, or {lat, lon} degrees",
            "oneOf": [
                { "type": "object", "additionalProperties": false, "required": ["north", "east"],
                  "properties": { "north": d, "east": d } },
                { "type": "object", "additionalProperties": false, "required": ["lat", "lon"],
                  "properties": { "lat": n, "lon": n } }
            ]
        })
    }
}

/// One tree node with the place it was written.
#[derive(Debug, Clone)]
pub struct Node {
    pub spec: NodeSpec,
    pub at: Location,
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = Spanned::<NodeSpec>::deserialize(d)?;
        Ok(Node {
            spec: s.value,
            at: s.referenced,
        })
    }
}

impl JsonSchema for Node {
    fn schema_name() -> Cow<'static, str> {
        "Node".into()
    }
    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        NodeSpec::json_schema(g)
    }
}

/// Every node kind, written as a one-key mapping `kind: {fields}`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NodeSpec {
    // Controls.
    Sequence(ControlSpec),
    /// A sequence that keeps its place when halted (BehaviorTree.CPP's SequenceWithMemory).
    MemorySequence(ControlSpec),
    Fallback(ControlSpec),
    ReactiveSequence(ControlSpec),
    ReactiveFallback(ControlSpec),
    Parallel(ParallelSpec),
    // Decorators.
    Timeout(TimeoutSpec),
    Retry(CountSpec),
    Repeat(CountSpec),
    Invert(DecoratorSpec),
    ForceSuccess(DecoratorSpec),
    ForceFailure(DecoratorSpec),
    // Conditions.
    Depth(RangeSpec),
    Altitude(RangeSpec),
    InsidePolygon(PolygonSpec),
    DistanceFrom(DistanceFromSpec),
    Elapsed(ElapsedSpec),
    NavSource(NavSourceSpec),
    GpsFixAge(GpsFixAgeSpec),
    ActuatorsAvailable(ActuatorsSpec),
    // Behaviours.
    Track(TrackSpec),
    Waypoint(WaypointSpec),
    Lawnmower(LawnmowerSpec),
    Profile(ProfileSpec),
    Hover(HoverSpec),
    HoldPosition(HoldPositionSpec),
    Dive(DiveSpec),
    Surface(SurfaceSpec),
    WaitGpsFix(WaitGpsFixSpec),
    // Reuse.
    Subtree(SubtreeCall),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    #[serde(default)]
    pub name: Option<String>,
    pub children: Vec<Node>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParallelSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS once this many children succeeded (default: all).
    #[serde(default)]
    pub success_threshold: Option<Num>,
    /// FAILURE once this many children failed (default: 1).
    #[serde(default)]
    pub failure_threshold: Option<Num>,
    pub children: Vec<Node>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimeoutSpec {
    #[serde(default)]
    pub name: Option<String>,
    pub after: Duration,
    pub child: Box<Node>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CountSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// Number of attempts (retry) or of successful runs (repeat), ≥ 1.
    pub times: Num,
    pub child: Box<Node>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DecoratorSpec {
    #[serde(default)]
    pub name: Option<String>,
    pub child: Box<Node>,
}

/// SUCCESS when min ≤ value ≤ max (either bound optional).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub min: Option<Distance>,
    #[serde(default)]
    pub max: Option<Distance>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// At least three vertices, in order.
    pub points: Vec<Position>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DistanceFromSpec {
    #[serde(default)]
    pub name: Option<String>,
    pub point: Position,
    /// SUCCESS while the horizontal distance is at most this.
    pub max: Distance,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ElapsedSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS while mission time is below this.
    #[serde(default)]
    pub less_than: Option<Duration>,
    /// SUCCESS once mission time reaches this.
    #[serde(default)]
    pub at_least: Option<Duration>,
}

/// Navigation sources, Sec. 4.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NavSourceName {
    Ins,
    DeadReckoningDvl,
    DeadReckoningModel,
    Invalid,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NavSourceSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS when the navigation source is one of these.
    pub any_of: Vec<NavSourceName>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GpsFixAgeSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS when the last GPS fix is at most this old.
    pub max: Duration,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSpec {
    #[serde(default)]
    pub name: Option<String>,
    /// Effector indices (0-based, in vehicle-file order); SUCCESS when all are available.
    pub indices: Vec<u8>,
}

/// What an expired behaviour timeout means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OnTimeout {
    /// Completion per (1): the behaviour succeeds (the paper's rule).
    #[default]
    Success,
    /// The behaviour fails.
    Failure,
}

/// Fields every behaviour accepts; absent ones come from `defaults`.
macro_rules! behaviour {
    ($(#[$m:meta])* $name:ident { $($(#[$fm:meta])* $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Deserialize, JsonSchema)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($(#[$fm])* pub $field: $ty,)*
            /// Name shown in logs (default: the kind and its index).
            #[serde(default)] pub name: Option<String>,
            /// Cruise speed s_cr.
            #[serde(default)] pub speed: Option<Speed>,
            /// Behaviour timeout (1); default none.
            #[serde(default)] pub timeout: Option<Duration>,
            /// Whether an expired timeout counts as success (default) or failure.
            #[serde(default)] pub on_timeout: OnTimeout,
            #[serde(default)] pub depth_tolerance: Option<Distance>,
            #[serde(default)] pub acceptance_radius: Option<Distance>,
            #[serde(default)] pub pitch_min: Option<Angle>,
            #[serde(default)] pub pitch_max: Option<Angle>,
            #[serde(default)] pub heave_min: Option<Speed>,
            #[serde(default)] pub heave_max: Option<Speed>,
            #[serde(default)] pub min_altitude: Option<Distance>,
            #[serde(default)] pub roll: Option<Angle>,
            /// Desired steady-state heading ψ_des (optional).
            #[serde(default)] pub heading: Option<Angle>,
            #[serde(default)] pub modes: Option<ModesSpec>,
        }
    };
}

behaviour!(
    /// Follow the track S→D at a depth (Sec. 4, (8)–(12)). Completes per (1)–(3).
    TrackSpec {
        /// S; default: the previous behaviour's destination, else the position at start.
        #[serde(default)] from: Option<Position>,
        to: Position,
        #[serde(default)] depth: Option<Distance>,
    }
);
behaviour!(
    /// Go to a point: a track with S = D.
    WaypointSpec { at: Position, #[serde(default)] depth: Option<Distance> }
);
behaviour!(
    /// A survey pattern, expanded at load into tracks: `legs` parallel legs of `length` at
    /// `heading`, `spacing` apart, joined by short crossing tracks.
    LawnmowerSpec {
        /// First point of the first leg.
        start: Position,
        legs: Num,
        length: Distance,
        spacing: Distance,
        /// Heading of the first leg.
        leg_heading: Angle,
        /// Side towards which the pattern grows (default starboard).
        #[serde(default)] side: Option<Side>,
        #[serde(default)] depth: Option<Distance>,
    }
);
behaviour!(
    /// Sec. 5.2: along a track, alternate the depth demand between `upper` and `lower`; once
    /// a depth is achieved (2) hold it for `hold`, then switch. While ascending the pitch limits
    /// are both +`pitch`, while descending both −`pitch`. Completes when the track does (3).
    ProfileSpec {
        #[serde(default)] from: Option<Position>,
        to: Position,
        upper: Distance,
        lower: Distance,
        hold: Duration,
        /// Magnitude of the constant pitch during ascents and descents.
        pitch: Angle,
    }
);
behaviour!(
    /// Hover at a point and depth for a duration (strafe-capable vehicles).
    HoverSpec {
        #[serde(default)] at: Option<Position>,
        #[serde(default)] depth: Option<Distance>,
        duration: Duration,
    }
);
behaviour!(
    /// Hold the position where the behaviour starts, at a depth, for a duration.
    HoldPositionSpec { #[serde(default)] depth: Option<Distance>, duration: Duration }
);
behaviour!(
    /// Dive (or climb) on the spot to a depth; completes when the depth is achieved (2).
    DiveSpec { depth: Distance }
);
behaviour!(
    /// Go to the surface; completes when the depth (0 m) is achieved (2).
    SurfaceSpec {}
);
behaviour!(
    /// Wait at the surface for a GPS fix newer than the start of the behaviour.
    WaitGpsFixSpec {
        /// A fix counts when it is at most this old (default 5 s).
        #[serde(default)] max_age: Option<Duration>,
    }
);

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Port,
    Starboard,
}

/// A call of a reusable subtree.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubtreeCall {
    /// Name under `subtrees:`.
    #[serde(rename = "ref")]
    #[schemars(with = "String")]
    pub reference: Spanned<String>,
    #[serde(default)]
    pub name: Option<String>,
    /// Values of the subtree's parameters (numbers or strings with units, or `$outer`).
    #[serde(default)]
    pub args: BTreeMap<String, ArgValue>,
}

/// A subtree argument as written.
#[derive(Debug, Clone)]
pub struct ArgValue {
    pub value: Scalar,
    pub at: Location,
}

impl<'de> Deserialize<'de> for ArgValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = Spanned::<RawScalar>::deserialize(d)?;
        Ok(ArgValue {
            value: s.value.0,
            at: s.referenced,
        })
    }
}

impl JsonSchema for ArgValue {
    fn schema_name() -> Cow<'static, str> {
        "ArgValue".into()
    }
    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        Scalar::json_schema(g)
    }
}

/// A reusable subtree with named parameters.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubtreeDef {
    /// Parameter names; the tree refers to them as `"$name"`.
    #[serde(default)]
    pub params: Vec<String>,
    pub tree: Node,
}

/// Decision on a path recommended by deliberative avoidance (Sec. 4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RecommendationPolicy {
    /// Fly the detour, then resume the behaviour.
    #[default]
    Accept,
    /// Reject it and skip the active behaviour.
    Skip,
    /// Reject it and abort the mission.
    Abort,
}

/// Avoidance settings of the mission (Sec. 4.2).
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AvoidancePolicySpec {
    /// What to do with a path recommended by a deliberative strategy.
    #[serde(default)]
    pub on_recommendation: RecommendationPolicy,
    /// Areas the vehicle must never enter: simple polygons in the horizontal plane, handed to
    /// every avoidance strategy that declares the `no_go_zones` parameter.
    #[serde(default)]
    #[schemars(with = "Vec<ZoneSpec>")]
    pub no_go_zones: Vec<Spanned<ZoneSpec>>,
    /// Avoidance strategies this mission adds after the vehicle file's own `avoidance` list,
    /// e.g. `seahelm.avoidance.no_go_zones` and `seahelm.avoidance.visibility_graph`. Zones
    /// and the margins kept from them belong to the operating area, so they live here.
    #[serde(default)]
    pub strategies: Vec<crate::vehicle::PluginSlot>,
}

/// One no-go zone as written.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ZoneSpec {
    /// Name in logs and errors (default `zone N`).
    #[serde(default)]
    pub name: Option<String>,
    /// Vertices in order, at least 3, forming a simple polygon (edges meet only at shared
    /// vertices); `{north, east}` with units or `{lat, lon}`.
    pub polygon: Vec<Position>,
}

/// Countermeasures in escalating order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// Log an event and go on.
    Warn,
    /// End the active behaviour (counted as success) and go on with the next.
    Skip,
    /// Halt the mission and fly the abort branch through the normal chain.
    Abort,
    /// Raise the emergency flag: direct actuator commands from the vehicle file.
    Emergency,
}

/// One health check as written.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HealthSpec {
    /// Name in logs (default: the kind).
    #[serde(default)]
    pub name: Option<String>,
    pub check: CheckSpec,
    pub action: Action,
    /// The condition must hold this long before the check trips (default 0 s: next tick).
    #[serde(default)]
    pub debounce: Option<Duration>,
    /// A tripped check clears after the condition has been absent this long (default 10 s).
    #[serde(default)]
    pub clear_after: Option<Duration>,
    /// If still tripped this long after its countermeasure, escalate to the next one.
    #[serde(default)]
    pub escalate_after: Option<Duration>,
}

/// What a health check watches.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CheckSpec {
    /// Trips when depth exceeds `limit`; clears below `limit − hysteresis`.
    MaxDepth(LimitSpec),
    /// Trips when altitude (with bottom lock) is below `limit`; clears above `limit + hysteresis`.
    MinAltitude(LimitSpec),
    /// Trips on a NaN or invalid reading, a stale sensor, a frozen value or a jump.
    DepthSensor(DepthSensorSpec),
    /// Trips while the navigation source is not one of `allowed`.
    Navigation(NavigationCheckSpec),
    /// Trips while one of the listed effectors (default: any) is unavailable.
    Actuators(ActuatorCheckSpec),
    /// Trips while a plugin reports a fault.
    Plugin(EmptySpec),
    /// Trips when mission time exceeds `limit`.
    MissionTimeout(DurationLimitSpec),
    /// Trips when the vehicle leaves the polygon.
    Geofence(GeofenceSpec),
    /// Trips on a leak.
    Leak(EmptySpec),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitSpec {
    pub limit: Distance,
    #[serde(default)]
    pub hysteresis: Option<Distance>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DurationLimitSpec {
    pub limit: Duration,
}

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmptySpec {}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DepthSensorSpec {
    /// Invalid readings for this long count as a fault (default 2 s).
    #[serde(default)]
    pub stale_after: Option<Duration>,
    /// A bit-identical reading for this long counts as frozen (default: off).
    #[serde(default)]
    pub frozen_after: Option<Duration>,
    /// A change larger than this between two readings counts as a jump (default: off).
    #[serde(default)]
    pub max_jump: Option<Distance>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NavigationCheckSpec {
    pub allowed: Vec<NavSourceName>,
}

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorCheckSpec {
    /// Effector indices to watch (default: all of them).
    #[serde(default)]
    pub indices: Option<Vec<u8>>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GeofenceSpec {
    /// Polygon vertices, at least three.
    pub polygon: Vec<Position>,
}
