//! Expansion on numbers: lawnmower geometry, subtree parameters, defaults, lat/lon positions.

use super::plan::{BehaviourKind, PlanKind, PlanNode};
use super::Mission;
use std::path::Path;

const HEADER: &str = "name: t\nvehicle: v\norigin: {lat: 50, lon: -4}\n\
defaults: {speed: 1.1 m/s, depth: 40 m, depth_tolerance: 1, acceptance_radius: 10, \
pitch_min: -15 deg, pitch_max: 15 deg, modes: {frontal: frontal_disabled, \
vertical: flight_depth, horizontal: track_following}}\n";

fn load(body: &str) -> Mission {
    match Mission::from_str(&format!("{HEADER}{body}"), Path::new("t.yaml")) {
        Ok(m) => m,
        Err(e) => panic!("{}", e.render()),
    }
}

fn tracks(n: &PlanNode) -> Vec<([f64; 2], [f64; 2])> {
    let mut v = Vec::new();
    if let PlanKind::Behaviour(b) = &n.kind {
        if let BehaviourKind::Track { from, to } = b.kind {
            v.push((from.unwrap_or([f64::NAN; 2]), to));
        }
    }
    for c in &n.children {
        v.extend(tracks(c));
    }
    v
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
}

#[test]
fn lawnmower_heading_east_grows_to_starboard_south() {
    // Legs along 090°, starboard of east is south: leg i is offset i·200 m to the south.
    let m = load(
        "tree: {lawnmower: {start: {north: 0, east: 0}, legs: 3, length: 1 km, spacing: 200 m, leg_heading: 90 deg}}\n",
    );
    let t = tracks(&m.plan.tree);
    let want = [
        ([0.0, 0.0], [0.0, 1000.0]),
        ([0.0, 1000.0], [-200.0, 1000.0]),
        ([-200.0, 1000.0], [-200.0, 0.0]),
        ([-200.0, 0.0], [-400.0, 0.0]),
        ([-400.0, 0.0], [-400.0, 1000.0]),
    ];
    assert_eq!(t.len(), want.len());
    for (got, w) in t.iter().zip(want) {
        assert!(close(got.0, w.0) && close(got.1, w.1), "{got:?} vs {w:?}");
    }
}

#[test]
fn subtree_parameters_are_substituted_per_call() {
    let m = load(
        "tree: {sequence: {children: [\
           {subtree: {ref: leg, args: {n: 100, d: \"20 m\"}}},\
           {subtree: {ref: leg, args: {n: \"1 km\", d: 30}}}]}}\n\
         subtrees:\n  leg:\n    params: [n, d]\n    tree: {track: {to: {north: $n, east: 0}, depth: $d}}\n",
    );
    let b = m.plan.behaviours();
    let got: Vec<(f64, f64)> = b
        .iter()
        .filter_map(|(_, b)| match b.kind {
            BehaviourKind::Track { to, .. } => Some((to[0], b.depth_m)),
            _ => None,
        })
        .collect();
    assert_eq!(got, vec![(100.0, 20.0), (1000.0, 30.0)]);
    // Defaults reach behaviours that do not override them.
    assert_eq!(b[0].1.speed_mps, 1.1);
}

#[test]
fn lat_lon_positions_land_on_the_tangent_plane() {
    // 0.01° of latitude at 50° N: M·π/180·0.01 with M = 6 373 497 m → 1112.4 m.
    let m = load("tree: {waypoint: {at: {lat: 50.01, lon: -4}}}\n");
    let (_, b) = m.plan.behaviours()[0];
    let BehaviourKind::Track { to, .. } = b.kind else {
        panic!("not a track")
    };
    assert!((to[0] - 1112.4).abs() < 0.5 && to[1].abs() < 1e-6, "{to:?}");
}

#[test]
fn mode_short_names_map_to_standard_ids() {
    let m = load(
        "tree: {waypoint: {at: {north: 0, east: 0}, modes: {horizontal: acme.guidance.spiral}}}\n",
    );
    assert_eq!(
        m.plan.modes,
        vec![
            "seahelm.guidance.frontal_disabled",
            "seahelm.guidance.flight_depth",
            "seahelm.guidance.track_following",
            "acme.guidance.spiral"
        ]
    );
}

