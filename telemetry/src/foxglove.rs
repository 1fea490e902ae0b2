//! The Foxglove channels: the run in Foxglove's well-known schemas, beside Seahelm's own
//! channels, so that Foxglove's Map, 3D and Log panels draw it without configuration.
//!
//! Each channel is JSON-encoded; its schema is Foxglove's published JSON Schema, registered
//! byte for byte (`telemetry/schemas/foxglove/`, MIT, Copyright (c) Foxglove Technologies Inc).
//!
//! Frames (the 3D panel is right-handed, z up):
//! - `world`: ENU (x East, y North, z Up; REP 103), origin at the mission origin on the sea
//!   surface. A point at [north, east, depth] in {n} is at (east, north, −depth).
//! - `base_link`: the vehicle body, FLU (x Forward, y Left, z Up), at the estimated position.
//!   Seahelm's ZYX Euler angles of the FRD body in NED (φ, θ, ψ) become the quaternion of the
//!   FLU body in ENU once, in `seahelm_link::frames` (the same conversion as the ROS 2 link):
//!   roll φ, pitch −θ, yaw π/2 − ψ, so heading 090° (East) is yaw 0, the identity.
//!
//! Time: every `timestamp` is the message's mission time, as its MCAP log time.
//!
//! Map: a `foxglove.LocationFix` per record for the estimated position (the navigation's own
//! latitude and longitude) and one for the true position (the simulator's {n} position taken
//! to latitude and longitude on the mission's tangent plane; not written where the truth is
//! unknown). The plan is one `foxglove.GeoJSON` message at the start: a LineString through
//! the planned waypoints in flying order, a Point per waypoint and a Polygon per no-go zone.
//! GeoJSON rather than a LocationFix per waypoint because the Map panel draws a LocationFix
//! topic as separate dots, so the track's legs and the zones' outlines need GeoJSON's lines
//! and polygons.

use crate::record::{PlannedPath, TelemetryMeta, TickRecord};
use seahelm_common::events::{EventRecord, Severity};
use seahelm_common::geodesy::TangentPlane;
use seahelm_link::frames::{ned_to_enu, orientation_to_ros};
use serde_json::{json, Value};
use std::f64::consts::TAU;

/// One Foxglove channel: its topic, its schema's name and the schema's JSON text.
pub struct FoxgloveTopic {
    pub name: &'static str,
    pub schema_name: &'static str,
    pub schema: &'static str,
}

const LOCATION_FIX: &str = include_str!("../schemas/foxglove/LocationFix.json");
const GEOJSON: &str = include_str!("../schemas/foxglove/GeoJSON.json");
const FRAME_TRANSFORM: &str = include_str!("../schemas/foxglove/FrameTransform.json");
const POSE_IN_FRAME: &str = include_str!("../schemas/foxglove/PoseInFrame.json");
const SCENE_UPDATE: &str = include_str!("../schemas/foxglove/SceneUpdate.json");
const LOG: &str = include_str!("../schemas/foxglove/Log.json");

/// Index of each channel in [`FOXGLOVE_TOPICS`].
pub const FIX: usize = 0;
pub const TRUTH_FIX: usize = 1;
pub const TF: usize = 2;
pub const POSE: usize = 3;
pub const PLAN: usize = 4;
pub const SCENE: usize = 5;
pub const LOG_TOPIC: usize = 6;

pub const FOXGLOVE_TOPICS: [FoxgloveTopic; 7] = [
    FoxgloveTopic {
        name: "/foxglove/fix",
        schema_name: "foxglove.LocationFix",
        schema: LOCATION_FIX,
    },
    FoxgloveTopic {
        name: "/foxglove/truth_fix",
        schema_name: "foxglove.LocationFix",
        schema: LOCATION_FIX,
    },
    FoxgloveTopic {
        name: "/foxglove/tf",
        schema_name: "foxglove.FrameTransform",
        schema: FRAME_TRANSFORM,
    },
    FoxgloveTopic {
        name: "/foxglove/pose",
        schema_name: "foxglove.PoseInFrame",
        schema: POSE_IN_FRAME,
    },
    FoxgloveTopic {
        name: "/foxglove/plan",
        schema_name: "foxglove.GeoJSON",
        schema: GEOJSON,
    },
    FoxgloveTopic {
        name: "/foxglove/scene",
        schema_name: "foxglove.SceneUpdate",
        schema: SCENE_UPDATE,
    },
    FoxgloveTopic {
        name: "/foxglove/log",
        schema_name: "foxglove.Log",
        schema: LOG,
    },
];

