//! The numeric fields of every mission element, declared once: name, unit (the quantity kind),
//! range and default, all in SI units. The expander checks values against these declarations
//! ([`Field::check`]), and the JSON Schema's `minimum`, `maximum` and `default` are written
//! from them ([`annotate`]), so `docs/REFERENCE.md`, generated from the schema, states the
//! same numbers the parser applies. What a field means is its doc comment in `spec.rs` (or
//! in its node kind's file under `nodes/`, which declares that kind's fields itself).

use super::units::{Kind, Metres, MetresPerSecond, Number, Radians, Seconds};
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::marker::PhantomData;

/// What an absent optional field means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WhenAbsent {
    /// The field must be written.
    Required,
    /// This value, SI units.
    Value(f64),
    /// No bound or no value: the expander's `None` or ±∞, stated in the field's doc.
    Absent,
    /// The mission's `defaults:` entry of the same name.
    FromDefaults,
}

/// One numeric field of quantity kind `K`: its YAML name, range `[min, max]` and default.
#[derive(Debug)]
pub struct Field<K> {
    pub name: &'static str,
    pub min: f64,
    pub max: f64,
    pub default: WhenAbsent,
    /// A count: only whole numbers (the schema's `multipleOf: 1`).
    pub whole: bool,
    /// The unit named in messages, when the kind has none of its own (degrees of latitude).
    unit: Option<&'static str>,
    kind: PhantomData<fn() -> K>,
}

impl<K: Kind> Field<K> {
    /// A field in `[min, max]` (SI units) that must be written.
    pub const fn new(name: &'static str, min: f64, max: f64) -> Self {
        Field {
            name,
            min,
            max,
            default: WhenAbsent::Required,
            whole: false,
            unit: None,
            kind: PhantomData,
        }
    }

    /// A count in `[min, max]`: whole numbers only.
    pub const fn count(name: &'static str, min: f64, max: f64) -> Self {
        let mut f = Self::new(name, min, max);
        f.whole = true;
        f
    }

    /// Optional, `value` (SI units) when absent.
    pub const fn or(self, value: f64) -> Self {
        self.with(WhenAbsent::Value(value))
    }

    /// Optional, with no value when absent.
    pub const fn optional(self) -> Self {
        self.with(WhenAbsent::Absent)
    }

    /// Optional, the mission's `defaults:` value when absent.
    pub const fn from_defaults(self) -> Self {
        self.with(WhenAbsent::FromDefaults)
    }

    /// Names `unit` in messages (for plain numbers that have one).
    pub const fn in_unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// The same field with a smaller upper bound, known only at expansion.
    pub const fn up_to(&self, max: f64) -> Self {
        Field {
            name: self.name,
            min: self.min,
            max,
            default: self.default,
            whole: self.whole,
            unit: self.unit,
            kind: PhantomData,
        }
    }

    const fn with(mut self, default: WhenAbsent) -> Self {
        self.default = default;
        self
    }

    /// The kind-free description the schema is annotated from.
    pub const fn desc(&self) -> Desc {
        Desc {
            name: self.name,
            kind: K::NAME,
            min: self.min,
            max: self.max,
            default: self.default,
            whole: self.whole,
            bare: K::BARE_NUMBER,
        }
    }

    /// How a value of this field is named in an error: `{context}{name} ({unit})`.
    pub fn label(&self, context: &str) -> String {
        match self.unit.unwrap_or(unit(K::NAME)) {
            "" => format!("{context}{}", self.name),
            u => format!("{context}{} ({u})", self.name),
        }
    }

    /// `Ok` when `v` is finite and in range, else the message naming the field and the range.
    pub fn check(&self, v: f64, context: &str) -> Result<f64, String> {
        if v < self.min || v > self.max || !v.is_finite() {
            return Err(format!(
                "{} = {} is out of range [{}, {}]",
                self.label(context),
                show(K::NAME, v),
                show(K::NAME, self.min),
                show(K::NAME, self.max)
            ));
        }
        Ok(v)
    }

    /// The declared default, SI units (`None` when the field has no value of its own).
    pub fn default_value(&self) -> Option<f64> {
        match self.default {
            WhenAbsent::Value(v) => Some(v),
            _ => None,
        }
    }
}

/// A [`Field`] without its kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desc {
    pub name: &'static str,
    /// The quantity kind's name ([`Kind::NAME`]).
    pub kind: &'static str,
    pub min: f64,
    pub max: f64,
    pub default: WhenAbsent,
    /// Whole numbers only.
    pub whole: bool,
    /// Whether the kind is written as a bare number at all ([`Kind::BARE_NUMBER`]).
    pub bare: bool,
}

