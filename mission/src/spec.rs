//! The mission file as written: plain serde types mirroring the YAML, one struct per mapping.
//! Every mapping denies unknown keys. Values keep their source location where a later check
//! may need to point at them ([`Node`], [`Position`], every [`Q`](super::units::Q)).

use super::nodes::{
    actuators_available::ActuatorsSpec, distance_from::DistanceFromSpec, dive::DiveSpec,
    elapsed::ElapsedSpec, gps_fix_age::GpsFixAgeSpec, hold_position::HoldPositionSpec,
    hover::HoverSpec, inside_polygon::PolygonSpec, lawnmower::LawnmowerSpec,
    nav_source::NavSourceSpec, parallel::ParallelSpec, profile::ProfileSpec, surface::SurfaceSpec,
    timeout::TimeoutSpec, track::TrackSpec, wait_gps_fix::WaitGpsFixSpec, waypoint::WaypointSpec,
};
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
    /// Free text: what the mission is for.
    #[serde(default)]
    pub description: Option<String>,
    /// Who wrote it.
    #[serde(default)]
    pub author: Option<String>,
    /// Vehicle file: a name resolved as `vehicles/<name>.yaml` (searched from the mission's
    /// folder upwards), or a path ending in `.yaml` relative to the mission file.
    #[schemars(with = "String")]
    pub vehicle: Spanned<String>,
    /// Origin of the local North-East-Down frame (tangent plane).
    pub origin: Origin,
    /// Values every behaviour uses unless it gives its own.
    pub defaults: Defaults,
    /// Health checks, run every tick before the mission tree (default: none).
    #[serde(default)]
    #[schemars(with = "Vec<HealthSpec>")]
    pub health: Vec<Spanned<HealthSpec>>,
    /// What to do with a path recommended by a deliberative avoidance strategy (Sec. 4.2)
    /// (default: accept it).
    #[serde(default)]
    pub avoidance: AvoidancePolicySpec,
    /// The mission tree.
    pub tree: Node,
    /// The safe abort branch: flown through the normal chain when a countermeasure aborts
    /// or the mission tree fails (default: `surface` with the mission defaults).
    #[serde(default)]
    pub abort: Option<Node>,
    /// Reusable subtrees, called with `subtree: {ref, args}` (default: none).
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
    /// Latitude, degrees north; one degree short of either pole, where the tangent plane is
    /// undefined.
    pub lat: Num,
    /// Longitude, degrees east, in [−180, 180].
    pub lon: Num,
}

/// The triplet of guidance modes {m_front, m_vert, m_horz} (Sec. 4.3). Each is a plugin id
/// (`seahelm.guidance.flight_depth`) or its short name (`flight_depth`).
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModesSpec {
    /// Frontal-plane mode m_front (roll), e.g. `frontal_disabled`,
    /// `roll_passthrough` (default: the mission's; required in `defaults`).
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub frontal: Option<Spanned<String>>,
    /// Vertical-plane mode m_vert (depth), e.g. `flight_depth`, `hover_depth`
    /// (default: the mission's; required in `defaults`).
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub vertical: Option<Spanned<String>>,
    /// Horizontal-plane mode m_horz (track), e.g. `track_following`,
    /// `track_following_strafe` (default: the mission's; required in `defaults`).
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub horizontal: Option<Spanned<String>>,
}