/// The world frame (ENU at the mission origin, on the surface).
pub const WORLD_FRAME: &str = "world";
/// The vehicle's body frame (FLU).
pub const BODY_FRAME: &str = "base_link";

/// Colours of the Map and 3D drawings, RGBA in [0, 1].
const ESTIMATE_COLOUR: [f64; 4] = [0.12, 0.47, 0.71, 1.0];
const TRUTH_COLOUR: [f64; 4] = [1.0, 0.5, 0.05, 1.0];
const PLAN_COLOUR: [f64; 4] = [0.5, 0.5, 0.5, 1.0];
const ZONE_COLOUR: [f64; 4] = [0.84, 0.15, 0.16, 1.0];
const VEHICLE_COLOUR: [f64; 4] = [1.0, 0.85, 0.0, 1.0];

/// Foxglove's time `{sec, nsec}` of a mission time, s: the same nanosecond the MCAP log time
/// carries (negative times are 0).
pub fn stamp(t: f64) -> Value {
    let ns = (t.max(0.0) * 1e9) as u64;
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn colour(c: [f64; 4]) -> Value {
    json!({ "r": c[0], "g": c[1], "b": c[2], "a": c[3] })
}

fn vec3(v: [f64; 3]) -> Value {
    json!({ "x": v[0], "y": v[1], "z": v[2] })
}

fn quat(q: [f64; 4]) -> Value {
    json!({ "x": q[0], "y": q[1], "z": q[2], "w": q[3] })
}

fn finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

/// The pose of the FLU body in the ENU world: (translation, quaternion [x, y, z, w]).
pub fn body_pose(position_ned_m: [f64; 3], euler_rad: [f64; 3]) -> ([f64; 3], [f64; 4]) {
    (ned_to_enu(position_ned_m), orientation_to_ros(euler_rad))
}

/// `position_covariance` when the covariance is unknown (`position_covariance_type` 0).
const UNKNOWN_COVARIANCE: [f64; 9] = [0.0; 9];

/// A `foxglove.LocationFix` at `lat_deg`, `lon_deg`, with the altitude above the sea surface
/// (−depth, m; the sea surface is taken as the ellipsoid) and, where known, the heading
/// (rad clockwise from North, in [0, 2π)). The covariance is unknown (type 0, zeros).
fn location_fix(
    t: f64,
    lat_deg: f64,
    lon_deg: f64,
    depth_m: f64,
    heading_rad: Option<f64>,
    c: [f64; 4],
) -> Value {
    let mut m = json!({
        "timestamp": stamp(t),
        "frame_id": BODY_FRAME,
        "latitude": lat_deg,
        "longitude": lon_deg,
        "altitude": -depth_m,
        "position_covariance": UNKNOWN_COVARIANCE,
        "position_covariance_type": 0,
        "color": colour(c),
    });
    if let Some(h) = heading_rad {
        m["heading"] = json!(h.rem_euclid(TAU));
    }
    m
}

/// The per-record Foxglove messages, indexed like [`FOXGLOVE_TOPICS`] (`None`: not written
/// for this record — a value is not finite, or the truth or the origin is unknown).
pub fn tick_messages(r: &TickRecord, plane: Option<&TangentPlane>) -> [Option<Value>; 4] {
    let n = &r.nav;
    let t = n.time_s;
    let fix = finite(&[n.lat_deg, n.lon_deg, n.position_ned_m[2], n.euler_rad[2]]).then(|| {
        location_fix(
            t,
            n.lat_deg,
            n.lon_deg,
            n.position_ned_m[2],
            Some(n.euler_rad[2]),
            ESTIMATE_COLOUR,
        )
    });
    let truth_fix = plane.filter(|_| finite(&r.truth_ned_m)).map(|p| {
        let (lat, lon, depth) = p.to_geodetic(r.truth_ned_m);
        location_fix(t, lat, lon, depth, None, TRUTH_COLOUR)
    });
    let posed = finite(&n.position_ned_m) && finite(&n.euler_rad);
    let (translation, rotation) = body_pose(n.position_ned_m, n.euler_rad);
    let tf = posed.then(|| {
        json!({
            "timestamp": stamp(t),
            "parent_frame_id": WORLD_FRAME,
            "child_frame_id": BODY_FRAME,
            "translation": vec3(translation),
            "rotation": quat(rotation),
        })
    });
    let pose = posed.then(|| {
        json!({
            "timestamp": stamp(t),
            "frame_id": WORLD_FRAME,
            "pose": { "position": vec3(translation), "orientation": quat(rotation) },
        })
    });
    [fix, truth_fix, tf, pose]
}

/// A GeoJSON feature's `style` (the Map panel's Leaflet path options) in colour `c`.
fn style(c: [f64; 4]) -> Value {
    let byte = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    json!({
        "color": format!("#{:02x}{:02x}{:02x}", byte(c[0]), byte(c[1]), byte(c[2])),
        "opacity": c[3],
        "weight": 3,
    })
}

/// `[lon, lat]` of a {n} point, as GeoJSON orders a position.
fn lon_lat(plane: &TangentPlane, ne: [f64; 2]) -> [f64; 2] {
    let (lat, lon, _) = plane.to_geodetic([ne[0], ne[1], 0.0]);
    [lon, lat]
}

/// The plan as GeoJSON text: a FeatureCollection with a LineString `planned track` through the
/// waypoints, a Point per waypoint and a Polygon per no-go zone (its ring closed), each with
/// a `name` property and a `style` (grey for the plan, red for the zones).
pub fn plan_geojson(plan: &PlannedPath, plane: &TangentPlane) -> String {
    let mut features = Vec::new();
    let track: Vec<[f64; 2]> = plan
        .waypoints
        .iter()
        .map(|w| lon_lat(plane, [w.ned_m[0], w.ned_m[1]]))
        .collect();
    if track.len() >= 2 {
        features.push(json!({
            "type": "Feature",
            "properties": { "name": "planned track", "style": style(PLAN_COLOUR) },
            "geometry": { "type": "LineString", "coordinates": track },
        }));
    }
    for (w, p) in plan.waypoints.iter().zip(&track) {
        features.push(json!({
            "type": "Feature",
            "properties": { "name": w.name, "style": style(PLAN_COLOUR) },
            "geometry": { "type": "Point", "coordinates": p },
        }));
    }
    for z in &plan.no_go_zones {
        let mut ring: Vec<[f64; 2]> = z.polygon_ne_m.iter().map(|&p| lon_lat(plane, p)).collect();
        if let Some(&first) = ring.first() {
            ring.push(first);
        }
        features.push(json!({
            "type": "Feature",
            "properties": { "name": z.name, "style": style(ZONE_COLOUR) },
            "geometry": { "type": "Polygon", "coordinates": [ring] },
        }));
    }
    json!({ "type": "FeatureCollection", "features": features }).to_string()
}

/// The `foxglove.GeoJSON` message of the plan ([`plan_geojson`]).
pub fn plan_message(plan: &PlannedPath, plane: &TangentPlane) -> Value {
    json!({ "geojson": plan_geojson(plan, plane) })
}

fn pose_at(p: [f64; 3]) -> Value {
    json!({ "position": vec3(p), "orientation": quat([0.0, 0.0, 0.0, 1.0]) })
}

/// An entity with every list the schema requires, empty, for the caller to fill.
fn entity(t: f64, frame: &str, id: &str) -> Value {
    json!({
        "timestamp": stamp(t),
        "frame_id": frame,
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": false,
        "metadata": [],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
        "triangles": [], "texts": [], "models": [],
    })
}

fn line(kind: u8, points: Vec<Value>, c: [f64; 4]) -> Value {
    json!({
        "type": kind,
        "pose": pose_at([0.0; 3]),
        "thickness": 3.0,
        "scale_invariant": true,
        "points": points,
        "color": colour(c),
        "colors": [],
        "indices": [],
    })
}

/// `foxglove.LineType`: connected segments, and a closed polygon.
const LINE_STRIP: u8 = 0;
const LINE_LOOP: u8 = 1;

/// The 3D scene at mission time `t`, in the `world` frame: the planned track (a line strip
/// through the waypoints at their planned depths, a sphere and a label at each), each no-go
/// zone (its outline on the surface, labelled) and the vehicle (an arrow along its x axis,
/// locked to `base_link`, so it follows `/foxglove/tf`). `length_m` sizes the drawings.
pub fn scene_message(t: f64, plan: &PlannedPath, length_m: f64) -> Value {
    let size = length_m.max(0.5);
    let mut entities = Vec::new();
    let points: Vec<[f64; 3]> = plan.waypoints.iter().map(|w| ned_to_enu(w.ned_m)).collect();
    if !points.is_empty() {
        let mut track = entity(t, WORLD_FRAME, "planned_track");
        track["lines"] = json!([line(
            LINE_STRIP,
            points.iter().map(|&p| vec3(p)).collect(),
            PLAN_COLOUR
        )]);
        track["spheres"] = Value::Array(
            points
                .iter()
                .map(|&p| {
                    json!({ "pose": pose_at(p), "size": vec3([size; 3]), "color": colour(PLAN_COLOUR) })
                })
                .collect(),
        );
        track["texts"] = Value::Array(
            plan.waypoints
                .iter()
                .zip(&points)
                .map(|(w, &p)| {
                    json!({
                        "pose": pose_at([p[0], p[1], p[2] + size]),
                        "billboard": true, "font_size": 14.0, "scale_invariant": true,
                        "color": colour(PLAN_COLOUR), "text": w.name,
                    })
                })
                .collect(),
        );
        entities.push(track);
    }
    for z in &plan.no_go_zones {
        let mut e = entity(t, WORLD_FRAME, &format!("no_go_zone/{}", z.name));
        let ring: Vec<[f64; 3]> = z
            .polygon_ne_m
            .iter()
            .map(|p| ned_to_enu([p[0], p[1], 0.0]))
            .collect();
        e["lines"] = json!([line(
            LINE_LOOP,
            ring.iter().map(|&p| vec3(p)).collect(),
            ZONE_COLOUR
        )]);
        if let Some(first) = ring.first() {
            e["texts"] = json!([{
                "pose": pose_at(*first),
                "billboard": true, "font_size": 14.0, "scale_invariant": true,
                "color": colour(ZONE_COLOUR), "text": z.name,
            }]);
        }
        entities.push(e);
    }
    let mut vehicle = entity(t, BODY_FRAME, "vehicle");
    vehicle["frame_locked"] = json!(true);
    vehicle["arrows"] = json!([{
        "pose": pose_at([-0.5 * size, 0.0, 0.0]),
        "shaft_length": 0.7 * size,
        "shaft_diameter": 0.15 * size,
        "head_length": 0.3 * size,
        "head_diameter": 0.3 * size,
        "color": colour(VEHICLE_COLOUR),
    }]);
    entities.push(vehicle);
    json!({ "deletions": [], "entities": entities })
}

/// `foxglove.LogLevel` of an event's severity (INFO 2, WARNING 3, ERROR 4).
pub fn log_level(severity: Severity) -> u8 {
    match severity {
        Severity::Info => 2,
        Severity::Warning => 3,
        Severity::Error => 4,
    }
}

/// The `foxglove.Log` message of an event: its level, its detail as the message (its kind
/// when the detail is empty) and its kind as the name, so the Log panel filters by kind.
pub fn log_message(e: &EventRecord) -> Value {
    let message = if e.detail.is_empty() {
        e.kind
    } else {
        e.detail.as_str()
    };
    json!({
        "timestamp": stamp(e.t),
        "level": log_level(e.severity),
        "message": message,
        "name": e.kind,
        "file": "",
        "line": 0,
    })
}

/// What the writer needs once, at start: the tangent plane of the origin, when known.
pub fn plane_of(meta: &TelemetryMeta) -> Option<TangentPlane> {
    meta.origin.map(TangentPlane::new)
}

#[cfg(test)]
#[path = "foxglove_tests.rs"]
mod tests;