/// The unit values of a kind are shown in (angles in degrees, the rest SI).
fn unit(kind: &str) -> &'static str {
    match kind {
        "angle" => "deg",
        "duration" => "s",
        "distance" => "m",
        "speed" => "m/s",
        _ => "",
    }
}

/// A value of `kind` as an error message shows it.
pub fn show(kind: &str, v: f64) -> String {
    match kind {
        "angle" => format!("{:.3} deg", v.to_degrees()),
        "number" => format!("{v}"),
        k => format!("{v} {}", unit(k)),
    }
}

/// A value of `kind` as a mission file may write it: the schema's `default`.
fn written(kind: &str, v: f64) -> Value {
    match kind {
        "number" => json!(v),
        // Degrees to 6 decimals: exact for the defaults declared here, readable for the rest.
        "angle" => json!(format!("{} deg", (v.to_degrees() * 1e6).round() / 1e6)),
        k => json!(format!("{v} {}", unit(k))),
    }
}

/// Sets `minimum`, `maximum` (SI units: they constrain bare numbers, so only kinds that may
/// be written bare get them: an angle or a duration is always a string with a unit, and a
/// bound in radians would only confuse), `x-range` (the range as written, for readers) and
/// `default` on a property from its declaration.
fn annotate_property(p: &mut Value, d: &Desc) {
    let Some(o) = p.as_object_mut() else { return };
    o.remove("default");
    let bound = |v: f64| (v.is_finite() && d.bare).then(|| json!(v));
    if let Some(lo) = bound(d.min) {
        o.insert("minimum".into(), lo);
    }
    if let Some(hi) = bound(d.max) {
        o.insert("maximum".into(), hi);
    }
    if d.whole {
        o.insert("multipleOf".into(), json!(1));
    }
    let end = |v: f64| {
        if v.is_finite() {
            let w = written(d.kind, v);
            w.as_str().map_or_else(|| w.to_string(), str::to_string)
        } else {
            "∞".to_string()
        }
    };
    o.insert(
        "x-range".into(),
        json!(format!("{} … {}", end(d.min), end(d.max))),
    );
    if let WhenAbsent::Value(v) = d.default {
        o.insert("default".into(), written(d.kind, v));
    }
}

/// Annotates every declared field of the schema's definitions ([`SCHEMA`]), the vertex
/// counts of every polygon ([`polygon`]) and the fewest children of a control node
/// ([`control::MIN_CHILDREN`]).
pub fn annotate(schema: &mut Value) {
    for (def, prop) in control::LISTS {
        if let Some(o) = schema
            .get_mut("definitions")
            .and_then(|s| s.get_mut(*def))
            .and_then(|s| s.get_mut("properties"))
            .and_then(|s| s.get_mut(*prop))
            .and_then(Value::as_object_mut)
        {
            o.insert("minItems".into(), json!(control::MIN_CHILDREN));
        }
    }
    for (def, prop) in polygon::SCHEMA {
        if let Some(o) = schema
            .get_mut("definitions")
            .and_then(|s| s.get_mut(*def))
            .and_then(|s| s.get_mut("properties"))
            .and_then(|s| s.get_mut(*prop))
            .and_then(Value::as_object_mut)
        {
            o.insert("minItems".into(), json!(polygon::MIN_VERTICES));
            o.insert("maxItems".into(), json!(polygon::MAX_VERTICES));
        }
    }
    for (def, fields) in declared() {
        for d in fields {
            let p = if def.is_empty() {
                schema.get_mut("properties")
            } else {
                schema
                    .get_mut("definitions")
                    .and_then(|s| s.get_mut(def.as_ref()))
                    .and_then(|s| s.get_mut("properties"))
            }
            .and_then(|s| s.get_mut(d.name));
            if let Some(p) = p {
                annotate_property(p, d);
            }
        }
    }
}

/// The numeric fields of a node kind or a health check, for the schema.
pub(crate) trait Declared: schemars::JsonSchema {
    /// The fields every kind of its family takes (every behaviour's speed, depth, …).
    const COMMON: &'static [Desc] = &[];
    /// Its own fields.
    const FIELDS: &'static [Desc];
}

