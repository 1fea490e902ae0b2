//! How a `seahelm run` ends and what it leaves behind: a signal ends it at a tick boundary as
//! `interrupted` with its summary; a full disk ends a simulated run as `failed` with its
//! summary; an `--out` folder serves one run at a time; a bad `--out` is refused before the
//! flight; and the same mission and seed give the same telemetry bytes with every record.
//! Judged on counts and outcomes, never on wall time.

mod common;

use serde_json::Value;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Stdio};

const TUTORIAL: &str = "missions/tutorial/three-legs.yaml";
/// A mission of hours: a run of it is still flying when the test signals it.
const LONG: &str = "missions/alr4m130.yaml";

fn summary(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

fn event_kinds(s: &Value) -> Vec<String> {
    s["events"]
        .as_array()
        .expect("events")
        .iter()
        .map(|e| e["kind"].as_str().unwrap_or("").to_string())
        .collect()
}

fn spawn_run(mission: &str, out: &Path) -> Child {
    common::seahelm_cmd(&[
        "run",
        common::root().join(mission).to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--telemetry-period",
        "0.1",
    ])
    .stderr(Stdio::piped())
    .spawn()
    .expect("start seahelm run")
}

/// Waits until `dir/telemetry.csv` holds more than `rows` lines (checked on the file).
fn wait_for_rows(child: &mut Child, dir: &Path, rows: usize) {
    loop {
        if let Some(status) = child.try_wait().expect("the child can be polled") {
            panic!("the run ended ({status}) before {rows} rows were written");
        }
        let n = std::fs::read_to_string(dir.join("telemetry.csv"))
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n > rows {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn same_seed_runs_give_identical_telemetry_with_every_record() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for dir in [&a, &b] {
        let out = spawn_run(TUTORIAL, dir.path()).wait_with_output().unwrap();
        assert!(out.status.success(), "{}", common::stderr(&out));
    }
    for file in ["telemetry.mcap", "telemetry.csv"] {
        let x = std::fs::read(a.path().join(file)).unwrap();
        let y = std::fs::read(b.path().join(file)).unwrap();
        assert!(!x.is_empty(), "{file} is empty");
        assert!(x == y, "{file} differs between two runs of the same seed");
    }
    let s = summary(a.path());
    let tel = &s["telemetry"];
    assert_eq!(tel["dropped"], 0, "{tel}");
    // At the control period every tick is recorded.
    assert_eq!(tel["records"], s["ticks"], "{tel}");
    let rows = std::fs::read_to_string(a.path().join("telemetry.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows as u64 - 1, s["ticks"].as_u64().unwrap());
    assert!(!event_kinds(&s).contains(&"telemetry_dropped".to_string()));
}

#[test]
fn sigint_and_sigterm_end_the_run_interrupted_with_its_summary() {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        let dir = tempfile::tempdir().unwrap();
        let mut child = spawn_run(LONG, dir.path());
        wait_for_rows(&mut child, dir.path(), 200);
        if sig == libc::SIGINT {
            // The folder is locked while the run writes there.
            let second = spawn_run(TUTORIAL, dir.path()).wait_with_output().unwrap();
            assert_eq!(second.status.code(), Some(2), "{}", common::stderr(&second));
            let msg = common::stderr(&second);
            assert!(
                msg.contains("another run is writing into this folder"),
                "{msg}"
            );
        }
        unsafe { libc::kill(child.id() as i32, sig) };
        let out = child.wait_with_output().unwrap();
        assert_eq!(
            out.status.signal(),
            None,
            "killed by the signal: {:?}",
            out.status
        );
        assert_eq!(out.status.code(), Some(1), "{}", common::stderr(&out));
        let s = summary(dir.path());
        assert_eq!(s["outcome"], "interrupted", "signal {sig}");
        assert_eq!(
            event_kinds(&s).last().map(String::as_str),
            Some("interrupted")
        );
        // Ended at a tick boundary: every tick flown is in both files.
        let ticks = s["ticks"].as_u64().unwrap();
        assert_eq!(s["telemetry"]["records"].as_u64(), Some(ticks));
        assert_eq!(s["telemetry"]["dropped"], 0);
        let rows = std::fs::read_to_string(dir.path().join("telemetry.csv"))
            .unwrap()
            .lines()
            .count();
        assert_eq!(rows as u64 - 1, ticks);
        let bytes = std::fs::read(dir.path().join("telemetry.mcap")).unwrap();
        let nav = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.expect("a finished MCAP"))
            .filter(|m| m.channel.topic == "/navigation")
            .count();
        assert_eq!(nav as u64, ticks);
    }
    // The lock went with the run: the folder takes a new one.
    let dir = tempfile::tempdir().unwrap();
    let first = spawn_run(TUTORIAL, dir.path()).wait_with_output().unwrap();
    assert!(first.status.success(), "{}", common::stderr(&first));
    let again = spawn_run(TUTORIAL, dir.path()).wait_with_output().unwrap();
    assert!(again.status.success(), "{}", common::stderr(&again));
}

#[test]
fn a_bad_out_is_exit_2_before_the_flight() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    // A regular file, and a folder on a read-only file system.
    for (out, says) in [
        (file.as_path(), "is not a folder"),
        (Path::new("/proc/seahelm-out"), "cannot create the folder"),
    ] {
        let o = spawn_run(TUTORIAL, out).wait_with_output().unwrap();
        let msg = common::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {msg}", out.display());
        assert!(msg.contains(says) && msg.contains("--out"), "{msg}");
        assert!(!msg.contains("simulated in"), "the flight started: {msg}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
}

#[test]
fn a_full_disk_ends_a_simulated_run_failed_with_its_summary() {
    let dir = tempfile::tempdir().unwrap();
    // /dev/full refuses every write with ENOSPC, as a full disk does.
    std::os::unix::fs::symlink("/dev/full", dir.path().join("telemetry.csv")).unwrap();
    let o = spawn_run(LONG, dir.path()).wait_with_output().unwrap();
    let msg = common::stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(msg.contains("ENOSPC"), "{msg}");
    let s = summary(dir.path());
    assert_eq!(s["outcome"], "failed");
    let error = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "telemetry_error")
        .expect("a telemetry_error event");
    let detail = error["detail"].as_str().unwrap();
    assert!(
        detail.contains("ENOSPC") && detail.contains("telemetry.csv"),
        "{detail}"
    );
    // The run stopped on the error, long before the mission's end.
    assert_eq!(s["telemetry"]["records"], 0);
    assert!(
        s["sim_time_s"].as_f64().unwrap() < 3600.0,
        "{}",
        s["sim_time_s"]
    );
}

/// Dead reckoning drifts: on ALR-DIVE-500 the estimate stays on the track while the vehicle
/// does not. The summary keeps the guidance's figure (of the estimate) and adds the true one,
/// checked here against the per-tick truth and the safe goal of an identical flight.
#[test]
fn true_and_estimated_errors_are_both_reported() {
    use seahelm::host::{Registry, SearchPath};
    use seahelm::mission::Mission;
    use seahelm::run::{RunOptions, Step};
    use seahelm::vehicle::Vehicle;

    let path = common::root().join("tests/scenarios/alr-dive-500.yaml");
    let mission = Mission::load(&path).unwrap_or_else(|e| panic!("{}", e.render()));
    let vehicle = Vehicle::load(mission.vehicle_path(&[]).unwrap()).unwrap();
    let exe = common::seahelm_bin();
    let registry = Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).unwrap();
    let fly = || seahelm::run::simulated(&mission, &vehicle, &registry, 1).unwrap();

    // The truth, tick by tick: distance from the safe goal's track line, by projection.
    let (mut xt, mut xt_n, mut d, mut d_n) = (0.0, 0u64, 0.0, 0u64);
    let mut flight = fly();
    while let Step::Flying(r) = flight.step(&mut |_| {}, &mut |_| {}) {
        let c = &r.chain;
        let (s, e) = (c.goal.start_ne_m, c.goal.destination_ne_m);
        let horizontal = c.setpoints.linear[0].active || c.setpoints.angular[2].active;
        if c.feedback.cross_track_m.is_some() && horizontal {
            let p = r.truth.position_ned_m;
            let (u, v) = ([e[0] - s[0], e[1] - s[1]], [p[0] - s[0], p[1] - s[1]]);
            let k = (u[0] * v[0] + u[1] * v[1]) / (u[0] * u[0] + u[1] * u[1]);
            let off = [v[0] - k * u[0], v[1] - k * u[1]];
            xt += off[0] * off[0] + off[1] * off[1];
            xt_n += 1;
        }
        if c.feedback.depth_error_m.is_some() {
            let e = c.goal.target_depth_m - r.truth.position_ned_m[2];
            d += e * e;
            d_n += 1;
        }
    }
    assert!(xt_n > 0 && d_n > 0);
    let (xt_true, d_true) = ((xt / xt_n as f64).sqrt(), (d / d_n as f64).sqrt());

    let m = seahelm::run::fly(&mission, &vehicle, fly(), &RunOptions::new(&path))
        .unwrap()
        .metrics;
    let got = m.cross_track_true_rms_m.expect("truth in simulation");
    assert!((got - xt_true).abs() < 1e-9, "{got} against {xt_true}");
    let got = m.depth_error_true_rms_m.expect("truth in simulation");
    assert!((got - d_true).abs() < 1e-9, "{got} against {d_true}");
    // The old field keeps its meaning: the guidance's error of the estimate.
    assert!((m.cross_track_rms_m - m.cross_track_estimated_rms_m).abs() < 1e-6);
    // The drift shows: the vehicle is further off the track than its estimate says.
    assert!(
        m.cross_track_true_rms_m.unwrap() > m.cross_track_estimated_rms_m + 1.0,
        "{m:?}"
    );
}

/// The summary says when the flight started (UTC, from the machine's clock) and whether its
/// mission time kept to a clock: `null` for a simulation flown as fast as it goes, the pace
/// of one flown with `--speed`.
#[test]
fn the_summary_gives_the_start_in_utc_and_the_clock_rate() {
    let unix_now = || {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_secs_f64()
    };
    let mission = common::root().join(TUTORIAL);
    for (speed, rate) in [
        (None, Value::Null),
        (Some("2000"), serde_json::json!(2000.0)),
    ] {
        let out = tempfile::tempdir().unwrap();
        let pace: Vec<&str> = speed.map_or(vec![], |s| vec!["--speed", s]);
        let before = unix_now();
        let o = common::run_mission(&mission, out.path(), &pace);
        let after = unix_now();
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        let s = summary(out.path());
        let started = s["started_utc"].as_str().expect("started_utc");
        assert!(started.ends_with('Z') && started.len() == 24, "{started}");
        let at = seahelm::utc::parse_rfc3339(started).expect("RFC 3339");
        // Milliseconds are floored.
        assert!(
            before - 0.001 <= at && at <= after,
            "{before} ≤ {at} ≤ {after}"
        );
        assert_eq!(s["clock_rate"], rate, "{speed:?}");
    }
}
