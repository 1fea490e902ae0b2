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
    common::assert_no_timeouts(&summary, mission);
    (o.status.code(), summary, out)
}

/// The telemetry of a run flown by [`fly`].
fn table(dir: &tempfile::TempDir) -> common::Table {
    common::Table::read(&dir.path().join("telemetry.csv"))
}

/// Rows of `t` flown by a behaviour whose name ends with one of `names`, from `settle_s`
/// after that behaviour's first row on.
fn rows_of(t: &common::Table, names: &[&str], settle_s: f64) -> Vec<usize> {
    let time = t.col("t");
    let mut start: Option<(&str, f64)> = None;
    let mut rows = Vec::new();
    for (i, b) in t.behaviour.iter().enumerate() {
        if !names.iter().any(|n| b.ends_with(n)) {
            continue;
        }
        let t0 = match start {
            Some((name, t0)) if name == b.as_str() => t0,
            _ => {
                start = Some((b.as_str(), time[i]));
                time[i]
            }
        };
        if time[i] >= t0 + settle_s {
            rows.push(i);
        }
    }
    rows
}

/// What ALR4M130's telemetry shows of the truth, m.
struct AlrTruth {
    /// Largest |estimate − truth| horizontally over transect 1, and just before the first
    /// GPS fix was fused.
    drift_transect_1: f64,
    before_fix: f64,
    /// |estimate − truth| once the last fix of the surfacing was fused.
    after_fix: f64,
    /// Largest |estimate − truth| over transect 2.
    drift_transect_2: f64,
    /// |estimate − truth| on the last record, after the final surfacing's fixes.
    at_end: f64,
    /// Largest true |cross-track| over transect 1.
    true_cross_track_1: f64,
    /// Largest |estimated − true depth| over the whole mission.
    depth_estimate: f64,
}

/// ALR4M130 with the committed vehicle file, flown once and shared by the tests that judge it.
fn alr4m130() -> (&'static Value, &'static AlrTruth) {
    static RUN: OnceLock<(Option<i32>, Value, AlrTruth)> = OnceLock::new();
    let (code, s, truth) = RUN.get_or_init(|| {
        let (code, s, dir) = fly("missions/alr4m130.yaml");
        let t = table(&dir);
        let transect_2_start = s["behaviours"]
            .as_array()
            .expect("behaviours")
            .iter()
            .find(|b| b["name"].as_str().unwrap().ends_with("/transect 2 (north)"))
            .and_then(|b| b["start_s"].as_f64())
            .expect("transect 2 ran");
        // the fixes of the surfacing between the transects
        let fixes: Vec<f64> = s["events"]
            .as_array()
            .expect("events")
            .iter()
            .filter(|e| e["kind"] == "nav_fix")
            .map(|e| e["t"].as_f64().expect("t"))
            .filter(|t| *t <= transect_2_start)
            .collect();
        let (first, last) = (
            fixes.iter().cloned().fold(f64::INFINITY, f64::min),
            fixes.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        );
        let time = t.col("t");
        let err = t.position_error();
        let at_or_after = |at: f64| {
            time.iter()
                .position(|x| *x >= at)
                .unwrap_or_else(|| panic!("no record at {at} s"))
        };
        let before = at_or_after(first) - 1;
        let transect_1 = rows_of(&t, &["/transect 1 (north-east)"], 0.0);
        let transect_2 = rows_of(&t, &["/transect 2 (north)"], 0.0);
        let depth_estimate: Vec<f64> = t
            .col("navigation.depth_m")
            .iter()
            .zip(t.col("truth.depth_m"))
            .map(|(n, z)| n - z)
            .collect();
        let truth = AlrTruth {
            drift_transect_1: common::largest_abs(&err, transect_1.iter().copied()),
            before_fix: err[before],
            after_fix: err[at_or_after(last)],
            drift_transect_2: common::largest_abs(&err, transect_2.iter().copied()),
            at_end: *err.last().expect("records"),
            true_cross_track_1: common::largest_abs(&t.true_cross_track(), transect_1),
            depth_estimate: common::largest_abs(&depth_estimate, 0..time.len()),
        };
        (code, s, truth)
    });
    assert_eq!(*code, Some(0), "{s}");
    (s, truth)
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
    let (code, s, dir) = fly("missions/as5m062.yaml");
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
    // The survey legs on the simulator's truth, 300 s into each (past the turn onto it).
    // Measured (1 s records): true depth ≤ 0.42 m from the demand of (6); true |cross-track| ≤ 3.24 m
    // while the estimate's is ≤ 0.54 m: the INS position drifts (0.02 m/√s random walk)
    // and the estimate ends up ≤ 4.92 m from the truth by leg 5, about 2.2 h in.
    let t = table(&dir);
    let legs = rows_of(
        &t,
        &["/leg 1", "/leg 2", "/leg 3", "/leg 4", "/leg 5"],
        300.0,
    );
    assert!(legs.len() > 5000, "{} survey records", legs.len());
    let depth = common::largest_abs(&t.true_depth_error(), legs.iter().copied());
    let xt = common::largest_abs(&t.true_cross_track(), legs.iter().copied());
    let nav = common::largest_abs(&t.position_error(), legs.iter().copied());
    assert!(depth <= 1.0, "true depth {depth:.2} m off the demand");
    assert!(xt <= 5.0, "true |cross-track| {xt:.2} m");
    assert!(nav <= 8.0, "estimate {nav:.2} m from the truth");
}