/// Every table of declared fields, by schema definition (`""`: the mission file itself):
/// [`SCHEMA`], the node kinds' and the health checks'.
pub fn declared() -> Vec<(std::borrow::Cow<'static, str>, &'static [Desc])> {
    SCHEMA
        .iter()
        .map(|(def, fields)| ((*def).into(), *fields))
        .chain(crate::nodes::declared())
        .chain(crate::checks::declared())
        .collect()
}

/// One degree, rad.
pub(crate) const DEG: f64 = PI / 180.0;

/// The slowest cruise speed a behaviour may ask for, m/s (0.1 kn). A speed of 0 would never
/// reach a waypoint: holding still is `hover` or `hold_position`, which hold a point whatever
/// their transit speed.
pub const MIN_SPEED: f64 = 0.05;

/// `simulation:`.
pub mod simulation {
    use super::*;
    /// What an absent `max_time` means, s (48 h).
    pub const DEFAULT_MAX_TIME_S: f64 = 48.0 * 3600.0;
    /// 30 days: longer than any AUV's endurance, short enough that a run always ends.
    pub const MAX_TIME: Field<Seconds> =
        Field::new("max_time", 1.0, 30.0 * 86_400.0).or(DEFAULT_MAX_TIME_S);
    pub const ALL: &[Desc] = &[MAX_TIME.desc()];
}

/// Polygons: no-go zones, geofences and `inside_polygon` conditions. Not fields but counts;
/// the schema states them as `minItems`/`maxItems`, the reference lists them.
pub mod polygon {
    /// Fewest vertices of a polygon.
    pub const MIN_VERTICES: usize = 3;
    /// Most vertices of one polygon.
    pub const MAX_VERTICES: usize = 256;
    /// Most vertices of all the polygons of an expanded mission (a polygon in a subtree
    /// counts once per call).
    pub const MAX_TOTAL_VERTICES: usize = 1024;
    /// The schema definitions and properties that are polygons.
    pub const SCHEMA: &[(&str, &str)] = &[
        ("ZoneSpec", "polygon"),
        ("GeofenceSpec", "polygon"),
        ("PolygonSpec", "points"),
    ];
}

/// `origin:`.
pub mod origin {
    use super::*;
    use seahelm_common::geodesy::MAX_ORIGIN_LAT_DEG;
    /// One degree short of the poles, where the tangent plane is undefined.
    pub const LAT: Field<Number> =
        Field::new("lat", -MAX_ORIGIN_LAT_DEG, MAX_ORIGIN_LAT_DEG).in_unit("deg");
    pub const LON: Field<Number> = Field::new("lon", -180.0, 180.0).in_unit("deg");
    pub const ALL: &[Desc] = &[LAT.desc(), LON.desc()];
}

/// A position `{north, east}` or `{lat, lon}`.
pub mod position {
    use super::*;
    pub const NORTH: Field<Metres> = Field::new("north", -1.0e6, 1.0e6);
    pub const EAST: Field<Metres> = Field::new("east", -1.0e6, 1.0e6);
    pub const LAT: Field<Number> = Field::new("lat", -90.0, 90.0).in_unit("deg");
    pub const LON: Field<Number> = Field::new("lon", -180.0, 180.0).in_unit("deg");
}

/// `defaults:`.
pub mod defaults {
    use super::*;
    pub const SPEED: Field<MetresPerSecond> = Field::new("speed", MIN_SPEED, 10.0);
    pub const DEPTH: Field<Metres> = Field::new("depth", 0.0, 11_000.0).or(0.0);
    pub const DEPTH_TOLERANCE: Field<Metres> = Field::new("depth_tolerance", 0.01, 1000.0);
    pub const ACCEPTANCE_RADIUS: Field<Metres> = Field::new("acceptance_radius", 0.1, 10_000.0);
    pub const PITCH_MIN: Field<Radians> = Field::new("pitch_min", -90.0 * DEG, 0.0);
    pub const PITCH_MAX: Field<Radians> = Field::new("pitch_max", 0.0, 90.0 * DEG);
    pub const HEAVE_MIN: Field<MetresPerSecond> = Field::new("heave_min", -5.0, 0.0).or(-0.5);
    pub const HEAVE_MAX: Field<MetresPerSecond> = Field::new("heave_max", 0.0, 5.0).or(0.5);
    pub const MIN_ALTITUDE: Field<Metres> = Field::new("min_altitude", 0.0, 1000.0).or(0.0);
    pub const ROLL: Field<Radians> = Field::new("roll", -0.8, 0.8).or(0.0);
    /// Absent: the horizontal mode's own `look_ahead_m` (the vehicle file's, else the
    /// plugin's default).
    pub const LOOK_AHEAD: Field<Metres> = Field::new("look_ahead", 0.1, 10_000.0).optional();
    pub const ALL: &[Desc] = &[
        SPEED.desc(),
        DEPTH.desc(),
        DEPTH_TOLERANCE.desc(),
        ACCEPTANCE_RADIUS.desc(),
        PITCH_MIN.desc(),
        PITCH_MAX.desc(),
        HEAVE_MIN.desc(),
        HEAVE_MAX.desc(),
        MIN_ALTITUDE.desc(),
        ROLL.desc(),
        LOOK_AHEAD.desc(),
    ];
}

