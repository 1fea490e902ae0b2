//! Flights over the vehicle link, as two real processes on 127.0.0.1 (docs/LINK.md): the
//! executive (`seahelm run --connect`) and the built-in simulator as a vehicle
//! (`seahelm sim --listen`). Zenoh's scouting is off in both, and every endpoint is loopback.

use std::io::{BufRead, BufReader, Read};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn seahelm() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_seahelm"));
    c.current_dir(root());
    c
}

/// A loopback endpoint on a port free a moment ago.
fn endpoint() -> String {
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    format!("tcp/127.0.0.1:{}", l.local_addr().unwrap().port())
}

/// `seahelm sim` on `ep` (`""`: the vehicle file's endpoint) with `extra` arguments; stderr
/// is captured.
fn sim(mission: &str, ep: &str, extra: &[&str]) -> Child {
    seahelm()
        .args(["sim", mission, "--listen"])
        .args((!ep.is_empty()).then_some(ep))
        .args(extra)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap()
}

/// Waits for `child`, killing it after `limit` (a hung side must not hang the suite).
fn finish(mut child: Child, limit: Duration) -> (ExitStatus, String) {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                e.read_to_string(&mut err).unwrap();
            }
            return (status, err);
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            let _ = child.wait();
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            panic!("process still running after {limit:?}; it said:\n{err}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs `seahelm -q ARGS --out DIR` against `vehicle` and waits for both; the run must
/// succeed. Returns what the vehicle said on stderr.
fn fly_against(vehicle: Child, args: &[&str], dir: &Path) -> String {
    let run = seahelm()
        .arg("-q")
        .args(args)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap();
    let (_, sim_err) = finish(vehicle, Duration::from_secs(30));
    assert!(
        run.status.success(),
        "{}\nsim:\n{sim_err}",
        String::from_utf8_lossy(&run.stderr)
    );
    sim_err
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The summary without what depends on the wall clock or the transport.
fn comparable(mut s: serde_json::Value) -> serde_json::Value {
    let o = s.as_object_mut().unwrap();
    o.remove("wall_time_s");
    o.remove("started_utc");
    o.remove("link");
    s
}

const TUTORIAL: &str = "missions/tutorial/three-legs.yaml";

#[test]
fn the_tutorial_in_lockstep_over_the_link_is_the_in_process_flight_bit_for_bit() {
    let out = tempfile::tempdir().unwrap();
    let ep = endpoint();
    let vehicle = sim(TUTORIAL, &ep, &["--lockstep", "--seed", "3"]);
    let linked = out.path().join("linked");
    let run = seahelm()
        .args([
            "-q",
            "run",
            TUTORIAL,
            "--connect",
            &ep,
            "--lockstep",
            "--seed",
            "3",
            "--out",
        ])
        .arg(&linked)
        .output()
        .unwrap();
    let (sim_status, sim_err) = finish(vehicle, Duration::from_secs(90));
    assert!(
        run.status.success(),
        "run over the link: {:?}: {}\nsim said:\n{sim_err}",
        run.status,
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(sim_status.success(), "{sim_err}");
    assert!(
        sim_err.contains("the executive left the link"),
        "the sim notices the executive's end:\n{sim_err}"
    );

    let local = out.path().join("local");
    let st = seahelm()
        .args(["-q", "run", TUTORIAL, "--seed", "3", "--out"])
        .arg(&local)
        .status()
        .unwrap();
    assert!(st.success());
    let csv = |d: &Path| std::fs::read(d.join("telemetry.csv")).unwrap();
    let (a, b) = (csv(&linked), csv(&local));
    assert!(a.len() > 10_000, "a real telemetry file");
    assert!(
        a == b,
        "telemetry.csv differs between the link and in-process"
    );
    let s = summary(&linked);
    assert_eq!(s["outcome"], "completed");
    assert_eq!(s["link"]["clock"], "lockstep");
    assert_eq!(s["link"]["dropped"], serde_json::json!({}));
    assert!(s["link"]["received"].as_u64().unwrap() > 10_000);
    let rt = &s["link"]["round_trip"];
    assert!(rt["p50_ms"].as_f64().unwrap() > 0.0, "{rt}");
    assert!(rt["p50_ms"].as_f64() <= rt["p99_ms"].as_f64(), "{rt}");
    assert_eq!(comparable(s), comparable(summary(&local)));
}

/// A mission of about 25 s at the surface, for real-time flights.
fn short_mission(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join(TUTORIAL)).unwrap();
    let head = &text[..text.find("tree:").unwrap()];
    let m = format!(
        "{head}tree:\n  sequence:\n    name: short\n    children:\n      - track:\n          name: hop\n          from: {{north: 0 m, east: 0 m}}\n          to: {{north: 25 m, east: 0 m}}\n          depth: 2 m\n          min_altitude: 0 m\nsimulation:\n  seabed:\n    flat: {{depth: 80 m}}\n  max_time: 10 min\n"
    );
    let p = dir.join("short.yaml");
    std::fs::write(&p, m).unwrap();
    p
}

#[test]
fn a_short_real_time_flight_completes_with_its_latency_figures() {
    let out = tempfile::tempdir().unwrap();
    let mission = short_mission(out.path());
    let m = mission.to_str().unwrap();
    let ep = endpoint();
    let vehicle_file = root().join("vehicles/autosub5.yaml");
    let v = vehicle_file.to_str().unwrap();
    let vehicle = sim(m, &ep, &["--vehicle", v]);
    let dir = out.path().join("rt");
    fly_against(vehicle, &["run", m, "--vehicle", v, "--connect", &ep], &dir);
    let s = summary(&dir);
    assert_eq!(s["outcome"], "completed");
    let t = &s["link"]["timing"];
    assert_eq!(s["link"]["clock"], "real_time");
    let ticks = t["ticks"].as_u64().unwrap();
    assert_eq!(ticks, s["ticks"].as_u64().unwrap() + 1, "{t}");
    for d in ["latency", "lateness"] {
        let (p50, p99, max) = (
            t[d]["p50_ms"].as_f64().unwrap(),
            t[d]["p99_ms"].as_f64().unwrap(),
            t[d]["max_ms"].as_f64().unwrap(),
        );
        assert!(0.0 <= p50 && p50 <= p99 && p99 <= max, "{d}: {t}");
    }
    assert!(t["overruns"].as_u64().is_some());
}

/// Flies `mission` in real time or in lockstep against a vehicle that is killed after
/// `kill_after`; returns the executive's exit status, its stderr and the summary.
fn flight_losing_its_vehicle(
    lockstep: bool,
    kill_after: Duration,
    extra: &[&str],
) -> (ExitStatus, String, serde_json::Value) {
    let out = tempfile::tempdir().unwrap();
    let ep = endpoint();
    let clock: &[&str] = if lockstep { &["--lockstep"] } else { &[] };
    let mut vehicle = sim(TUTORIAL, &ep, clock);
    let dir = out.path().join("lost");
    let run = seahelm()
        .args(["-q", "run", TUTORIAL, "--connect", &ep])
        .args(clock)
        .args(extra)
        .arg("--out")
        .arg(&dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Let the flight get going, then kill the vehicle: in lockstep once 100 s of mission have
    // been recorded (a lockstep tutorial is over in about a second and a half), in real time
    // after `kill_after`.
    if lockstep {
        let csv = dir.join("telemetry.csv");
        let deadline = Instant::now() + Duration::from_secs(60);
        while std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count()) < 100 {
            assert!(
                Instant::now() < deadline,
                "the lockstep flight did not get going"
            );
            std::thread::sleep(Duration::from_millis(2));
        }
    } else {
        std::thread::sleep(kill_after);
    }
    vehicle.kill().unwrap();
    let _ = vehicle.wait();
    let (status, err) = finish(run, Duration::from_secs(30));
    (status, err, summary(&dir))
}

fn event<'a>(s: &'a serde_json::Value, kind: &str) -> &'a serde_json::Value {
    let events = s["events"].as_array().unwrap();
    events
        .iter()
        .find(|e| e["kind"] == kind)
        .unwrap_or_else(|| panic!("no {kind} event: {events:?}"))
}

