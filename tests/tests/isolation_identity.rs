//! The same mission and seed flown with every plugin in-process and with every plugin
//! isolated give the same flight: an isolated call copies the same plain values in and out
//! that the in-process call passes, so the telemetry and the summary are identical, byte for
//! byte (the summary's `wall_time_s`, the one field that measures the machine, aside).

mod common;

use seahelm::host::{Isolation, Registry, SearchPath};
use seahelm::run::{fly, prepare, RunOptions};
use serde_json::Value;

/// Flies `mission` with every plugin placed at `placement`, recording every tick, and returns
/// telemetry.csv and summary.json (without `wall_time_s`).
fn flown(mission: &str, placement: Isolation) -> (Vec<u8>, Value, usize) {
    let exe = common::seahelm_bin();
    let mut registry = Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).unwrap();
    registry.place_every_plugin(placement);
    let out = tempfile::tempdir().unwrap();
    let mut opts = RunOptions::new(common::root().join(mission));
    opts.vehicle_dirs = vec![common::root().join("vehicles")];
    opts.out = Some(out.path().to_path_buf());
    opts.seed = 7;
    opts.telemetry_period_s = 0.1;
    opts.simulated = true;
    let (ready, flight) = prepare(&opts, &registry).unwrap();
    let isolated = flight.chain().isolated().len();
    fly(&ready.mission, &ready.vehicle, flight, &opts).unwrap();
    let csv = std::fs::read(out.path().join("telemetry.csv")).unwrap();
    let mut summary: Value =
        serde_json::from_slice(&std::fs::read(out.path().join("summary.json")).unwrap()).unwrap();
    summary
        .as_object_mut()
        .unwrap()
        .remove("wall_time_s")
        .expect("the summary has its wall time");
    summary
        .as_object_mut()
        .unwrap()
        .remove("started_utc")
        .expect("the summary has its start time");
    (csv, summary, isolated)
}

#[test]
fn the_tutorial_flown_isolated_is_the_tutorial_flown_in_process() {
    let mission = "missions/tutorial/three-legs.yaml";
    let (csv_in, summary_in, isolated_in) = flown(mission, Isolation::InProcess);
    let (csv_iso, summary_iso, isolated_iso) = flown(mission, Isolation::Process);
    assert_eq!(isolated_in, 0);
    assert!(
        isolated_iso >= 10,
        "{isolated_iso} isolated plugin instances"
    );
    assert_eq!(summary_in["outcome"], "completed", "{summary_in}");
    let rows = csv_in.iter().filter(|&&b| b == b'\n').count();
    assert!(rows > 1000, "{rows} telemetry rows");
    assert!(
        csv_in == csv_iso,
        "telemetry.csv differs between the in-process and the isolated flight"
    );
    assert_eq!(summary_in, summary_iso);
}

/// `--isolation process` on the command line places every plugin in a host process, as
/// `check` says line by line, and `run` then flies the flight the default placement flies.
#[test]
fn the_isolation_option_places_every_plugin_and_flies_the_same_flight() {
    let mission = "missions/tutorial/three-legs.yaml";
    let out = common::seahelm_cmd(&["check", mission, "--isolation", "process"])
        .current_dir(common::root())
        .output()
        .unwrap();
    let text = common::stdout(&out);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let placed: Vec<&str> = text.lines().filter(|l| l.contains(" runs ")).collect();
    assert!(placed.len() >= 10, "{text}");
    assert!(
        placed
            .iter()
            .all(|l| l.ends_with("runs isolated (host process)")),
        "{text}"
    );
    let dir = tempfile::tempdir().unwrap();
    let fly = |name: &str, extra: &[&str]| {
        let d = dir.path().join(name);
        let mut args = vec!["-q", "run", mission, "--seed", "5", "--out"];
        let ds = d.to_str().unwrap().to_string();
        args.push(&ds);
        args.extend_from_slice(extra);
        let out = common::seahelm_cmd(&args)
            .current_dir(common::root())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
        std::fs::read(d.join("telemetry.csv")).unwrap()
    };
    let default = fly("default", &[]);
    let isolated = fly("isolated", &["--isolation", "process"]);
    assert!(default.len() > 10_000);
    assert!(default == isolated, "telemetry.csv differs");
}