/// Mission-wide defaults; each behaviour may override any of them.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Defaults {
    /// Cruise speed s_cr: the surge speed u the velocity regulator (13) holds, as the
    /// navigation measures it: over the ground while the DVL has bottom lock or an INS gives
    /// the velocity, through the water under model dead reckoning (docs/NAVIGATION.md).
    pub speed: Speed,
    /// Target depth d_des when a behaviour gives none, positive down.
    #[serde(default)]
    pub depth: Option<Distance>,
    /// Depth tolerance d_tol of (2): the depth counts as achieved within ±this.
    pub depth_tolerance: Distance,
    /// Acceptance radius R_tol of (3) around a track's destination.
    pub acceptance_radius: Distance,
    /// Lower pitch limit θ_min (negative nose down).
    pub pitch_min: Angle,
    /// Upper pitch limit θ_max (positive nose up).
    pub pitch_max: Angle,
    /// Lower heave-rate limit w_min (NED, negative up).
    #[serde(default)]
    pub heave_min: Option<Speed>,
    /// Upper heave-rate limit w_max (NED, positive down).
    #[serde(default)]
    pub heave_max: Option<Speed>,
    /// Minimum altitude h_des of (6) above the seabed; 0 turns the constraint off.
    #[serde(default)]
    pub min_altitude: Option<Distance>,
    /// Roll demand φ_des, positive starboard side down.
    #[serde(default)]
    pub roll: Option<Angle>,
    /// Guidance look-ahead distance l of (8), for every mode that declares `look_ahead_m`.
    /// Absent: the mode's own parameter (the vehicle file's `look_ahead_m`, else the
    /// plugin's default).
    #[serde(default)]
    pub look_ahead: Option<Distance>,
    /// Integral cross-track term of (9) on or off, for every mode that declares
    /// `integral_gain_per_s`: off sets the gain to 0; on keeps the vehicle file's gain, or
    /// 0.005 1/s where it gives none. Absent: the mode's own parameter (the vehicle
    /// file's `integral_gain_per_s`, else the plugin's default).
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
    /// Ticks its children in order, remembering the running one: SUCCESS when the last
    /// succeeds, FAILURE as soon as one fails (the next run starts again from the first child).
    /// Earlier children are not re-ticked while a later one runs: a list of legs advances.
    #[schemars(extend("x-category" = "control"))]
    Sequence(ControlSpec),
    /// A sequence that keeps its place when halted (BehaviorTree.CPP's SequenceWithMemory):
    /// under a reactive guard, a survey interrupted at leg 3 resumes at leg 3 (the leg starts
    /// afresh). After a FAILURE the failed child is retried first when the sequence runs again.
    #[schemars(extend("x-category" = "control"))]
    MemorySequence(ControlSpec),
    /// Tries its children in order until one succeeds (a list of alternatives): SUCCESS on the
    /// first success, FAILURE when the last child fails; remembers the running child.
    #[schemars(extend("x-category" = "control"))]
    Fallback(ControlSpec),
    /// Re-checks every child from the first on every tick: the guards before a running
    /// behaviour are evaluated again each time, and a failing guard halts it (FAILURE).
    #[schemars(extend("x-category" = "control"))]
    ReactiveSequence(ControlSpec),
    /// Re-tries every child from the first on every tick: a higher-priority child that starts
    /// to succeed pre-empts (halts) a lower one that was running.
    #[schemars(extend("x-category" = "control"))]
    ReactiveFallback(ControlSpec),
    /// Ticks every child that has not completed yet, every tick; SUCCESS and FAILURE by the
    /// thresholds. Children still running are halted when it completes.
    #[schemars(extend("x-category" = "control"))]
    Parallel(ParallelSpec),
    /// Lets its child run for at most `after` of mission time from its first tick, then halts
    /// it: FAILURE (unlike a behaviour's own `timeout:`, which ends it per (1) as a success).
    #[schemars(extend("x-category" = "decorator"))]
    Timeout(TimeoutSpec),
    /// Gives its child up to `times` attempts: after a FAILURE with attempts left the child
    /// starts afresh on the next tick; FAILURE after the last attempt.
    #[schemars(extend("x-category" = "decorator"))]
    Retry(CountSpec),
    /// Runs its child to SUCCESS `times` times (starting it again on the next tick); FAILURE
    /// as soon as the child fails.
    #[schemars(extend("x-category" = "decorator"))]
    Repeat(CountSpec),
    /// Swaps SUCCESS and FAILURE of its child; RUNNING passes through.
    #[schemars(extend("x-category" = "decorator"))]
    Invert(DecoratorSpec),
    /// SUCCESS whenever its child completes (SUCCESS or FAILURE); RUNNING passes through.
    #[schemars(extend("x-category" = "decorator"))]
    ForceSuccess(DecoratorSpec),
    /// FAILURE whenever its child completes (SUCCESS or FAILURE); RUNNING passes through.
    #[schemars(extend("x-category" = "decorator"))]
    ForceFailure(DecoratorSpec),
    /// SUCCESS when min ≤ d̂ ≤ max: navigation depth, m, positive down (NED z). A NaN depth
    /// is FAILURE.
    #[schemars(extend("x-category" = "condition"))]
    Depth(RangeSpec),
    /// SUCCESS when min ≤ ĥ ≤ max: altitude above the seabed, m, positive up. FAILURE when
    /// the DVL has no bottom lock: an unknown altitude is never assumed safe.
    #[schemars(extend("x-category" = "condition"))]
    Altitude(RangeSpec),
    /// SUCCESS when the horizontal position (north, east in {n}) is inside the polygon
    /// (even–odd rule; points exactly on an edge may fall either way).
    #[schemars(extend("x-category" = "condition"))]
    InsidePolygon(PolygonSpec),
    /// SUCCESS when the horizontal distance from the vehicle to `point` is at most `max`
    /// (a circular geofence).
    #[schemars(extend("x-category" = "condition"))]
    DistanceFrom(DistanceFromSpec),
    /// SUCCESS when at_least ≤ t − t_start < less_than, t_start being the helm's first tick
    /// (either bound optional).
    #[schemars(extend("x-category" = "condition"))]
    Elapsed(ElapsedSpec),
    /// SUCCESS when the navigation solution comes from one of the listed levels of the
    /// hierarchy (Sec. 4.1).
    #[schemars(extend("x-category" = "condition"))]
    NavSource(NavSourceSpec),
    /// SUCCESS when the last GPS fix is at most `max` old; with no fix yet the age is +∞
    /// and the condition fails.
    #[schemars(extend("x-category" = "condition"))]
    GpsFixAge(GpsFixAgeSpec),
    /// SUCCESS when every listed effector (vehicle-file order, 0-based) is available.
    #[schemars(extend("x-category" = "condition"))]
    ActuatorsAvailable(ActuatorsSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Track(TrackSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Waypoint(WaypointSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Lawnmower(LawnmowerSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Profile(ProfileSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Hover(HoverSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    HoldPosition(HoldPositionSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Dive(DiveSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    Surface(SurfaceSpec),
    #[schemars(extend("x-category" = "behaviour"))]
    WaitGpsFix(WaitGpsFixSpec),
    /// Calls a reusable subtree from `subtrees:`, its `$name` parameters replaced by `args`
    /// (expanded at load; cycles are errors).
    #[schemars(extend("x-category" = "reuse"))]
    Subtree(SubtreeCall),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// The child nodes, in order.
    pub children: Vec<Node>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CountSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Number of attempts (retry) or of successful runs (repeat), ≥ 1.
    pub times: Num,
    /// The decorated node.
    pub child: Box<Node>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DecoratorSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// The decorated node.
    pub child: Box<Node>,
}

/// SUCCESS when min ≤ value ≤ max (either bound optional).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Lower bound (default: none).
    #[serde(default)]
    pub min: Option<Distance>,
    /// Upper bound (default: none).
    #[serde(default)]
    pub max: Option<Distance>,
}

/// Navigation sources, Sec. 4.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NavSourceName {
    /// The inertial navigation system, aided by DVL, GPS and USBL.
    Ins,
    /// Dead reckoning on DVL velocity over ground and the heading.
    DeadReckoningDvl,
    /// Dead reckoning on the vehicle model's speed through the water and the heading.
    DeadReckoningModel,
    /// No usable navigation.
    Invalid,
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
macro_rules! behaviour_spec {
    ($(#[$m:meta])* $name:ident { $($(#[$fm:meta])* $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, ::serde::Deserialize, ::schemars::JsonSchema)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($(#[$fm])* pub $field: $ty,)*
            /// Name shown in logs (default: the kind and its index).
            #[serde(default)] pub name: Option<String>,
            /// Cruise speed s_cr, as `defaults.speed`: the navigation's surge speed (over the
            /// ground with DVL bottom lock or an INS, through the water otherwise).
            #[serde(default)] pub speed: Option<$crate::units::Speed>,
            /// Behaviour timeout t_out of (1) (default none).
            #[serde(default)] pub timeout: Option<$crate::units::Duration>,
            /// What an expired `timeout` counts as (default success).
            #[serde(default)] pub on_timeout: $crate::spec::OnTimeout,
            /// Depth tolerance d_tol of (2): the depth counts as achieved within ±this.
            #[serde(default)] pub depth_tolerance: Option<$crate::units::Distance>,
            /// Acceptance radius R_tol of (3) around the destination.
            #[serde(default)] pub acceptance_radius: Option<$crate::units::Distance>,
            /// Lower pitch limit θ_min (negative nose down).
            #[serde(default)] pub pitch_min: Option<$crate::units::Angle>,
            /// Upper pitch limit θ_max (positive nose up).
            #[serde(default)] pub pitch_max: Option<$crate::units::Angle>,
            /// Lower heave-rate limit w_min (NED, negative up).
            #[serde(default)] pub heave_min: Option<$crate::units::Speed>,
            /// Upper heave-rate limit w_max (NED, positive down).
            #[serde(default)] pub heave_max: Option<$crate::units::Speed>,
            /// Minimum altitude h_des of (6) above the seabed; 0 turns the constraint off.
            #[serde(default)] pub min_altitude: Option<$crate::units::Distance>,
            /// Roll demand φ_des (positive starboard side down).
            #[serde(default)] pub roll: Option<$crate::units::Angle>,
            /// Desired steady-state heading ψ_des from north, clockwise (default: none, the
            /// guidance mode chooses).
            #[serde(default)] pub heading: Option<$crate::units::Angle>,
            /// Guidance modes for this behaviour; an absent plane keeps the mission's.
            #[serde(default)] pub modes: Option<$crate::spec::ModesSpec>,
        }
    };
}
pub(crate) use behaviour_spec;

/// A call of a reusable subtree.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubtreeCall {
    /// Name under `subtrees:`.
    #[serde(rename = "ref")]
    #[schemars(with = "String")]
    pub reference: Spanned<String>,
    /// Name shown in logs and the tree (default: the kind and its index).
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
    /// What to do with a path recommended by a deliberative strategy (default accept).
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
    pub strategies: Vec<seahelm_common::spans::Keyed<seahelm_common::plugin_slot::PluginSlot>>,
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
    /// What it watches.
    pub check: CheckSpec,
    /// The countermeasure when it trips.
    pub action: Action,
    /// The condition must hold this long before the check trips (0 s: on the next tick).
    #[serde(default)]
    pub debounce: Option<Duration>,
    /// A tripped check clears after the condition has been absent this long.
    #[serde(default)]
    pub clear_after: Option<Duration>,
    /// If still tripped this long after its countermeasure, escalate to the next one
    /// (default: never).
    #[serde(default)]
    pub escalate_after: Option<Duration>,
}

/// What a health check watches.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CheckSpec {
    /// Trips when depth exceeds `limit`; clears below `limit − hysteresis`.
    MaxDepth(MaxDepthSpec),
    /// Trips when altitude (with bottom lock) is below `limit`; clears above `limit + hysteresis`.
    MinAltitude(MinAltitudeSpec),
    /// Trips on a NaN or invalid reading, a stale sensor, a frozen value or a jump.
    DepthSensor(DepthSensorSpec),
    /// Trips while the navigation source is not one of `allowed`.
    Navigation(NavigationCheckSpec),
    /// Trips while one of the listed effectors (default: any) is unavailable.
    Actuators(ActuatorCheckSpec),
    /// Trips while a slot of the chain has no working plugin left: its plugin faulted and no
    /// fallback took over (a fault that a fallback absorbs is an event, not a trip). A mission
    /// without a `plugin` check gets one with action `emergency` and no debounce: the vehicle
    /// never flies on without a stage of its chain.
    Plugin(EmptySpec),
    /// Trips when mission time exceeds `limit`.
    MissionTimeout(MissionTimeoutSpec),
    /// Trips when the vehicle leaves the polygon.
    Geofence(GeofenceSpec),
    /// Trips on a leak.
    Leak(EmptySpec),
    /// Trips when nothing has arrived from the vehicle over its link for `silent_after`: a
    /// real-time flight on a vehicle over the link (`run --connect`) that has lost it. A
    /// mission without a `link` check gets one with `silent_after: 1 s`, action `emergency`
    /// and no debounce. It never trips in the built-in simulator, whose vehicle is always
    /// there, nor in lockstep, where a tick waits for the vehicle's clock.
    Link(LinkCheckSpec),
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaxDepthSpec {
    /// The deepest depth allowed, positive down.
    pub limit: Distance,
    /// Band the depth must move back above before the check clears.
    #[serde(default)]
    pub hysteresis: Option<Distance>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MinAltitudeSpec {
    /// The lowest altitude allowed above the seabed.
    pub limit: Distance,
    /// Band the altitude must move back above before the check clears.
    #[serde(default)]
    pub hysteresis: Option<Distance>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MissionTimeoutSpec {
    /// Longest mission time, from the start of the run.
    pub limit: Duration,
}

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmptySpec {}

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LinkCheckSpec {
    /// How long the vehicle may be silent (no message of any kind from it) before the check
    /// trips.
    #[serde(default)]
    pub silent_after: Option<Duration>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DepthSensorSpec {
    /// Invalid readings for this long count as a fault.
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
    /// Navigation sources that are acceptable.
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