#[test]
fn a_vehicle_lost_mid_flight_in_lockstep_ends_the_flight_with_a_summary() {
    let (status, err, s) =
        flight_losing_its_vehicle(true, Duration::ZERO, &["--link-timeout", "1"]);
    assert_eq!(status.code(), Some(1), "{err}");
    assert_eq!(s["outcome"], "failed");
    let lost = event(&s, "vehicle_io");
    assert!(lost["detail"].as_str().unwrap().contains("lost"), "{lost}");
}

#[test]
fn a_vehicle_lost_in_real_time_trips_the_link_check_then_the_flight_ends_with_a_summary() {
    // The tutorial declares no link check: the default one (1 s, emergency) acts, and the
    // flight ends when the vehicle has been silent for the link timeout.
    let (status, err, s) =
        flight_losing_its_vehicle(false, Duration::from_secs(3), &["--link-timeout", "2.5"]);
    assert_eq!(status.code(), Some(1), "{err}");
    assert_eq!(s["outcome"], "emergency", "{s}");
    let tripped = event(&s, "health_tripped");
    assert!(
        tripped["detail"]
            .as_str()
            .unwrap()
            .contains("link (default)"),
        "{tripped}"
    );
    let lost = event(&s, "vehicle_io");
    assert!(
        tripped["t"].as_f64().unwrap() < lost["t"].as_f64().unwrap(),
        "the check acts before the flight ends: {tripped} then {lost}"
    );
    assert!(
        lost["detail"]
            .as_str()
            .unwrap()
            .contains("nothing from the vehicle"),
        "{lost}"
    );
}

