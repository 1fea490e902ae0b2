//! Actuator fault management end to end: `missions/faults/as5-plane-stuck.yaml`
//! flown by `seahelm run` through the real `.so` plugins, against the healthy AS5M062 and
//! against the same fault with the stuck plane's force compensation switched off in the
//! vehicle file (`fault_detection.compensate_stuck: false`).

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};

/// A finished run: its summary and its steady |cross-track| samples.
struct Run {
    code: Option<i32>,
    summary: Value,
    /// |cross-track error| (m) over the steady part of lawnmower legs 2–5.
    steady: Vec<f64>,
}

impl Run {
    fn max(&self) -> f64 {
        self.steady.iter().fold(0.0, |m, x| m.max(*x))
    }
    fn rms(&self) -> f64 {
        (self.steady.iter().map(|x| x * x).sum::<f64>() / self.steady.len() as f64).sqrt()
    }
}

/// Time into a leg after which its cross-track error counts as steady, s: the turn onto the
/// leg (a 200 m offset, flown in about 150 s) and its overshoot are over by then.
const SETTLE_S: f64 = 300.0;

/// Flies `mission` (with `vehicle` instead of the mission's own, when given) and keeps
/// |cross-track| from the telemetry (every 0.5 s) over the steady part of legs 2 to 5: the
/// legs flown entirely after the fault at 1800 s (during turn 1).
fn fly(mission: &str, vehicle: Option<&Path>) -> Run {
    let out = tempfile::tempdir().expect("temp dir");
    let path: PathBuf = common::root().join(mission);
    let mut args = vec![
        "run".to_string(),
        path.display().to_string(),
        "--out".into(),
        out.path().display().to_string(),
        "--telemetry-period".into(),
        "0.5".into(),
    ];
    if let Some(v) = vehicle {
        args.push("--vehicle".into());
        args.push(v.display().to_string());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = common::seahelm(&args);
    let text = std::fs::read_to_string(out.path().join("summary.json")).unwrap_or_else(|e| {
        panic!(
            "{mission}: no summary.json ({e}); stderr: {}",
            common::stderr(&o)
        )
    });
    let summary: Value = serde_json::from_str(&text).expect("summary.json is JSON");
    common::assert_no_timeouts(&summary, mission);
    let legs: Vec<(f64, f64)> = summary["behaviours"]
        .as_array()
        .expect("behaviours")
        .iter()
        .filter(|b| {
            let n = b["name"].as_str().unwrap_or("");
            ["/leg 2", "/leg 3", "/leg 4", "/leg 5"]
                .iter()
                .any(|l| n.ends_with(l))
        })
        .map(|b| (b["start_s"].as_f64().unwrap(), b["end_s"].as_f64().unwrap()))
        .collect();
    assert_eq!(
        legs.len(),
        4,
        "{mission}: legs 2–5 not all flown: {summary}"
    );
    let mut rd = csv::Reader::from_path(out.path().join("telemetry.csv")).expect("telemetry");
    let headers = rd.headers().expect("header").clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (t_col, xt_col) = (col("t"), col("guidance.cross_track_m"));
    let mut steady = Vec::new();
    for r in rd.records() {
        let r = r.expect("a telemetry row");
        let t: f64 = r[t_col].parse().unwrap_or(f64::NAN);
        let Ok(xt) = r[xt_col].parse::<f64>() else {
            continue;
        };
        if legs.iter().any(|(a, b)| t >= a + SETTLE_S && t < *b) {
            steady.push(xt.abs());
        }
    }
    assert!(steady.len() > 4000, "{mission}: {} samples", steady.len());
    Run {
        code: o.status.code(),
        summary,
        steady,
    }
}

/// Bounds on the steady |cross-track| of legs 2–5 (after SETTLE_S into each leg), from the
/// healthy AS5M062 run (seed 1) measured with this same function: max 0.54 m, RMS 0.15 m.
/// The bounds leave the healthy run twice its figures for seed and platform variation.
const STEADY_MAX_M: f64 = 1.1;
const STEADY_RMS_M: f64 = 0.3;

#[test]
fn as5_plane_stuck_at_10_deg_is_isolated_compensated_and_flies_like_the_healthy_run() {
    // The control vehicle: Autosub5 with the compensation off (detection and isolation on).
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml"))
        .expect("vehicles/autosub5.yaml");
    let off = text.replace("compensate_stuck: true", "compensate_stuck: false");
    assert_ne!(
        off, text,
        "vehicles/autosub5.yaml sets compensate_stuck: true"
    );
    let no_comp_vehicle = dir.path().join("autosub5-no-compensation.yaml");
    std::fs::write(&no_comp_vehicle, off).expect("write the control vehicle");

    // The three runs in parallel (each is a separate process).
    let (healthy, stuck, uncompensated) = std::thread::scope(|s| {
        let h = s.spawn(|| fly("missions/as5m062.yaml", None));
        let c = s.spawn(|| fly("missions/faults/as5-plane-stuck.yaml", None));
        let u = s.spawn(|| {
            fly(
                "missions/faults/as5-plane-stuck.yaml",
                Some(&no_comp_vehicle),
            )
        });
        (
            h.join().expect("healthy run"),
            c.join().expect("stuck run"),
            u.join().expect("uncompensated run"),
        )
    });
    let figures = format!(
        "steady |cross-track| max/RMS: healthy {:.2}/{:.2} m, stuck+compensated {:.2}/{:.2} m, \
         stuck uncompensated {:.2}/{:.2} m",
        healthy.max(),
        healthy.rms(),
        stuck.max(),
        stuck.rms(),
        uncompensated.max(),
        uncompensated.rms()
    );

    // It completes.
    assert_eq!(stuck.summary["outcome"], "completed", "{}", stuck.summary);
    assert_eq!(stuck.code, Some(0));

    // The FDI isolated the right plane, as stuck at +10° ± 1°, shortly after 1800 s.
    let faults = stuck.summary["actuator_faults"]
        .as_array()
        .expect("actuator_faults");
    assert_eq!(faults.len(), 1, "{faults:?}");
    let f = &faults[0];
    assert_eq!(f["effector"], "plane_a_minus45", "{f}");
    assert_eq!(f["index"], 2, "{f}");
    assert_eq!(f["classification"], "stuck", "{f}");
    assert_eq!(f["unit"], "deg", "{f}");
    assert_eq!(f["compensated"], true, "{f}");
    let value = f["value"].as_f64().expect("a stuck value");
    assert!((value - 10.0).abs() <= 1.0, "stuck at {value}°");
    let at = f["isolated_at_s"].as_f64().expect("isolated_at_s");
    assert!((1800.0..1805.0).contains(&at), "isolated at {at} s");
    let event = stuck.summary["events"]
        .as_array()
        .expect("events")
        .iter()
        .find(|e| e["kind"] == "actuator_fault")
        .expect("an actuator_fault event");
    let detail = event["detail"].as_str().unwrap_or("");
    assert!(
        detail.contains("plane_a_minus45") && detail.contains("stuck at +10."),
        "{event}"
    );

    // The healthy run meets the bounds it defines; the compensated stuck run meets them too.
    assert!(
        healthy.max() <= STEADY_MAX_M && healthy.rms() <= STEADY_RMS_M,
        "{figures}"
    );
    assert!(
        stuck.max() <= STEADY_MAX_M && stuck.rms() <= STEADY_RMS_M,
        "{figures}"
    );

    // Without the compensation the same fault is isolated too, but its force is an
    // unmodelled disturbance: the steady cross-track error is measurably worse.
    assert_eq!(
        uncompensated.summary["actuator_faults"][0]["compensated"],
        false
    );
    assert!(
        uncompensated.max() > 2.0 * stuck.max() && uncompensated.max() > STEADY_MAX_M,
        "{figures}"
    );
    assert!(uncompensated.rms() > 2.0 * stuck.rms(), "{figures}");
}

/// The summary of `seahelm run MISSION [--vehicle V]`.
fn summary_of(mission: &str, vehicle: Option<&Path>) -> Value {
    let out = tempfile::tempdir().expect("temp dir");
    let path = common::root().join(mission);
    let (p, o) = (path.display().to_string(), out.path().display().to_string());
    let mut args = vec!["run", p.as_str(), "--out", o.as_str()];
    let v = vehicle.map(|v| v.display().to_string());
    if let Some(v) = &v {
        args.extend(["--vehicle", v.as_str()]);
    }
    let run = common::seahelm(&args);
    let text = std::fs::read_to_string(out.path().join("summary.json"))
        .unwrap_or_else(|e| panic!("{mission}: no summary ({e}): {}", common::stderr(&run)));
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// (effector, classification, isolated_at_s, found_by) of each isolated actuator.
fn isolations(summary: &Value) -> Vec<(String, String, f64, String)> {
    summary["actuator_faults"]
        .as_array()
        .expect("actuator_faults")
        .iter()
        .map(|f| {
            (
                f["effector"].as_str().unwrap_or("").to_string(),
                f["classification"].as_str().unwrap_or("").to_string(),
                f["isolated_at_s"].as_f64().unwrap_or(f64::NAN),
                f["found_by"].as_str().unwrap_or("").to_string(),
            )
        })
        .collect()
}

#[test]
fn two_planes_dead_at_neutral_are_known_from_their_health_reports_within_ten_seconds() {
    // Both lower planes die at 600 s on a straight leg, at about neutral. Their drivers
    // report them 1 s later (vehicles/autosub5.yaml, `sensors.actuator_health`); the
    // allocation drops them on that tick and the mission completes.
    let mission = "missions/faults/as5-two-planes-dead.yaml";
    let reported = summary_of(mission, None);
    assert_eq!(reported["outcome"], "completed", "{reported}");
    let found = isolations(&reported);
    assert_eq!(found.len(), 2, "{found:?}");
    for (want, (name, class, at, by)) in ["plane_a_45", "plane_a_135"].iter().zip(&found) {
        assert_eq!(name, want, "{found:?}");
        assert_eq!(class, "dead", "{found:?}");
        assert_eq!(by, "health_report", "{found:?}");
        assert!((600.0..=610.0).contains(at), "{name} isolated at {at} s");
    }

    // The same vehicle without health monitors: only the residual can find them, and it
    // needs them commanded away from neutral, which the first turn does, long after.
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml"))
        .expect("vehicles/autosub5.yaml");
    let start = text
        .find("  actuator_health:")
        .expect("autosub5 has health monitors");
    let end = start
        + text[start..]
            .find("\nnavigation:")
            .expect("navigation follows");
    let silent = format!("{}{}", &text[..start], &text[end + 1..]);
    let vehicle = dir.path().join("autosub5-no-monitors.yaml");
    std::fs::write(&vehicle, silent).expect("write the vehicle");
    let unreported = summary_of(mission, Some(&vehicle));
    let found = isolations(&unreported);
    assert_eq!(found.len(), 2, "{found:?}");
    for (name, _, at, by) in &found {
        assert_eq!(by, "residual", "{found:?}");
        assert!(*at > 900.0, "{name} isolated at {at} s without a report");
    }
}
