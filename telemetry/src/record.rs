//! The telemetry record of one control tick, and its rendering as named fields.
//!
//! A [`TickRecord`] is a `Copy` value: the tick path fills one and hands it to the bounded
//! queue without allocating. Strings (behaviour names, effector names) travel once, at start,
//! in [`TelemetryMeta`]; the record carries indices.

use seahelm_common::geodesy::GeoPoint;
use seahelm_plugin_api::{
    Constraints, Goal, GuidanceFeedback, NavState, Setpoint, Setpoints, Wrench, MAX_EFFECTORS,
};
use serde_json::{json, Map, Value};

/// Names the records refer to by index.
#[derive(Debug, Clone, Default)]
pub struct TelemetryMeta {
    pub mission: String,
    pub vehicle: String,
    pub effectors: Vec<String>,
    /// Behaviour names; `TickRecord::behaviour` indexes this list.
    pub behaviours: Vec<String>,
    /// Origin of {n}. Without it the true position and the plan have no latitude and
    /// longitude: their map channels (`/foxglove/truth_fix`, `/foxglove/plan`) are not written.
    pub origin: Option<GeoPoint>,
    /// What the mission plans to fly, for the map and the 3D scene.
    pub plan: PlannedPath,
    /// The vehicle's length, m, to size the 3D drawings (0 when unknown).
    pub vehicle_length_m: f64,
}

/// The planned path of a mission, in {n}.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlannedPath {
    /// The waypoints in the order the mission tree flies them.
    pub waypoints: Vec<Waypoint>,
    pub no_go_zones: Vec<Zone>,
}

/// A planned waypoint: the behaviour that flies to it and where, [north, east, depth] m.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    pub name: String,
    pub ned_m: [f64; 3],
}

/// A no-go zone: its name and its polygon's vertices [north, east], m.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    pub name: String,
    pub polygon_ne_m: Vec<[f64; 2]>,
}

/// Everything one control tick produced.
#[derive(Debug, Clone, Copy)]
pub struct TickRecord {
    /// The navigation estimate the chain used.
    pub nav: NavState,
    /// True position in {n} [north, east, depth] m, from the simulator.
    pub truth_ned_m: [f64; 3],
    /// True altitude above the seabed, m.
    pub truth_altitude_m: f64,
    /// Goal from the helm, before avoidance.
    pub goal: Goal,
    /// Depth demand after reactive avoidance (6), m.
    pub safe_depth_m: f64,
    pub constraints: Constraints,
    pub setpoints: Setpoints,
    pub feedback: GuidanceFeedback,
    /// τ_d from the regulators: the regulator outputs.
    pub demand: Wrench,
    /// T·h(u*) of the commands sent (18).
    pub allocated: Wrench,
    pub commands: [f64; MAX_EFFECTORS],
    pub available: [bool; MAX_EFFECTORS],
    /// Measured actuator positions the fault detection saw (rad, rad/s).
    pub measured: [f64; MAX_EFFECTORS],
    /// Wrench of the stuck actuators subtracted from the demand (gnc/fdi.rs).
    pub fixed: Wrench,
    /// Index into `TelemetryMeta::behaviours`, `u16::MAX` when none is running.
    pub behaviour: u16,
    pub emergency: bool,
}

/// One MCAP topic: its name and the JSON Schema of its messages.
pub struct Topic {
    pub name: &'static str,
    pub schema_name: &'static str,
}

pub const TOPICS: [Topic; 8] = [
    Topic {
        name: "/navigation",
        schema_name: "seahelm.Navigation",
    },
    Topic {
        name: "/truth",
        schema_name: "seahelm.Truth",
    },
    Topic {
        name: "/goal",
        schema_name: "seahelm.GoalConstraints",
    },
    Topic {
        name: "/guidance",
        schema_name: "seahelm.Guidance",
    },
    Topic {
        name: "/wrench",
        schema_name: "seahelm.Wrench",
    },
    Topic {
        name: "/actuators",
        schema_name: "seahelm.Actuators",
    },
    Topic {
        name: "/helm",
        schema_name: "seahelm.Helm",
    },
    Topic {
        name: "/events",
        schema_name: "seahelm.Event",
    },
];

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x)
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

