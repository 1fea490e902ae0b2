//! Scenario tests: every mission in `missions/` flown by `seahelm run` in the simulator,
//! through the real `.so` plugins, ending with the outcome it promises.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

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

/// ALR4M130 with the committed vehicle file, flown once and shared by the tests that judge it.
fn alr4m130() -> &'static Value {
    static RUN: OnceLock<(Option<i32>, Value)> = OnceLock::new();
    let (code, s) = RUN.get_or_init(|| {
        let (code, s, _dir) = fly("missions/alr4m130.yaml");
        (code, s)
    });
    assert_eq!(*code, Some(0), "{s}");
    s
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
    let s = alr4m130();
    assert_eq!(s["outcome"], "completed", "{s}");
    let s = s.clone();
    let max_depth = metric(&s, "max_depth_m");
    assert!(
        (1450.0..=1560.0).contains(&max_depth),
        "max depth {max_depth}"
    );
    // The integral cross-track term keeps the profiling legs on their tracks (< 0.7 m on
    // transect 1). The RMS is dominated by the return to transect 2 after the GPS fix: with
    // the pitch held at ±30° by the anti-windup the model-based dead reckoning drifts 852 m over
    // transect 1 (369 m with the paper's clamp, which holds only ≈ 20–24°), the fix moves the
    // estimate up to 462 m off the new track, and the RMS measures 35.0 m (1.6 m before).
    assert!(metric(&s, "cross_track_rms_m") < 40.0, "{}", s["metrics"]);
    // The surfacing between the transects fused a GPS fix with (5).
    assert!(kinds(&s).iter().any(|k| k == "nav_fix"));
}

/// The orientation regulator of the committed ALR file, as one line of it: PI on pitch with
/// conditional integration against the sternplane authority (docs/GNC.md, "Anti-windup").
const ALR_ANTI_WINDUP: &str = "integral_limit_rad_s: [0.0, 34.2, 0.0], output_limit_nm: [0.0, 328.5, 109.5], anti_windup: conditional";
/// The paper's default in its place (Sec. 4.4): the element-wise clamp of ∫θ̃ only, with
/// the clamp this project's ALR file had before anti-windup (0.3 rad·s).
const ALR_PAPER_CLAMP: &str = "integral_limit_rad_s: [0.0, 0.3, 0.0], anti_windup: clamp";

/// `mission` flown with the ALR file whose orientation regulator line has `from` replaced by
/// `to`.
fn fly_alr_variant(mission: &str, from: &str, to: &str) -> (Option<i32>, Value, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("temp dir");
    let vehicle_text = std::fs::read_to_string(common::root().join("vehicles/alr.yaml")).unwrap();
    let variant = vehicle_text.replace(from, to);
    assert_ne!(
        variant, vehicle_text,
        "vehicles/alr.yaml changed shape; update this test"
    );
    let vehicle = dir.path().join("alr-variant.yaml");
    std::fs::write(&vehicle, variant).unwrap();
    let mission_text = std::fs::read_to_string(common::root().join(mission)).unwrap();
    let m = mission_text.replace(
        "vehicle: alr\n",
        &format!("vehicle: {}\n", vehicle.display()),
    );
    assert_ne!(m, mission_text, "{mission} does not fly `vehicle: alr`");
    let path = dir.path().join(Path::new(mission).file_name().unwrap());
    std::fs::write(&path, m).unwrap();
    let (code, s, _out) = fly(path.to_str().unwrap());
    (code, s, dir)
}

/// Steady pitch error, as `seahelm::run::metrics` defines it (θ_d held within
/// ±`STEADY_PITCH_BAND_DEG` for `STEADY_PITCH_SETTLE_S`, ascents and descents apart).
fn steady_pitch(s: &Value) -> (f64, f64, f64) {
    (
        metric(s, "steady_pitch_error_ascent_deg"),
        metric(s, "steady_pitch_error_descent_deg"),
        metric(s, "steady_pitch_error_worst_window_deg"),
    )
}

#[test]
fn alr4m130_anti_windup_holds_the_steady_pitch_error_under_half_a_degree_both_ways() {
    // Paper Sec. 5.2 reports an asymmetric error here; the anti-windup removes it. Measured
    // with the committed file: +0.05° ascending, −0.02° descending (worst window 0.12°, a
    // climb to the surface, where the planes lose authority near the free surface).
    let s = alr4m130();
    let (asc, desc, worst) = steady_pitch(s);
    assert!(asc.abs() < 0.5, "ascending steady pitch error {asc:.3}°");
    assert!(desc.abs() < 0.5, "descending steady pitch error {desc:.3}°");
    assert!(worst < 0.5, "one steady window averages {worst:.3}°");
}

#[test]
fn alr4m130_with_the_paper_clamp_shows_the_asymmetric_pitch_error_of_sec_5_2() {
    let (code, s, _dir) =
        fly_alr_variant("missions/alr4m130.yaml", ALR_ANTI_WINDUP, ALR_PAPER_CLAMP);
    assert_eq!(code, Some(0), "{s}");
    assert_eq!(s["outcome"], "completed", "{s}");
    let (asc, desc, _) = steady_pitch(&s);
    // Measured: +6.58° ascending, −10.13° descending. The integral clamp (0.3 rad·s ×
    // 9.6 = 2.9 N·m) leaves a P-only loop, whose offset is the moment it must supply over
    // its stiffness: the nose-up moment lowers it on the climbs and raises it on the dives.
    assert!(
        asc > 0.5 && desc < -0.5,
        "no steady error: {asc:.2}°, {desc:.2}°"
    );
    assert!(
        -desc - asc > 2.0,
        "not asymmetric: ascending {asc:.2}°, descending {desc:.2}°"
    );
    let max_depth = metric(&s, "max_depth_m");
    assert!(
        (1450.0..=1560.0).contains(&max_depth),
        "max depth {max_depth}"
    );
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
