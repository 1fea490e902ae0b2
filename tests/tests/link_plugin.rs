//! The sixth plugin kind (docs/PLUGIN_API.md, "Links"): a third party's vehicle link, built
//! outside the workspace against the plugin API, dropped into a plugin folder and flown by
//! `seahelm run --connect`, with no rebuild of the executive. The fixture is a vehicle on a
//! test bench (tests/fixtures/bench-link): still, at the surface, sending a GPS fix a second.

mod common;

use serde_json::Value;
use std::path::Path;

/// A mission that waits on the bench for the navigation to converge onto a fix.
const MISSION: &str = "\
name: BENCH
vehicle: autosub5
origin: {lat: 50.1667, lon: -7.0833}
defaults:
  speed: 1.0 m/s
  depth: 0 m
  depth_tolerance: 2 m
  acceptance_radius: 20 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  min_altitude: 0 m
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
tree:
  wait_gps_fix: {name: fix, converged_within: 1 m, timeout: 60 s, on_timeout: failure}
";

/// The Autosub5 vehicle file with `link` as its `link:` section, and the mission naming it,
/// in `dir`; returns the mission's path.
fn bench_files(dir: &Path, link: &str) -> std::path::PathBuf {
    let vehicle = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml")).unwrap();
    let vehicle_file = dir.join("bench-autosub5.yaml");
    std::fs::write(&vehicle_file, format!("{vehicle}\nlink:\n{link}")).unwrap();
    let mission = dir.join("bench.yaml");
    std::fs::write(&mission, common::with_vehicle(MISSION, &vehicle_file)).unwrap();
    mission
}

/// The number of lines of the shipped vehicle file, before the test's `link:` section (the
/// blank line that `bench_files` writes ends it).
fn vehicle_lines() -> usize {
    std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml"))
        .unwrap()
        .lines()
        .count()
        + 1
}

fn fly(mission: &Path, out: &Path, plugins: &Path) -> std::process::Output {
    let path = common::plugin_path(plugins);
    common::run_mission(
        mission,
        out,
        &["--connect", "--lockstep", &path[0], &path[1], "--seed", "1"],
    )
}

fn summary(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_third_party_link_dropped_into_a_plugin_folder_flies_the_mission() {
    let plugins = common::folder_with(&[&common::fixture("bench-link")]);
    let dir = tempfile::tempdir().unwrap();
    let mission = bench_files(
        dir.path(),
        "  plugin: fixture.link.bench\n  isolation: in_process\n  params: {fix_after_s: 2.0}\n",
    );
    let out = dir.path().join("out");
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s = summary(&out);
    assert_eq!(s["outcome"], "completed", "{s:#}");
    // The first fix comes at 2.0 s, lands on the estimate (the bench is at the origin), and
    // completes the behaviour on that tick: ticks 0.0, 0.1, …, 2.0.
    let done = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "mission_completed" || e["kind"] == "behaviour_completed")
        .unwrap_or_else(|| panic!("a completion event: {s:#}"));
    assert!((done["t"].as_f64().unwrap() - 2.0).abs() < 1e-9, "{done}");
    // The link's own figures reach the summary as it measured them: one `sense` per tick.
    let link = &s["link"];
    assert_eq!(link["endpoint"], "bench");
    assert_eq!(link["clock"], "lockstep");
    assert_eq!(link["received"].as_u64(), Some(21), "{s:#}");
    assert!(link["round_trip"].is_null() && link["timing"].is_null());
}

