//! No-go zones as the avoidance plugins receive them: the JSON parameter `no_go_zones`, which
//! the executive fills from the mission's `avoidance.no_go_zones` (docs/MISSIONS.md) for every
//! avoidance plugin that declares it. Parsed and validated once, at construction.
//!
//! ```json
//! [{"name": "wreck", "polygon": [[north_m, east_m], ...]}, ...]
//! ```
//!
//! Vertices are `[north, east]` in {n}, m, at least 3 per zone, forming a simple polygon.

pub use seahelm_gnc::zones::dist as dist_ne;
use seahelm_gnc::zones::{point_polygon_distance, polygon_error, segment_polygon_distance, Point};
use seahelm_plugin_api::{AvoidanceInput, ParamSpec, ParamType, Params, PluginError};
use serde_json::Value;

/// The largest number of zones one plugin instance takes.
pub const MAX_ZONES: usize = 64;
/// The largest number of vertices of one zone.
pub const MAX_VERTICES: usize = 256;

/// The shared declaration of the `no_go_zones` parameter.
pub const NO_GO_ZONES: ParamSpec = ParamSpec {
    name: "no_go_zones",
    unit: "m",
    description: "No-go zones, filled by the executive from the mission's avoidance.no_go_zones: \
                  [{name, polygon: [[north_m, east_m], ...]}] in {n}, at least 3 vertices each, \
                  simple polygons",
    ty: ParamType::Json {
        default: "[]",
        schema: r#"{"type": "array", "items": {"type": "object", "required": ["polygon"], "additionalProperties": false, "properties": {"name": {"type": "string"}, "polygon": {"type": "array", "minItems": 3, "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}}}}}}"#,
    },
};

/// One zone: a simple polygon in {n}.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    pub name: String,
    /// Vertices [north, east], m, in the order given.
    pub polygon: Vec<Point>,
}

fn bad(msg: String) -> PluginError {
    PluginError::invalid_parameter(format!("parameter `no_go_zones`: {msg} (unit m)"))
}

/// Parses and validates the `no_go_zones` parameter.
pub fn parse(params: &Params) -> Result<Vec<Zone>, PluginError> {
    let v = params.value(NO_GO_ZONES.name)?;
    let list = v
        .as_array()
        .ok_or_else(|| bad(format!("expected an array of zones, found {v}")))?;
    if list.len() > MAX_ZONES {
        return Err(bad(format!(
            "{} zones, at most {MAX_ZONES} are supported",
            list.len()
        )));
    }
    let mut zones = Vec::with_capacity(list.len());
    for (i, z) in list.iter().enumerate() {
        let obj = z
            .as_object()
            .ok_or_else(|| bad(format!("zone {i}: expected {{name, polygon}}, found {z}")))?;
        if let Some(k) = obj.keys().find(|k| *k != "name" && *k != "polygon") {
            return Err(bad(format!("zone {i}: unknown key `{k}`")));
        }
        let name = match obj.get("name") {
            None => format!("zone {i}"),
            Some(Value::String(s)) => s.clone(),
            Some(other) => return Err(bad(format!("zone {i}: name must be text, found {other}"))),
        };
        let pts = obj
            .get("polygon")
            .and_then(Value::as_array)
            .ok_or_else(|| {
                bad(format!(
                    "zone `{name}`: `polygon` must be an array of [north_m, east_m]"
                ))
            })?;
        if pts.len() > MAX_VERTICES {
            return Err(bad(format!(
                "zone `{name}`: {} vertices, at most {MAX_VERTICES}",
                pts.len()
            )));
        }
        let mut polygon = Vec::with_capacity(pts.len());
        for (k, p) in pts.iter().enumerate() {
            let xy = p
                .as_array()
                .filter(|a| a.len() == 2)
                .and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]))
                .ok_or_else(|| {
                    bad(format!(
                        "zone `{name}`, vertex {k}: expected [north_m, east_m], found {p}"
                    ))
                })?;
            polygon.push(xy);
        }
        if let Some(e) = polygon_error(&polygon) {
            return Err(bad(format!("zone `{name}`: {e}")));
        }
        zones.push(Zone { name, polygon });
    }
    Ok(zones)
}

/// Refuses a non-finite goal or constraint (heading aside): passing one on would hand
/// guidance a NaN track or depth. The message names the field.
pub fn check_goal_finite(input: &AvoidanceInput) -> Result<(), PluginError> {
    let g = &input.goal;
    let c = &input.constraints;
    let fields = [
        ("goal.start_ne_m[0]", g.start_ne_m[0]),
        ("goal.start_ne_m[1]", g.start_ne_m[1]),
        ("goal.destination_ne_m[0]", g.destination_ne_m[0]),
        ("goal.destination_ne_m[1]", g.destination_ne_m[1]),
        ("goal.target_depth_m", g.target_depth_m),
        ("goal.cruise_speed_mps", g.cruise_speed_mps),
        ("goal.roll_rad", g.roll_rad),
        ("constraints.min_altitude_m", c.min_altitude_m),
        ("constraints.depth_tolerance_m", c.depth_tolerance_m),
        ("constraints.pitch_min_rad", c.pitch_min_rad),
        ("constraints.pitch_max_rad", c.pitch_max_rad),
        ("constraints.acceptance_radius_m", c.acceptance_radius_m),
        ("constraints.heave_min_mps", c.heave_min_mps),
        ("constraints.heave_max_mps", c.heave_max_mps),
    ];
    match fields.iter().find(|(_, x)| !x.is_finite()) {
        Some((name, x)) => Err(PluginError::invalid_input(format!("{name} is {x}"))),
        None => Ok(()),
    }
}

/// Refuses a non-finite horizontal position, goal (heading included) or constraint: no
/// geometry can be judged on it.
pub fn check_finite(input: &AvoidanceInput) -> Result<(), PluginError> {
    for (name, x) in [
        ("nav.position_ned_m[0]", input.nav.position_ned_m[0]),
        ("nav.position_ned_m[1]", input.nav.position_ned_m[1]),
    ] {
        if !x.is_finite() {
            return Err(PluginError::invalid_input(format!("{name} is {x}")));
        }
    }
    check_goal_finite(input)?;
    if let Some(h) = input
        .goal
        .heading_rad
        .into_option()
        .filter(|h| !h.is_finite())
    {
        return Err(PluginError::invalid_input(format!(
            "goal.heading_rad is {h}"
        )));
    }
    Ok(())
}

/// Smallest distance from the segment a–b to any zone, m (∞ without zones).
pub fn clearance(a: Point, b: Point, zones: &[Zone]) -> f64 {
    zones
        .iter()
        .map(|z| segment_polygon_distance(a, b, &z.polygon))
        .fold(f64::INFINITY, f64::min)
}

/// Index and distance of the nearest zone to `p` (0 inside), or `None` without zones.
pub fn nearest(p: Point, zones: &[Zone]) -> Option<(usize, f64)> {
    zones
        .iter()
        .enumerate()
        .map(|(i, z)| (i, point_polygon_distance(p, &z.polygon)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}
