//! Scenario tests: every mission in `missions/` flown by `seahelm run` in the simulator,
//! through the real `.so` plugins, ending with the outcome it promises (issue 4 item 9).

mod common;

use serde_json::Value;
use std::path::PathBuf;

/// Runs `seahelm run MISSION --out DIR` and returns (exit code, summary.json).
fn fly(mission: &str) -> (Option<i32>, Value, tempfile::TempDir) {
    let out = tempfile::tempdir().expect("temp dir");
    let path: PathBuf = common::root().join(mission);
    let o = common::seahelm(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(out.path().join("summary.json")).unwrap_or_else(|e| {
        panic!(
            "{mission}: no summary.json ({e}); stderr: {}",
            common::stderr(&o)
        )
    });
    let summary: Value = serde_json::from_str(&text).expect("summary.json is JSON");
    (o.status.code(), summary, out)
}

fn metric(s: &Value, name: &str) -> f64 {
    s["metrics"][name]
        .as_f64()
        .unwrap_or_else(|| panic!("metrics.{name} missing: {s}"))
}

fn kinds(s: &Value) -> Vec<String> {
    s["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap().to_string())
        .collect()
}

fn check_summary_shape(s: &Value) {
    for key in [
        "mission",
        "vehicle",
        "outcome",
        "sim_time_s",
        "wall_time_s",
        "ticks",
        "behaviours",
        "events",
        "metrics",
    ] {
        assert!(!s[key].is_null(), "summary.json lacks `{key}`");
    }
    for m in [
        "cross_track_rms_m",
        "cross_track_max_m",
        "depth_error_rms_m",
        "heading_error_rms_deg",
        "min_altitude_m",
        "max_depth_m",
        "distance_m",
    ] {
        assert!(s["metrics"][m].is_number(), "metrics.{m}");
    }
    for b in s["behaviours"].as_array().unwrap() {
        for k in ["name", "status", "start_s", "end_s"] {
            assert!(!b[k].is_null(), "behaviour lacks {k}: {b}");
        }
    }
}

#[test]
fn as5m062_flies_the_lawnmower_at_50_m_altitude_and_completes() {
    let (code, s, _dir) = fly("missions/as5m062.yaml");
    check_summary_shape(&s);
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(code, Some(0));
    // The terrain-following of (6): never closer than 45 m to the seabed once down.
    assert!(metric(&s, "min_altitude_m") > 45.0, "{}", s["metrics"]);
    // Five 1.6 km legs, the dive and the recovery legs: about 9.6 km flown.
    let d = metric(&s, "distance_m");
    assert!((9000.0..11000.0).contains(&d), "distance {d}");
    // Ends at the surface at the recovery waypoint.
    let end = &s["final_position_ned_m"];
    assert!(end[2].as_f64().unwrap() < 1.0, "not at the surface: {end}");
}

#[test]
fn alr4m130_profiles_between_500_and_1500_m_and_completes() {
    let (code, s, _dir) = fly("missions/alr4m130.yaml");
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(code, Some(0));
    let max_depth = metric(&s, "max_depth_m");
    assert!(
        (1450.0..=1560.0).contains(&max_depth),
        "max depth {max_depth}"
    );
    // The integral cross-track term keeps the profiling legs on their tracks.
    assert!(metric(&s, "cross_track_rms_m") < 10.0, "{}", s["metrics"]);
    // The surfacing between the transects fused a GPS fix with (5).
    assert!(kinds(&s).iter().any(|k| k == "nav_fix"));
}

#[test]
fn ah1m007_strafes_six_tracks_at_2_m_and_completes() {
    let (code, s, _dir) = fly("missions/ah1m007.yaml");
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(code, Some(0));
    assert!(metric(&s, "max_depth_m") < 2.5, "{}", s["metrics"]);
    assert!(metric(&s, "cross_track_rms_m") < 1.5, "{}", s["metrics"]);
}

#[test]
fn as5_plane_loss_completes_on_the_remaining_planes() {
    let (code, s, _dir) = fly("missions/faults/as5-plane-loss.yaml");
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(code, Some(0));
    assert!(
        kinds(&s).iter().any(|k| k == "health_tripped"),
        "the lost plane was not noticed"
    );
}

#[test]
fn alr_depth_sensor_fault_ends_in_an_emergency_at_the_surface() {
    let (code, s, _dir) = fly("missions/faults/alr-depth-sensor.yaml");
    assert_eq!(s["outcome"], "emergency", "{s}");
    assert_eq!(code, Some(1));
    let k = kinds(&s);
    assert!(k.iter().any(|k| k == "emergency_surfaced"), "{k:?}");
    assert!(
        s["final_position_ned_m"][2].as_f64().unwrap() <= 0.5,
        "{}",
        s["final_position_ned_m"]
    );
}

#[test]
fn ah1_thruster_loss_aborts() {
    let (code, s, _dir) = fly("missions/faults/ah1-thruster-loss.yaml");
    assert_eq!(s["outcome"], "aborted", "{s}");
    assert_eq!(code, Some(1));
}

#[test]
fn plugin_fault_is_contained_by_the_fallback_and_the_mission_completes() {
    let (code, s, _dir) = fly("missions/faults/plugin-fault.yaml");
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(code, Some(0));
    let ev = s["events"].as_array().unwrap();
    let fault = ev
        .iter()
        .find(|e| e["kind"] == "plugin_fault")
        .expect("a plugin_fault event");
    assert!(
        fault["detail"].as_str().unwrap().contains("fallback"),
        "{fault}"
    );
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let (_, a, _da) = fly("missions/ah1m007.yaml");
    let (_, b, _db) = fly("missions/ah1m007.yaml");
    assert_eq!(a["metrics"], b["metrics"]);
    assert_eq!(a["final_position_ned_m"], b["final_position_ned_m"]);
    assert_eq!(a["ticks"], b["ticks"]);
}

#[test]
fn a_mission_that_does_not_parse_is_exit_2_with_its_location() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.yaml");
    std::fs::write(
        &bad,
        "name: X\nvehicle: alr\norigin: {lat: 50, lon: 0}\ndefaults: {speed: fast}\ntree: {}\n",
    )
    .unwrap();
    let o = common::seahelm(&["run", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    assert!(err.contains("bad.yaml:"), "no location in: {err}");
}