#[test]
fn a_link_check_that_cannot_trip_before_the_link_timeout_is_refused() {
    let out = seahelm()
        .args([
            "-q",
            "run",
            TUTORIAL,
            "--connect",
            &endpoint(),
            "--link-timeout",
            "1",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--link-timeout") && err.contains("silent_after"),
        "{err}"
    );
}

#[test]
fn the_vehicle_zeroes_its_actuators_when_the_executive_is_killed() {
    let out = tempfile::tempdir().unwrap();
    let ep = endpoint();
    let mut vehicle = sim(TUTORIAL, &ep, &["--command-timeout", "0.5"]);
    let mut run = seahelm()
        .args(["-q", "run", TUTORIAL, "--connect", &ep, "--out"])
        .arg(out.path().join("killed"))
        .spawn()
        .unwrap();
    // Read the sim's lines as they come: it says when it is listening.
    let err = vehicle.stderr.take().unwrap();
    let lines = std::thread::spawn(move || {
        BufReader::new(err)
            .lines()
            .map_while(Result::ok)
            .collect::<Vec<_>>()
    });
    std::thread::sleep(Duration::from_secs(3));
    run.kill().unwrap();
    let _ = run.wait();
    let (status, _) = finish(vehicle, Duration::from_secs(30));
    let said = lines.join().unwrap().join("\n");
    assert!(status.success(), "{said}");
    assert!(said.contains("actuators zeroed"), "{said}");
}

#[test]
fn a_link_that_cannot_start_is_bad_input() {
    // Nobody listening: no vehicle within the start-up time.
    let ep = endpoint();
    let out = seahelm()
        .args([
            "-q",
            "run",
            TUTORIAL,
            "--connect",
            &ep,
            "--startup-timeout",
            "1",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no vehicle") && err.contains(&ep), "{err}");
    // Not an endpoint.
    let out = seahelm()
        .args(["-q", "run", TUTORIAL, "--connect", "127.0.0.1:7447"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("tcp/HOST:PORT"));
    // A port already taken.
    let taken = TcpListener::bind("127.0.0.1:0").unwrap();
    let ep = format!("tcp/127.0.0.1:{}", taken.local_addr().unwrap().port());
    let (status, err) = finish(sim(TUTORIAL, &ep, &[]), Duration::from_secs(30));
    assert_eq!(status.code(), Some(2), "{err}");
    assert!(err.contains("cannot start"), "{err}");
    // A vehicle that answers but not as the mission's vehicle: the pre-dive check waits for a
    // valid reading on every topic the mission relies on, and names those that had none.
    let ep = endpoint();
    let ah1 = root().join("vehicles/ah1.yaml");
    let other = sim(TUTORIAL, &ep, &["--vehicle", ah1.to_str().unwrap()]);
    let out = seahelm()
        .args([
            "-q",
            "run",
            TUTORIAL,
            "--connect",
            &ep,
            "--startup-timeout",
            "3",
        ])
        .output()
        .unwrap();
    let _ = finish(other, Duration::from_secs(30));
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("pre-dive check") && err.contains("/seahelm/effectors/state"),
        "{err}"
    );
    // No executive.
    let ep = endpoint();
    let (status, err) = finish(
        sim(TUTORIAL, &ep, &["--startup-timeout", "1"]),
        Duration::from_secs(30),
    );
    assert_eq!(status.code(), Some(2), "{err}");
    assert!(err.contains("no executive"), "{err}");
}

#[test]
fn the_vehicle_files_link_section_names_the_endpoint_domain_and_prefix() {
    let out = tempfile::tempdir().unwrap();
    let mission = short_mission(out.path());
    let m = mission.to_str().unwrap();
    let ep = endpoint();
    let alr = std::fs::read_to_string(root().join("vehicles/alr.yaml")).unwrap();
    let vehicle_file = out.path().join("alr.yaml");
    std::fs::write(
        &vehicle_file,
        format!("{alr}link:\n  endpoint: {ep}\n  domain: 7\n  prefix: /alr_7\n"),
    )
    .unwrap();
    let v = vehicle_file.to_str().unwrap();
    // Neither side names the endpoint: both take the vehicle file's.
    let vehicle = sim(m, "", &["--vehicle", v, "--lockstep"]);
    let dir = out.path().join("named");
    let sim_err = fly_against(
        vehicle,
        &["run", m, "--vehicle", v, "--connect", "--lockstep"],
        &dir,
    );
    assert!(sim_err.contains(&format!("listening on {ep}")), "{sim_err}");
    let s = summary(&dir);
    assert_eq!(s["outcome"], "completed");
    assert_eq!(s["link"]["endpoint"], ep.as_str());

    // A vehicle file without an endpoint, and none on the command line.
    let out = seahelm()
        .args(["-q", "run", TUTORIAL, "--connect"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no link.endpoint") && err.contains("--connect tcp/HOST:PORT"),
        "{err}"
    );
}