#[test]
fn alr4m130_profiles_between_500_and_1500_m_and_completes() {
    let (s, _) = alr4m130();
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
    // estimate (the surface and the `GPS fix` behaviour wait until it has converged onto the
    // fixes) up to 528 m off the new track, and the RMS measures 43.3 m.
    assert!(metric(&s, "cross_track_rms_m") < 50.0, "{}", s["metrics"]);
    // The surfacing between the transects fused a GPS fix with (5).
    assert!(kinds(&s).iter().any(|k| k == "nav_fix"));
}

#[test]
fn alr4m130_dead_reckoning_drift_and_the_gps_fix_on_the_truth() {
    let (_, truth) = alr4m130();
    let figures = format!(
        "estimate − truth: ≤ {:.0} m over transect 1, {:.0} m before the fix, {:.1} m after it, \
         ≤ {:.0} m over transect 2, {:.1} m at the end; true |cross-track| ≤ {:.1} m on \
         transect 1; depth estimate ≤ {:.2} m off",
        truth.drift_transect_1,
        truth.before_fix,
        truth.after_fix,
        truth.drift_transect_2,
        truth.at_end,
        truth.true_cross_track_1,
        truth.depth_estimate
    );
    // Depth is measured throughout (the pressure sensor): measured ≤ 0.30 m off the
    // truth on the 1 s records.
    assert!(truth.depth_estimate <= 1.0, "{figures}");
    // The horizontal position is dead-reckoned on the propeller model (no DVL lock at
    // 500–1500 m over a 3000 m seabed). Measured: the estimate drifts ≤ 870 m from the truth
    // over transect 1's 14.2 km, and the vehicle is ≤ 84.4 m off the track (while the
    // estimate says ≤ 3.3 m).
    assert!(
        (500.0..=1100.0).contains(&truth.drift_transect_1),
        "{figures}"
    );
    assert!(truth.true_cross_track_1 <= 120.0, "{figures}");
    // The fix: the first 1 Hz GPS fix after the transect is fused with the weight of the grown
    // dead-reckoning uncertainty (σ_dr ≈ 0.1 m/s × 1.8 h against the GPS's 2.5 m, 1σ per
    // axis: α ≈ 4e-6 in (5)), so the estimate takes it; the surface and the "GPS fix"
    // behaviour complete on the next fix, landing within 5 m. Measured: 870 m before, 2.6 m
    // after (the GPS noise; with α fixed at 0.9 it took 60 fixes to come within 8 m).
    assert!(truth.after_fix <= 7.5, "{figures}");
    // Transect 2 starts from that residual and drifts again: measured ≤ 1040 m.
    assert!(truth.drift_transect_2 <= 1300.0, "{figures}");
    // The mission ends on a `surface`, which stays up for a fix: measured 3.8 m off the truth
    // (969 m when it completed on the depth, before any fix had arrived). 7.5 m is 3σ of
    // the GPS per axis; the fused estimate's own σ is at most that of one fix.
    assert!(truth.at_end <= 7.5, "{figures}");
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
    let m = common::with_vehicle(&mission_text, &vehicle);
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
    let (s, _) = alr4m130();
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
    let (code, s, dir) = fly("missions/ah1m007.yaml");
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(code, Some(0));
    assert!(metric(&s, "max_depth_m") < 2.5, "{}", s["metrics"]);
    assert!(metric(&s, "cross_track_rms_m") < 1.5, "{}", s["metrics"]);
    // The six legs on the simulator's truth, whole legs (turns included). Measured (1 s records): true
    // depth ≤ 0.22 m from 2 m (the start of leg 1, just after the dive), true |cross-track|
    // ≤ 1.70 m (the turn onto leg 2), the INS estimate ≤ 0.44 m from the truth.
    let t = table(&dir);
    let legs = rows_of(
        &t,
        &[
            "/leg 1",
            "/leg 2",
            "/leg 3",
            "/leg 4 (reciprocal of 3)",
            "/leg 5 (reciprocal of 2)",
            "/leg 6",
        ],
        0.0,
    );
    assert!(legs.len() > 450, "{} leg records", legs.len());
    let depth = common::largest_abs(&t.true_depth_error(), legs.iter().copied());
    let xt = common::largest_abs(&t.true_cross_track(), legs.iter().copied());
    let nav = common::largest_abs(&t.position_error(), legs.iter().copied());
    assert!(depth <= 0.5, "true depth {depth:.2} m off the demand");
    assert!(xt <= 2.5, "true |cross-track| {xt:.2} m");
    assert!(nav <= 1.0, "estimate {nav:.2} m from the truth");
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
fn a_behaviour_that_times_out_still_lets_the_mission_complete_and_only_its_event_shows_it() {
    // AH1M007 with its dive given 1 s instead of 2 min: the dive's timeout counts as success
    // (the default `on_timeout`), the tracks that follow start from the surface and the
    // mission completes with exit 0; only the event tells that the dive never reached 2 m.
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(common::root().join("missions/ah1m007.yaml")).unwrap();
    let short = text
        .replace(
            "{name: dive to 2 m, depth: 2 m, timeout: 2 min}",
            "{name: dive to 2 m, depth: 2 m, timeout: 1 s}",
        )
        .replace(
            "vehicle: ah1\n",
            &format!(
                "vehicle: {}\n",
                common::root().join("vehicles/ah1.yaml").display()
            ),
        );
    assert_eq!(
        short.matches("timeout: 1 s").count(),
        1,
        "missions/ah1m007.yaml changed shape; update this test"
    );
    assert!(
        short.contains("vehicles/ah1.yaml"),
        "the vehicle line moved"
    );
    let path = dir.path().join("ah1m007-short-dive.yaml");
    std::fs::write(&path, short).unwrap();
    let out = dir.path().join("run");
    let o = common::seahelm(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(o.status.code(), Some(0));
    let found = common::timeouts(s["events"].as_array().unwrap().iter().map(|e| {
        (
            e["kind"].as_str().unwrap_or(""),
            e["detail"].as_str().unwrap_or(""),
        )
    }));
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("behaviour_timeout: ") && found[0].contains("/dive to 2 m"),
        "{found:?}"
    );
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