fn sp(s: Setpoint) -> Value {
    if s.active {
        num(s.value)
    } else {
        Value::Null
    }
}

fn sp_deg(s: Setpoint) -> Value {
    if s.active {
        num(s.value.to_degrees())
    } else {
        Value::Null
    }
}

fn opt(x: seahelm_plugin_api::abi_stable::std_types::ROption<f64>) -> Value {
    x.into_option().map(num).unwrap_or(Value::Null)
}

pub use seahelm_common::events::nav_source_name as source_name;

/// The message of each topic (except `/events`) for one record, in `TOPICS` order.
pub fn messages(r: &TickRecord, meta: &TelemetryMeta) -> [Value; 7] {
    let n = &r.nav;
    let [roll, pitch, yaw] = n.euler_rad;
    let navigation = json!({
        "t": n.time_s, "lat_deg": n.lat_deg, "lon_deg": n.lon_deg,
        "north_m": num(n.position_ned_m[0]), "east_m": num(n.position_ned_m[1]), "depth_m": num(n.position_ned_m[2]),
        "roll_deg": num(roll.to_degrees()), "pitch_deg": num(pitch.to_degrees()), "heading_deg": num(yaw.to_degrees()),
        "u_mps": num(n.velocity_body_mps[0]), "v_mps": num(n.velocity_body_mps[1]), "w_mps": num(n.velocity_body_mps[2]),
        "p_degps": num(n.angular_velocity_body_radps[0].to_degrees()),
        "q_degps": num(n.angular_velocity_body_radps[1].to_degrees()),
        "r_degps": num(n.angular_velocity_body_radps[2].to_degrees()),
        "altitude_m": opt(n.altitude_m), "source": source_name(n.source),
    });
    let truth = json!({
        "t": n.time_s, "north_m": num(r.truth_ned_m[0]), "east_m": num(r.truth_ned_m[1]),
        "depth_m": num(r.truth_ned_m[2]), "altitude_m": num(r.truth_altitude_m),
    });
    let g = &r.goal;
    let c = &r.constraints;
    let goal = json!({
        "t": n.time_s,
        "start_north_m": num(g.start_ne_m[0]), "start_east_m": num(g.start_ne_m[1]),
        "dest_north_m": num(g.destination_ne_m[0]), "dest_east_m": num(g.destination_ne_m[1]),
        "target_depth_m": num(g.target_depth_m), "safe_depth_m": num(r.safe_depth_m),
        "cruise_speed_mps": num(g.cruise_speed_mps),
        "heading_deg": g.heading_rad.into_option().map(|h| num(h.to_degrees())).unwrap_or(Value::Null),
        "roll_deg": num(g.roll_rad.to_degrees()),
        "timeout_s": num(c.timeout_s), "depth_tolerance_m": num(c.depth_tolerance_m),
        "acceptance_radius_m": num(c.acceptance_radius_m),
        "pitch_min_deg": num(c.pitch_min_rad.to_degrees()), "pitch_max_deg": num(c.pitch_max_rad.to_degrees()),
        "heave_min_mps": num(c.heave_min_mps), "heave_max_mps": num(c.heave_max_mps),
        "min_altitude_m": num(c.min_altitude_m),
    });
    let s = &r.setpoints;
    let f = &r.feedback;
    let guidance = json!({
        "t": n.time_s,
        "surge_mps": sp(s.linear[0]), "sway_mps": sp(s.linear[1]), "heave_mps": sp(s.linear[2]),
        "roll_deg": sp_deg(s.angular[0]), "pitch_deg": sp_deg(s.angular[1]), "heading_deg": sp_deg(s.angular[2]),
        "depth_error_m": opt(f.depth_error_m), "range_to_go_m": opt(f.range_to_go_m),
        "cross_track_m": opt(f.cross_track_m),
    });
    let d = r.demand.as_array();
    let a = r.allocated.as_array();
    let fx = r.fixed.as_array();
    let mut wrench = Map::new();
    wrench.insert("t".into(), num(n.time_s));
    for (i, name) in ["x_n", "y_n", "z_n", "k_nm", "m_nm", "n_nm"]
        .iter()
        .enumerate()
    {
        wrench.insert(format!("demand_{name}"), num(d[i]));
        wrench.insert(format!("allocated_{name}"), num(a[i]));
        wrench.insert(format!("stuck_{name}"), num(fx[i]));
    }
    let mut act = Map::new();
    act.insert("t".into(), num(n.time_s));
    for (i, name) in meta.effectors.iter().enumerate().take(MAX_EFFECTORS) {
        act.insert(format!("{name}_command"), num(r.commands[i]));
        act.insert(format!("{name}_measured"), num(r.measured[i]));
        act.insert(format!("{name}_available"), Value::Bool(r.available[i]));
    }
    let behaviour = meta
        .behaviours
        .get(r.behaviour as usize)
        .map(String::as_str)
        .unwrap_or("");
    let helm = json!({ "t": n.time_s, "behaviour": behaviour, "emergency": r.emergency });
    [
        navigation,
        truth,
        goal,
        guidance,
        Value::Object(wrench),
        Value::Object(act),
        helm,
    ]
}

