//! The mission file as written: plain serde types mirroring the YAML, one struct per mapping.
//! Every mapping denies unknown keys. Values keep their source location where a later check
//! may need to point at them ([`Node`], [`Position`], every [`Q`](super::units::Q)).

pub use super::checks::CheckSpec;
pub use super::nodes::NodeSpec;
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

impl NavSourceName {
    /// The name of the navigation's source.
    pub fn of(s: seahelm_plugin_api::NavSource) -> Self {
        use seahelm_plugin_api::NavSource as S;
        match s {
            S::Ins => NavSourceName::Ins,
            S::DeadReckoningDvl => NavSourceName::DeadReckoningDvl,
            S::DeadReckoningModel => NavSourceName::DeadReckoningModel,
            S::Invalid => NavSourceName::Invalid,
        }
    }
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