/// The fields every behaviour accepts; absent ones come from `defaults:`.
pub mod behaviour {
    use super::*;
    pub const SPEED: Field<MetresPerSecond> = Field::new("speed", MIN_SPEED, 10.0).from_defaults();
    pub const DEPTH: Field<Metres> = Field::new("depth", 0.0, 11_000.0).from_defaults();
    pub const HEADING: Field<Radians> = Field::new("heading", -2.0 * PI, 2.0 * PI).optional();
    pub const ROLL: Field<Radians> = Field::new("roll", -0.8, 0.8).from_defaults();
    pub const TIMEOUT: Field<Seconds> = Field::new("timeout", 0.001, 1.0e8).optional();
    pub const DEPTH_TOLERANCE: Field<Metres> =
        Field::new("depth_tolerance", 0.01, 1000.0).from_defaults();
    pub const ACCEPTANCE_RADIUS: Field<Metres> =
        Field::new("acceptance_radius", 0.1, 10_000.0).from_defaults();
    pub const PITCH_MIN: Field<Radians> =
        Field::new("pitch_min", -90.0 * DEG, 90.0 * DEG).from_defaults();
    pub const PITCH_MAX: Field<Radians> =
        Field::new("pitch_max", -90.0 * DEG, 90.0 * DEG).from_defaults();
    pub const HEAVE_MIN: Field<MetresPerSecond> =
        Field::new("heave_min", -5.0, 0.0).from_defaults();
    pub const HEAVE_MAX: Field<MetresPerSecond> = Field::new("heave_max", 0.0, 5.0).from_defaults();
    pub const MIN_ALTITUDE: Field<Metres> = Field::new("min_altitude", 0.0, 1000.0).from_defaults();
    pub const ALL: &[Desc] = &[
        SPEED.desc(),
        DEPTH.desc(),
        HEADING.desc(),
        ROLL.desc(),
        TIMEOUT.desc(),
        DEPTH_TOLERANCE.desc(),
        ACCEPTANCE_RADIUS.desc(),
        PITCH_MIN.desc(),
        PITCH_MAX.desc(),
        HEAVE_MIN.desc(),
        HEAVE_MAX.desc(),
        MIN_ALTITUDE.desc(),
    ];
}

/// Control nodes: their lists of children.
pub mod control {
    /// Fewest children of a control node (and sources of `nav_source.any_of`).
    pub const MIN_CHILDREN: usize = 1;
    /// The schema definitions and properties that are lists of children.
    pub const LISTS: &[(&str, &str)] = &[
        ("ControlSpec", "children"),
        ("ParallelSpec", "children"),
        ("NavSourceSpec", "any_of"),
    ];
}

/// The fields every health check takes (each check's own are in its file under
/// [`crate::checks`]).
pub mod health {
    use super::*;
    pub const DEBOUNCE: Field<Seconds> = Field::new("debounce", 0.0, 1.0e5).or(0.0);
    pub const CLEAR_AFTER: Field<Seconds> = Field::new("clear_after", 0.0, 1.0e5).or(10.0);
    pub const ESCALATE_AFTER: Field<Seconds> = Field::new("escalate_after", 0.0, 1.0e6).optional();
    pub const ENTRY: &[Desc] = &[DEBOUNCE.desc(), CLEAR_AFTER.desc(), ESCALATE_AFTER.desc()];
}

/// Which schema definition each table describes (`""`: the mission file itself). The node
/// kinds of [`crate::nodes`] and the checks of [`crate::checks`] declare theirs in their own
/// files ([`declared`]).
pub const SCHEMA: &[(&str, &[Desc])] = &[
    ("Origin", origin::ALL),
    ("SimulationSpec", simulation::ALL),
    ("Defaults", defaults::ALL),
    ("HealthSpec", health::ENTRY),
];