/// JSON Schema (draft-07) of a message: every field of `example` with its JSON type, nullable
/// where a field may be absent (inactive set-points, unknown altitude).
pub fn schema_of(title: &str, example: &Value) -> Value {
    let mut props = Map::new();
    if let Value::Object(o) = example {
        for (k, v) in o {
            let ty = match v {
                Value::Bool(_) => json!(["boolean"]),
                Value::String(_) => json!(["string"]),
                _ => json!(["number", "null"]),
            };
            props.insert(k.clone(), json!({ "type": ty }));
        }
    }
    json!({
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": title,
        "type": "object",
        "properties": props,
    })
}

/// Schema of `/events`.
pub fn event_schema() -> Value {
    json!({
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": "seahelm.Event",
        "type": "object",
        "properties": {
            "t": { "type": "number" },
            "kind": { "type": "string" },
            "detail": { "type": "string" }
        },
        "required": ["t", "kind", "detail"]
    })
}

/// A plausible record at time `t` (north = t, east = 2t, 10 m deep), for tests of the
/// telemetry's readers. Always built: a feature for it would give the test build a second
/// copy of every crate above this one.
#[doc(hidden)]
pub fn sample(t: f64) -> TickRecord {
    let mut nav = NavState::AT_ORIGIN;
    nav.time_s = t;
    nav.position_ned_m = [t, 2.0 * t, 10.0];
    let mut setpoints = Setpoints::INACTIVE;
    setpoints.angular[1] = Setpoint::active(-0.1);
    TickRecord {
        nav,
        truth_ned_m: nav.position_ned_m,
        truth_altitude_m: 40.0,
        goal: Goal {
            destination_ne_m: [100.0, 200.0],
            target_depth_m: 10.0,
            ..Goal::IDLE
        },
        safe_depth_m: 10.0,
        constraints: Constraints::DEFAULT,
        setpoints,
        feedback: GuidanceFeedback::NONE,
        demand: Wrench {
            force_n: [t, 0.0, 0.0],
            moment_nm: [0.0; 3],
        },
        allocated: Wrench::ZERO,
        commands: [t.sin(); MAX_EFFECTORS],
        available: [true; MAX_EFFECTORS],
        measured: [t.sin(); MAX_EFFECTORS],
        fixed: Wrench::ZERO,
        behaviour: 0,
        emergency: false,
    }
}