#[test]
fn default_abort_surfaces_within_one_metre_nose_level_or_up() {
    let src = HEADER.replace("depth_tolerance: 1", "depth_tolerance: 50") + "tree: {surface: {}}\n";
    let m = Mission::from_str(&src, Path::new("t.yaml")).expect("parses");
    let PlanKind::Behaviour(b) = &m.plan.abort.kind else {
        panic!("abort is a behaviour")
    };
    assert_eq!(b.kind, BehaviourKind::Surface { await_fix_s: 0.0 });
    assert_eq!(b.constraints.depth_tolerance_m, 1.0);
    assert_eq!(b.constraints.pitch_min_rad, 0.0);
    assert_eq!(b.depth_m, 0.0);
}

#[test]
fn simulation_section_reads_every_environment_and_fault_kind() {
    use super::simulation::{CurrentSpec, FaultKind, SeabedSpec};
    let m = load(
        "tree: {surface: {}}\nsimulation:\n  current:\n    profile:\n      - {depth: 0 m, speed: 0.3 m/s, towards: 180 deg}\n      - {depth: 100 m, speed: 0.1 m/s, towards: 170 deg}\n  seabed: {slope: {depth: 80 m, gradient: 0.02, downhill: 0 deg}}\n  max_time: 3 h\n  faults:\n    - {at: 10 s, fault: {actuator_dead: {index: 1}}}\n    - {at: 20 s, fault: {actuator_stuck: {index: 2, value: 0.1}}}\n    - {at: 30 s, fault: {actuator_reduced: {index: 3, factor: 0.5}}}\n    - {at: 40 s, fault: {sensor_frozen: {sensor: depth}}}\n    - {at: 50 s, fault: {sensor_nan: {sensor: dvl}}}\n    - {at: 1 min, fault: {sensor_dropout: {sensor: gps}}}\n    - {at: 70 s, fault: {sensor_jump: {sensor: depth, offset: 12}}}\n    - {at: 80 s, fault: {current_change: {constant: {speed: 1 kn, towards: 90 deg}}}}\n    - {at: 90 s, fault: {leak: {}}}\n    - {at: 100 s, fault: {plugin_fault: {plugin: track_following}}}\n",
    );
    let sim = m.spec.simulation.expect("simulation section");
    assert!(
        matches!(sim.current.as_ref().map(|c| &c.value), Some(CurrentSpec::Profile(l)) if l.len() == 2)
    );
    assert!(matches!(
        sim.seabed.as_ref().map(|s| &s.value),
        Some(SeabedSpec::Slope(_))
    ));
    assert_eq!(sim.max_time.and_then(|q| q.get()), Some(10_800.0));
    assert_eq!(sim.faults.len(), 10);
    // Each fault and its effector index keep where they are written.
    let at = |l: serde_saphyr::Location| -> String {
        let line = m.source.lines().nth(l.line() as usize - 1).unwrap();
        line[l.column() as usize - 1..].to_string()
    };
    assert!(at(sim.faults[0].referenced).starts_with("{at: 10 s"));
    match &sim.faults[1].value.fault {
        FaultKind::ActuatorStuck(a) => {
            assert_eq!(a.index.value, 2);
            assert!(at(a.index.referenced).starts_with("2, value"));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(sim.faults[5].value.at.get(), Some(60.0));
    assert!(
        matches!(sim.faults[7].value.fault, FaultKind::CurrentChange(CurrentSpec::Constant(ref c)) if (c.speed.get().unwrap() - 0.514_444).abs() < 1e-5)
    );
}

#[test]
fn vehicle_health_defaults_fill_in_what_the_mission_does_not_declare() {
    use super::plan::{Action, CheckKind, HealthCheck};
    let mut m = load(
        "health:\n  - {check: {max_depth: {limit: 100 m}}, action: abort}\ntree: {surface: {}}\n",
    );
    let check = |kind: CheckKind| HealthCheck {
        name: "vehicle".into(),
        kind,
        action: Action::Emergency,
        debounce_s: 0.0,
        clear_after_s: 10.0,
        escalate_after_s: None,
        at: serde_saphyr::Location::UNKNOWN,
    };
    m.plan.merge_health_defaults(&[
        check(CheckKind::MaxDepth {
            limit_m: 1500.0,
            hysteresis_m: 1.0,
        }),
        check(CheckKind::Leak),
    ]);
    assert_eq!(m.plan.health.len(), 2);
    assert!(
        matches!(m.plan.health[0].kind, CheckKind::MaxDepth { limit_m, .. } if limit_m == 100.0)
    );
    assert_eq!(m.plan.health[1].kind, CheckKind::Leak);
}

#[test]
fn no_go_zones_expand_with_units_and_strategies_are_kept_in_order() {
    let m = load(
        "avoidance:\n  on_recommendation: skip\n  no_go_zones:\n\
         \x20   - name: wreck\n      polygon: [{north: 1 km, east: 0 m}, {north: 1 km, east: 200 m}, {north: 1200, east: 100 m}]\n\
         \x20   - polygon: [{north: 0, east: 0}, {north: 0, east: 10}, {north: 10, east: 10}, {north: 10, east: 0}]\n\
         \x20 strategies:\n    - plugin: seahelm.avoidance.no_go_zones\n      params: {margin_m: 30}\n\
         \x20   - plugin: seahelm.avoidance.visibility_graph\n\
         tree: {track: {to: {north: 2 km, east: 0}}}\n",
    );
    let z = &m.plan.no_go_zones;
    assert_eq!(z.len(), 2);
    assert_eq!(z[0].name, "wreck");
    assert_eq!(
        z[0].polygon,
        vec![[1000.0, 0.0], [1000.0, 200.0], [1200.0, 100.0]]
    );
    assert_eq!(z[1].name, "zone 1");
    let ids: Vec<_> = m
        .plan
        .avoidance_strategies
        .iter()
        .map(|s| s.plugin.as_str())
        .collect();
    assert_eq!(
        ids,
        [
            "seahelm.avoidance.no_go_zones",
            "seahelm.avoidance.visibility_graph"
        ]
    );
    assert_eq!(m.plan.avoidance_strategies[0].params["margin_m"], 30);
    // The parameter the plugins receive.
    let p = super::plan::NoGoZone::to_param(z);
    assert_eq!(p[0]["name"], "wreck");
    assert_eq!(p[0]["polygon"][2][0], 1200.0);
    assert_eq!(p[1]["polygon"].as_array().unwrap().len(), 4);
}

#[test]
fn a_zone_vertex_in_lat_lon_lands_on_the_tangent_plane() {
    // 0.001° of latitude north of the origin at 50° N is ≈ 111.2 m (WGS-84 meridian arc).
    let m = load(
        "avoidance:\n  no_go_zones:\n    - polygon: [{lat: 50.001, lon: -4}, {north: 0, east: 50}, {north: 0, east: -50}]\n\
         tree: {track: {to: {north: 2 km, east: 0}}}\n",
    );
    let v = m.plan.no_go_zones[0].polygon[0];
    assert!((v[0] - 111.2).abs() < 0.3 && v[1].abs() < 1e-6, "{v:?}");
}

/// The schema's `default` of a declared field, parsed back with the field's unit.
fn schema_default<K: super::units::Kind>(
    schema: &serde_json::Value,
    def: &str,
    field: &str,
) -> f64 {
    let d = &schema["definitions"][def]["properties"][field]["default"];
    let text = match d {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => n.to_string(),
        _ => panic!("{def}.{field} has no default in the schema: {d}"),
    };
    K::parse(&text).unwrap_or_else(|e| panic!("{def}.{field}: {e}"))
}

#[test]
fn declared_defaults_are_the_ones_the_expander_applies_and_the_schema_states() {
    use super::fields::{defaults, health};
    use super::plan::{BehaviourKind, CheckKind};
    use super::units::{Metres, MetresPerSecond, Radians, Seconds};
    let m = load(
        "health:\n\
         - {check: {max_depth: {limit: 100}}, action: abort}\n\
         - {check: {min_altitude: {limit: 5}}, action: warn}\n\
         - {check: {depth_sensor: {}}, action: emergency}\n\
         tree: {wait_gps_fix: {}}\n",
    );
    let schema = super::schema();
    let h = &m.plan.health;
    let want = |f: Option<f64>| f.expect("a declared default");
    assert_eq!(h[0].debounce_s, want(health::DEBOUNCE.default_value()));
    assert_eq!(
        h[0].debounce_s,
        schema_default::<Seconds>(&schema, "HealthSpec", "debounce")
    );
    assert_eq!(
        h[0].clear_after_s,
        want(health::CLEAR_AFTER.default_value())
    );
    assert_eq!(
        h[0].clear_after_s,
        schema_default::<Seconds>(&schema, "HealthSpec", "clear_after")
    );
    let hysteresis = want(super::checks::HYSTERESIS.default_value());
    for def in ["MaxDepthSpec", "MinAltitudeSpec"] {
        assert_eq!(
            schema_default::<Metres>(&schema, def, "hysteresis"),
            hysteresis
        );
    }
    assert!(
        matches!(h[0].kind, CheckKind::MaxDepth { hysteresis_m, .. } if hysteresis_m == hysteresis)
    );
    assert!(
        matches!(h[1].kind, CheckKind::MinAltitude { hysteresis_m, .. } if hysteresis_m == hysteresis)
    );
    let stale = schema_default::<Seconds>(&schema, "DepthSensorSpec", "stale_after");
    assert_eq!(
        stale,
        want(super::checks::depth_sensor::STALE_AFTER.default_value())
    );
    assert!(
        matches!(h[2].kind, CheckKind::DepthSensor { stale_after_s, .. } if stale_after_s == stale)
    );
    // HEADER writes a depth; the other defaults are left out.
    let b = &m.plan.default_behaviour;
    assert_eq!(
        b.roll_rad,
        schema_default::<Radians>(&schema, "Defaults", "roll")
    );
    let c = &b.constraints;
    assert_eq!(
        c.heave_min_mps,
        schema_default::<MetresPerSecond>(&schema, "Defaults", "heave_min")
    );
    assert_eq!(
        c.heave_max_mps,
        schema_default::<MetresPerSecond>(&schema, "Defaults", "heave_max")
    );
    assert_eq!(
        c.min_altitude_m,
        schema_default::<Metres>(&schema, "Defaults", "min_altitude")
    );
    // Not stated: the mode keeps its own parameter, and the schema states no default.
    assert_eq!(m.plan.guidance.look_ahead_m, None);
    assert!(
        schema["definitions"]["Defaults"]["properties"]["look_ahead"]
            .get("default")
            .is_none()
    );
    assert_eq!(
        schema_default::<Metres>(&schema, "Defaults", "depth"),
        want(defaults::DEPTH.default_value())
    );
    let max_age = schema_default::<Seconds>(&schema, "WaitGpsFixSpec", "max_age");
    assert_eq!(
        max_age,
        want(super::nodes::wait_gps_fix::MAX_AGE.default_value())
    );
    let behaviours = m.plan.behaviours();
    assert!(
        matches!(behaviours[0].1.kind, BehaviourKind::WaitGpsFix { max_age_s, .. } if max_age_s == max_age),
        "{:?}",
        behaviours[0].1.kind
    );
}

#[test]
fn every_declared_field_is_a_property_of_its_schema_definition() {
    let schema = super::schema();
    for (def, fields) in super::fields::declared() {
        let def = def.as_ref();
        let definition = if def.is_empty() {
            &schema
        } else {
            &schema["definitions"][def]
        };
        assert!(definition.is_object(), "no definition `{def}`");
        let props = &definition["properties"];
        for d in fields {
            // Common behaviour fields a behaviour does not take (`surface` has no depth).
            if props.get(d.name).is_none() && super::fields::behaviour::ALL.contains(d) {
                continue;
            }
            let p = &props[d.name];
            assert!(p.is_object(), "`{def}` has no field `{}`", d.name);
            assert!(p.get("x-range").is_some(), "{def}.{}", d.name);
            if d.min.is_finite() && d.bare {
                assert_eq!(p["minimum"], d.min, "{def}.{}", d.name);
            }
            if d.max.is_finite() && d.bare {
                assert_eq!(p["maximum"], d.max, "{def}.{}", d.name);
            }
            if !d.bare {
                // Never a bare number: a numeric bound could only mislead.
                assert!(
                    p.get("minimum").is_none() && p.get("maximum").is_none(),
                    "{def}.{}",
                    d.name
                );
            }
            assert_eq!(p.get("multipleOf").is_some(), d.whole, "{def}.{}", d.name);
        }
    }
}

#[test]
fn the_schema_has_no_null_default() {
    let text = super::schema().to_string();
    assert!(!text.contains("\"default\":null"), "{text}");
}

#[test]
fn a_range_error_names_the_field_in_the_unit_it_is_written_in() {
    let src = format!("{HEADER}tree: {{track: {{to: {{north: 0, east: 0}}, roll: 60 deg}}}}\n");
    let e = Mission::from_str(&src, Path::new("t.yaml")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("roll (deg) = 60.000 deg is out of range [-45.837 deg, 45.837 deg]"),
        "{msg}"
    );
}

#[test]
fn a_link_check_defaults_to_one_second_and_a_mission_without_one_gets_the_default() {
    use super::plan::{Action, CheckKind};
    let m = load(
        "health:\n  - {check: {link: {}}, action: abort}\n  - {check: {link: {silent_after: 0.5 s}}, action: warn}\ntree: {surface: {}}\n",
    );
    assert_eq!(
        m.plan.health[0].kind,
        CheckKind::Link {
            silent_after_s: 1.0
        }
    );
    assert_eq!(
        m.plan.health[1].kind,
        CheckKind::Link {
            silent_after_s: 0.5
        }
    );
    assert_eq!(m.plan.link_silent_after_s(), 0.5, "the first to trip");
    assert_eq!(
        m.plan.effective_health().len(),
        3,
        "the mission's two and the default plugin check; no default link check"
    );

    let bare = load("tree: {surface: {}}\n");
    let link: Vec<_> = bare
        .plan
        .effective_health()
        .into_iter()
        .filter(|h| matches!(h.kind, CheckKind::Link { .. }))
        .collect();
    assert_eq!(link.len(), 1);
    assert_eq!(link[0].name, "link (default)");
    assert_eq!(link[0].action, Action::Emergency);
    assert_eq!(link[0].debounce_s, 0.0);
    assert_eq!(bare.plan.link_silent_after_s(), 1.0);
}

#[test]
fn a_link_check_shorter_than_a_tenth_of_a_second_is_refused_at_its_line() {
    let src = format!(
        "{HEADER}health:\n  - {{check: {{link: {{silent_after: 0.02 s}}}}, action: emergency}}\ntree: {{surface: {{}}}}\n"
    );
    let e = Mission::from_str(&src, Path::new("t.yaml")).unwrap_err();
    let msg = e.render();
    assert!(msg.contains("silent_after"), "{msg}");
    let header_lines = HEADER.lines().count();
    assert!(
        msg.contains(&format!("t.yaml:{}:", header_lines + 2)),
        "located on the check's line: {msg}"
    );
}

/// Each kind of `nodes/` is reached through its registration: its YAML key parses, its
/// expansion names it, and a value out of its declared range is refused at the value.
#[test]
fn each_registered_node_kind_expands_under_its_own_name() {
    use super::plan::Condition;
    let m = load(
        "tree: {sequence: {children: [\
           {elapsed: {less_than: 10 min}},\
           {gps_fix_age: {max: 30 s}},\
           {distance_from: {point: {north: 10 m, east: 0 m}, max: 2 km}},\
           {inside_polygon: {points: [{north: 0, east: 0}, {north: 9, east: 0}, {north: 0, east: 9}]}},\
           {nav_source: {any_of: [ins]}},\
           {actuators_available: {indices: [0, 2]}},\
           {timeout: {after: 1 h, child: {surface: {}}}}]}}\n",
    );
    let c = &m.plan.tree.children;
    let paths: Vec<&str> = c.iter().map(|n| n.path.as_str()).collect();
    assert_eq!(
        paths,
        [
            "tree/0:sequence/0:elapsed",
            "tree/0:sequence/1:gps_fix_age",
            "tree/0:sequence/2:distance_from",
            "tree/0:sequence/3:inside_polygon",
            "tree/0:sequence/4:nav_source",
            "tree/0:sequence/5:actuators_available",
            "tree/0:sequence/6:timeout",
        ]
    );
    assert_eq!(c[6].children[0].path, "tree/0:sequence/6:timeout/0:surface");
    assert!(matches!(c[6].kind, PlanKind::Timeout { after_s } if after_s == 3600.0));
    assert!(
        matches!(&c[3].kind, PlanKind::Condition(Condition::InsidePolygon { points }) if points.len() == 3)
    );
    assert!(
        matches!(&c[5].kind, PlanKind::Condition(Condition::ActuatorsAvailable { indices }) if indices == &[0, 2])
    );
    assert!(matches!(
        c[0].kind,
        PlanKind::Condition(Condition::Elapsed { at_least_s, less_than_s })
            if at_least_s == 0.0 && less_than_s == 600.0
    ));
    assert!(
        matches!(c[1].kind, PlanKind::Condition(Condition::GpsFixAge { max_s }) if max_s == 30.0)
    );
    assert!(matches!(
        c[2].kind,
        PlanKind::Condition(Condition::DistanceFrom { point, max_m })
            if point == [10.0, 0.0] && max_m == 2000.0
    ));
    let body = "tree: {gps_fix_age: {max: -1 s}}\n";
    let e = Mission::from_str(&format!("{HEADER}{body}"), Path::new("t.yaml")).unwrap_err();
    assert_eq!((e.line, e.column), (5, 27), "{}", e.render());
    assert!(
        e.message
            .contains("gps_fix_age.max (s) = -1 s is out of range [0 s, 100000000 s]"),
        "{}",
        e.message
    );
}

/// The behaviours and the control node of `nodes/` are named after their YAML keys too.
#[test]
fn each_registered_behaviour_and_control_is_named_after_its_key() {
    let m = load(
        "tree: {parallel: {children: [\
           {track: {to: {north: 100 m, east: 0 m}}},\
           {waypoint: {at: {north: 0 m, east: 100 m}}},\
           {profile: {to: {north: 500 m, east: 0 m}, upper: 10 m, lower: 30 m, hold: 10 s, pitch: 10 deg}},\
           {hover: {duration: 1 min}},\
           {hold_position: {duration: 1 min}},\
           {dive: {depth: 20 m}},\
           {surface: {}},\
           {wait_gps_fix: {}},\
           {lawnmower: {start: {north: 0, east: 0}, legs: 2, length: 100 m, spacing: 20 m, leg_heading: 0 deg}}]}}\n",
    );
    assert!(matches!(
        m.plan.tree.kind,
        PlanKind::Parallel {
            success_threshold: 9,
            failure_threshold: 1
        }
    ));
    let paths: Vec<&str> = m
        .plan
        .tree
        .children
        .iter()
        .map(|n| n.path.as_str())
        .collect();
    let kinds = [
        "track",
        "waypoint",
        "profile",
        "hover",
        "hold_position",
        "dive",
        "surface",
        "wait_gps_fix",
        "lawnmower",
    ];
    let want: Vec<String> = kinds
        .iter()
        .enumerate()
        .map(|(i, k)| format!("tree/0:parallel/{i}:{k}"))
        .collect();
    assert_eq!(paths, want);
    // two legs and the crossing track between them
    assert_eq!(m.plan.tree.children[8].children.len(), 3);
}

/// The kinds that share a YAML form are told apart by their registration: each expands to
/// its own plan node under its own name, and a subtree call is named after the subtree.
#[test]
fn each_kind_of_a_shared_form_expands_to_its_own_plan_node() {
    use super::plan::Condition;
    let m = load(
        "tree: {sequence: {children: [\
           {memory_sequence: {children: [{surface: {}}]}},\
           {fallback: {children: [{surface: {}}]}},\
           {reactive_sequence: {children: [{surface: {}}]}},\
           {reactive_fallback: {children: [{surface: {}}]}},\
           {retry: {times: 3, child: {surface: {}}}},\
           {repeat: {times: 2, child: {surface: {}}}},\
           {invert: {child: {depth: {max: 5 m}}}},\
           {force_success: {child: {altitude: {min: 3 m}}}},\
           {force_failure: {child: {surface: {}}}},\
           {subtree: {ref: up}}]}}\n\
         subtrees:\n  up: {tree: {surface: {}}}\n",
    );
    assert!(matches!(m.plan.tree.kind, PlanKind::Sequence));
    let c = &m.plan.tree.children;
    let paths: Vec<&str> = c.iter().map(|n| n.path.as_str()).collect();
    let names = [
        "0:memory_sequence",
        "1:fallback",
        "2:reactive_sequence",
        "3:reactive_fallback",
        "4:retry",
        "5:repeat",
        "6:invert",
        "7:force_success",
        "8:force_failure",
        "up",
    ];
    let want: Vec<String> = names
        .iter()
        .map(|k| format!("tree/0:sequence/{k}"))
        .collect();
    assert_eq!(paths, want);
    let kinds: Vec<&PlanKind> = c.iter().map(|n| &n.kind).collect();
    assert!(matches!(
        kinds[..],
        [
            PlanKind::MemorySequence,
            PlanKind::Fallback,
            PlanKind::ReactiveSequence,
            PlanKind::ReactiveFallback,
            PlanKind::Retry { times: 3 },
            PlanKind::Repeat { times: 2 },
            PlanKind::Invert,
            PlanKind::ForceSuccess,
            PlanKind::ForceFailure,
            PlanKind::Sequence,
        ]
    ));
    assert!(c.iter().all(|n| n.children.len() == 1));
    assert!(matches!(
        c[6].children[0].kind,
        PlanKind::Condition(Condition::Depth { min_m, max_m }) if min_m == 0.0 && max_m == 5.0
    ));
    assert!(matches!(
        c[7].children[0].kind,
        PlanKind::Condition(Condition::Altitude { min_m, max_m })
            if min_m == 3.0 && max_m == f64::INFINITY
    ));
    assert_eq!(c[9].children[0].path, "tree/0:sequence/up/0:surface");
    // Each kind's own name in its range error.
    for (body, said, at) in [
        (
            "tree: {repeat: {times: 0, child: {surface: {}}}}\n",
            "repeat.times",
            (5, 24),
        ),
        (
            "tree: {retry: {times: 1.5, child: {surface: {}}}}\n",
            "retry.times",
            (5, 23),
        ),
        (
            "tree: {altitude: {max: -2 m}}\n",
            "altitude.max (m) = -2 m",
            (5, 24),
        ),
    ] {
        let e = Mission::from_str(&format!("{HEADER}{body}"), Path::new("t.yaml")).unwrap_err();
        assert_eq!((e.line, e.column), at, "{}", e.render());
        assert!(e.message.contains(said), "{}", e.message);
    }
}

/// A kind's YAML key is the kind its nodes are named after, for every registered kind.
#[test]
fn every_kind_of_the_schema_is_a_registered_kind_named_by_its_key() {
    let schema = super::schema();
    let kinds: Vec<String> = schema["definitions"]["Node"]["oneOf"]
        .as_array()
        .expect("a node is one of its kinds")
        .iter()
        .map(|v| {
            let props = v["properties"].as_object().expect("a one-key mapping");
            assert_eq!(props.len(), 1);
            assert!(v.get("x-category").is_some(), "{v}");
            props.keys().next().cloned().unwrap_or_default()
        })
        .collect();
    assert_eq!(kinds.len(), 30, "{kinds:?}");
    for k in &kinds {
        let spec: super::spec::NodeSpec = match serde_saphyr::from_str(&format!("{k}: {{}}")) {
            Ok(s) => s,
            // Required fields missing: the key was still the kind's.
            Err(e) => {
                assert!(!e.to_string().contains("unknown variant"), "{k}: {e}");
                continue;
            }
        };
        assert_eq!(spec.kind(), k);
    }
}

/// Each health check of `checks/` is reached through its registration: an unnamed check is
/// named after its key, expands to its own kind with its declared defaults, and a value out
/// of range is refused at the value, named by the check's key.
#[test]
fn each_registered_check_expands_under_its_own_name() {
    use super::plan::CheckKind;
    use super::spec::NavSourceName;
    let m = load(
        "health:\n\
         - {check: {max_depth: {limit: 100 m}}, action: abort}\n\
         - {check: {min_altitude: {limit: 5 m, hysteresis: 2 m}}, action: warn}\n\
         - {check: {depth_sensor: {frozen_after: 30 s}}, action: emergency}\n\
         - {check: {navigation: {allowed: [ins]}}, action: skip}\n\
         - {check: {actuators: {indices: [0, 3]}}, action: warn}\n\
         - {check: {plugin: {}}, action: emergency}\n\
         - {check: {mission_timeout: {limit: 2 h}}, action: abort}\n\
         - {check: {geofence: {polygon: [{north: 0, east: 0}, {north: 9, east: 0}, {north: 0, east: 9}]}}, action: abort}\n\
         - {check: {leak: {}}, action: emergency}\n\
         - {check: {link: {silent_after: 3 s}}, action: emergency}\n\
         tree: {surface: {}}\n",
    );
    let h = &m.plan.health;
    let names: Vec<&str> = h.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "max_depth",
            "min_altitude",
            "depth_sensor",
            "navigation",
            "actuators",
            "plugin",
            "mission_timeout",
            "geofence",
            "leak",
            "link"
        ]
    );
    let k: Vec<&CheckKind> = h.iter().map(|c| &c.kind).collect();
    assert!(
        matches!(k[0], CheckKind::MaxDepth { limit_m, hysteresis_m } if *limit_m == 100.0 && *hysteresis_m == 1.0)
    );
    assert!(
        matches!(k[1], CheckKind::MinAltitude { limit_m, hysteresis_m } if *limit_m == 5.0 && *hysteresis_m == 2.0)
    );
    assert!(matches!(
        k[2],
        CheckKind::DepthSensor { stale_after_s, frozen_after_s: Some(f), max_jump_m: None }
            if *stale_after_s == 2.0 && *f == 30.0
    ));
    assert!(matches!(k[3], CheckKind::Navigation { allowed } if allowed == &[NavSourceName::Ins]));
    assert!(matches!(k[4], CheckKind::Actuators { mask: 0b1001 }));
    assert!(matches!(k[5], CheckKind::Plugin));
    assert!(matches!(k[6], CheckKind::MissionTimeout { limit_s } if *limit_s == 7200.0));
    assert!(matches!(k[7], CheckKind::Geofence { polygon } if polygon.len() == 3));
    assert!(matches!(k[8], CheckKind::Leak));
    assert!(matches!(k[9], CheckKind::Link { silent_after_s } if *silent_after_s == 3.0));
    for (body, written, said) in [
        (
            "health: [{check: {max_depth: {limit: -1 m}}, action: warn}]\n",
            "-1 m",
            "max_depth.limit (m) = -1 m is out of range [0 m, 11000 m]",
        ),
        (
            "health: [{check: {depth_sensor: {max_jump: 20 km}}, action: warn}]\n",
            "20 km",
            "depth_sensor.max_jump (m) = 20000 m is out of range [0 m, 11000 m]",
        ),
        (
            "health: [{check: {mission_timeout: {limit: 0.5 s}}, action: warn}]\n",
            "0.5 s",
            "mission_timeout.limit (s) = 0.5 s is out of range [1 s, 100000000 s]",
        ),
    ] {
        let e = Mission::from_str(
            &format!("{HEADER}{body}tree: {{surface: {{}}}}\n"),
            Path::new("t.yaml"),
        )
        .unwrap_err();
        assert_eq!(e.line, 5, "{}", e.render());
        assert!(e.message.contains(said), "{}", e.message);
        let column = body.find(written).map(|i| i as u64 + 1);
        assert_eq!(Some(e.column), column, "{}", e.render());
    }
}