#[test]
fn a_third_party_link_runs_in_the_executive_only_with_the_vehicle_files_consent() {
    let plugins = common::folder_with(&[&common::fixture("bench-link")]);
    let dir = tempfile::tempdir().unwrap();
    let mission = bench_files(dir.path(), "  plugin: fixture.link.bench\n");
    let out = dir.path().join("out");
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    assert!(
        err.contains("fixture.link.bench") && err.contains("isolation: in_process"),
        "{err}"
    );
    // At the section's `isolation`, which is not written, so at the section: its first key.
    let section = vehicle_lines() + 2;
    assert!(
        err.contains(&format!("bench-autosub5.yaml:{section}:3:")),
        "at the link: section (line {section}): {err}"
    );
    assert!(!err.contains("  link runs"), "one line of text: {err}");
    assert!(!out.join("summary.json").exists(), "nothing flew");

    // `process` is refused in the vehicle file itself, at its line.
    let mission = bench_files(
        dir.path(),
        "  plugin: fixture.link.bench\n  isolation: process\n",
    );
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    assert!(
        err.contains("bench-autosub5.yaml:") && err.contains("in_process"),
        "{err}"
    );
}

#[test]
fn an_unknown_link_or_a_bad_link_parameter_is_bad_input() {
    let plugins = common::folder_with(&[&common::fixture("bench-link")]);
    let dir = tempfile::tempdir().unwrap();
    let mission = bench_files(
        dir.path(),
        "  plugin: fixture.link.bnch\n  isolation: in_process\n",
    );
    let out = dir.path().join("out");
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    assert!(
        err.contains("no link plugin `fixture.link.bnch`") && err.contains("fixture.link.bench"),
        "the nearest id is suggested: {err}"
    );
    let plugin_line = vehicle_lines() + 2;
    assert!(
        err.contains(&format!("bench-autosub5.yaml:{plugin_line}:3:")),
        "at `plugin:` (line {plugin_line}): {err}"
    );

    let mission = bench_files(
        dir.path(),
        "  plugin: fixture.link.bench\n  isolation: in_process\n  params: {lat_deg: 91}\n",
    );
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    assert!(err.contains("lat_deg"), "{err}");
    let params_line = vehicle_lines() + 4;
    assert!(
        err.contains(&format!("bench-autosub5.yaml:{params_line}:3:")),
        "at `params:` (line {params_line}): {err}"
    );
}

#[test]
fn a_link_that_panics_mid_flight_loses_the_vehicle_and_the_flight_ends_with_a_summary() {
    let plugins = common::folder_with(&[&common::fixture("bench-link")]);
    let dir = tempfile::tempdir().unwrap();
    let mission = bench_files(
        dir.path(),
        "  plugin: fixture.link.bench\n  isolation: in_process\n  params: {panic_at_s: 0.5, fix_after_s: 2.0}\n",
    );
    let out = dir.path().join("out");
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    let s = summary(&out);
    assert_eq!(s["outcome"], "failed", "{s:#}");
    let lost = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "vehicle_io")
        .unwrap_or_else(|| panic!("a vehicle_io event: {s:#}"));
    let detail = lost["detail"].as_str().unwrap();
    assert!(
        detail.contains("lost") && detail.contains("the bench fell over at t = 0.5 s"),
        "{detail}"
    );
    assert_eq!(lost["t"].as_f64(), Some(0.5));
}

#[test]
fn commands_a_link_refuses_end_the_flight_as_refused() {
    let plugins = common::folder_with(&[&common::fixture("bench-link")]);
    let dir = tempfile::tempdir().unwrap();
    let mission = bench_files(
        dir.path(),
        "  plugin: fixture.link.bench\n  isolation: in_process\n  params: {refuse_at_s: 0.3, fix_after_s: 2.0}\n",
    );
    let out = dir.path().join("out");
    let o = fly(&mission, &out, plugins.path());
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    let s = summary(&out);
    assert_eq!(s["outcome"], "failed", "{s:#}");
    let e = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "vehicle_io")
        .unwrap_or_else(|| panic!("a vehicle_io event: {s:#}"));
    assert!(
        e["detail"]
            .as_str()
            .unwrap()
            .contains("refused the actuator commands: the bench is locked out at t = 0.3 s"),
        "{e}"
    );
}
