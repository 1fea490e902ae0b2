//! docs/TUTORIAL.md stays true: its mission is the committed file, the file
//! checks and flies to completion through the real plugins, and the outputs it quotes are what
//! `seahelm check` prints.

mod common;

use serde_json::Value;
use std::path::PathBuf;

const MISSION: &str = "missions/tutorial/three-legs.yaml";

fn tutorial() -> String {
    std::fs::read_to_string(common::root().join("docs/TUTORIAL.md")).expect("docs/TUTORIAL.md")
}

fn mission_text() -> String {
    std::fs::read_to_string(common::root().join(MISSION)).expect("the tutorial mission")
}

/// The fenced block that follows `marker` (its body, without the fences).
fn block_after(doc: &str, marker: &str) -> String {
    let after = doc
        .split_once(marker)
        .unwrap_or_else(|| panic!("docs/TUTORIAL.md has no `{marker}`"))
        .1;
    let open = after.find("```").expect("a fenced block after the marker");
    let body_start = open + after[open..].find('\n').expect("a fence line") + 1;
    let body_len = after[body_start..].find("\n```").expect("a closing fence") + 1;
    after[body_start..body_start + body_len].to_string()
}

/// The broken variant the tutorial makes with `sed`: `pitch_min` without its unit.
const SED: &str =
    "sed 's/  pitch_min: -15 deg/  pitch_min: -15/' missions/tutorial/three-legs.yaml > broken.yaml";

fn broken_variant() -> String {
    let m = mission_text();
    assert_eq!(m.matches("  pitch_min: -15 deg\n").count(), 1, "{MISSION}");
    m.replace("  pitch_min: -15 deg\n", "  pitch_min: -15\n")
}

#[test]
fn tutorial_yaml_block_is_the_committed_mission_byte_for_byte() {
    let block = block_after(&tutorial(), "<!-- BEGIN missions/tutorial/three-legs.yaml");
    assert!(
        block == mission_text(),
        "the YAML block of docs/TUTORIAL.md differs from {MISSION}; copy the file into the block"
    );
    assert!(
        block.starts_with("# yaml-language-server: $schema=../../schemas/mission.schema.json\n"),
        "the mission starts with the schema modeline"
    );
}

#[test]
fn tutorial_check_output_is_what_seahelm_check_prints() {
    let o = common::seahelm_cmd(&["check", MISSION])
        .current_dir(common::root())
        .output()
        .expect("seahelm runs");
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let doc = tutorial();
    let quoted = block_after(&doc, &format!("seahelm check {MISSION}\n```"));
    assert_eq!(
        quoted,
        common::stdout(&o),
        "the tutorial quotes a stale `check` output"
    );
    assert!(quoted.contains("5 health checks"), "{quoted}");
}

#[test]
fn tutorial_broken_variant_fails_with_the_located_error_it_quotes() {
    let doc = tutorial();
    assert!(
        doc.contains(SED),
        "the tutorial makes broken.yaml with `{SED}`"
    );
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("broken.yaml"), broken_variant()).expect("write");
    let o = common::seahelm_cmd(&["check", "broken.yaml"])
        .current_dir(dir.path())
        .output()
        .expect("seahelm runs");
    assert_eq!(o.status.code(), Some(2), "bad input is exit code 2");
    let err = common::stderr(&o);
    // The unit-less angle is on line 16, column 14 of the file (after `  pitch_min: `).
    let line = broken_variant().lines().nth(15).unwrap_or("").to_string();
    assert_eq!(line, "  pitch_min: -15");
    assert!(
        err.starts_with("broken.yaml:16:14: error: angle `-15` needs a unit"),
        "{err}"
    );
    let quoted = block_after(&doc, "<!-- BEGIN check broken.yaml");
    assert_eq!(
        quoted,
        format!("{err}exit code 2\n"),
        "the tutorial quotes a stale error; paste what `seahelm check broken.yaml` prints"
    );
}

#[test]
fn tutorial_mission_flies_its_three_legs_and_completes() {
    let out = tempfile::tempdir().expect("temp dir");
    let path: PathBuf = common::root().join(MISSION);
    let o = common::seahelm(&[
        "run",
        path.to_str().expect("a UTF-8 path"),
        "--out",
        out.path().to_str().expect("a UTF-8 path"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    // The result line the tutorial quotes, but for the wall time (machine-dependent).
    let doc = tutorial();
    let quoted = block_after(&doc, "--out runs/tutorial\n```");
    // The result goes to stdout, logs and warnings to stderr.
    let result = common::stdout(&o);
    let printed = result
        .lines()
        .find(|l| l.starts_with("TUTORIAL: "))
        .unwrap_or_else(|| panic!("no result line on stdout:\n{result}"));
    let without_wall_time = |l: &str| -> (String, String) {
        let (head, rest) = l.split_once(" simulated in ").unwrap_or((l, ""));
        let tail = rest.split_once(" s (").map_or("", |(_, t)| t);
        (head.to_string(), tail.to_string())
    };
    assert_eq!(
        without_wall_time(quoted.lines().next().unwrap_or("")),
        without_wall_time(printed),
        "the tutorial quotes a stale run result"
    );
    let text = std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json");
    let s: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(s["outcome"], "completed", "{s}");
    common::assert_no_timeouts(&s, MISSION);
    let names: Vec<&str> = s["behaviours"]
        .as_array()
        .expect("behaviours")
        .iter()
        .map(|b| {
            assert_eq!(b["status"], "success", "{b}");
            b["name"].as_str().expect("a name")
        })
        .collect();
    assert_eq!(
        names,
        [
            "tree/triangle/leg 1 north",
            "tree/triangle/leg 2 south-east",
            "tree/triangle/leg 3 home, climbing",
            "tree/triangle/fix"
        ]
    );
    // The legs are 300 m, 300·√2 m and 300 m (1024 m); each may end up to R_tol = 20 m short
    // of its corner (3). The 30 m leg depth is reached within the 2 m tolerance of (2)
    // (plus a metre of overshoot), far from the 60 m max_depth check.
    let m = &s["metrics"];
    let distance = m["distance_m"].as_f64().expect("distance_m");
    assert!(
        distance > 300.0 * (2.0 + 2f64.sqrt()) - 3.0 * 20.0,
        "{distance}"
    );
    let max_depth = m["max_depth_m"].as_f64().expect("max_depth_m");
    assert!((28.0..=33.0).contains(&max_depth), "{max_depth}");
    let events: Vec<&str> = s["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter_map(|e| e["kind"].as_str())
        .collect();
    assert!(
        !events.iter().any(|k| {
            k.starts_with("health_")
                || k.starts_with("abort")
                || *k == "emergency"
                || *k == "warning"
        }),
        "{events:?}"
    );
    // The report the tutorial opens: index.html and its eleven figures.
    let r = common::seahelm(&["report", out.path().to_str().expect("a UTF-8 path")]);
    assert_eq!(r.status.code(), Some(0), "{}", common::stderr(&r));
    for f in [
        "index.html",
        "track.svg",
        "depth.svg",
        "depth_rate.svg",
        "pitch.svg",
        "range_to_go.svg",
        "cross_track.svg",
        "heading.svg",
        "surge_sway.svg",
        "forces.svg",
        "moments.svg",
        "actuators.svg",
        "telemetry.mcap",
        "telemetry.csv",
    ] {
        assert!(out.path().join(f).is_file(), "{f} missing");
        assert!(
            doc.contains(&format!("`{f}`")),
            "the tutorial does not explain {f}"
        );
    }
}

/// Every vehicle file in `vehicles/` is a working vehicle: `seahelm check` accepts it with the
/// tutorial mission (every guidance slot names a mode of its plane, every parameter is one
/// its plugin declares), and `seahelm run --vehicle` flies the tutorial on it to completion.
#[test]
fn every_shipped_vehicle_checks_and_completes_the_tutorial() {
    let mission = common::root().join(MISSION);
    let mut vehicles: Vec<PathBuf> = std::fs::read_dir(common::root().join("vehicles"))
        .expect("vehicles/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    vehicles.sort();
    assert!(vehicles.len() >= 4, "{vehicles:?}");
    for v in &vehicles {
        let (m, v_arg) = (mission.to_str().unwrap(), v.to_str().unwrap());
        let check = common::seahelm(&["-q", "check", m, "--vehicle", v_arg]);
        assert_eq!(
            check.status.code(),
            Some(0),
            "check with {v_arg}: {}",
            common::stderr(&check)
        );
        let out = tempfile::tempdir().expect("temp dir");
        let run = common::seahelm(&[
            "-q",
            "run",
            m,
            "--vehicle",
            v_arg,
            "--out",
            out.path().to_str().unwrap(),
        ]);
        assert_eq!(
            run.status.code(),
            Some(0),
            "run with {v_arg}: {}",
            common::stderr(&run)
        );
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json"),
        )
        .expect("summary JSON");
        assert_eq!(summary["outcome"], "completed", "{v_arg}: {summary}");
        // The three legs and the fix, each a success.
        let statuses: Vec<&str> = summary["behaviours"]
            .as_array()
            .expect("behaviours")
            .iter()
            .map(|b| b["status"].as_str().unwrap_or(""))
            .collect();
        assert_eq!(statuses, ["success"; 4], "{v_arg}");
    }
}

/// The tutorial mission's text with its vehicle named by absolute path, so that a variant of
/// it flies from a scratch folder.
fn in_a_scratch_folder(mission: &str) -> String {
    assert_eq!(mission.matches("\nvehicle: autosub5\n").count(), 1);
    common::with_shipped_vehicle(mission)
}

/// The CSV of a run, as rows of `column → value` (the `topic.field` columns).
fn csv_rows(path: &std::path::Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let text = std::fs::read_to_string(path).expect("telemetry.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

fn fly(mission: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    common::run_mission(mission, out, extra)
}

/// The tutorial's table of run files: one record per second of mission time by default (910
/// rows for the 910 s run, t = 0 … 909 s), and every 0.1 s tick with `--telemetry-period 0.1`.
#[test]
fn the_tutorial_s_telemetry_period_and_row_count_are_what_a_run_writes() {
    let doc = tutorial();
    assert!(doc.contains("one record per second of mission time"));
    assert!(doc.contains("910 rows here, t = 0 … 909 s"));
    assert!(doc.contains("`--telemetry-period 0.1` records every 0.1 s tick"));
    let mission = common::root().join(MISSION);
    let out = tempfile::tempdir().expect("temp dir");
    let o = fly(&mission, out.path(), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let rows = csv_rows(&out.path().join("telemetry.csv"));
    let t: Vec<f64> = rows.iter().map(|r| r["t"].parse().expect("t")).collect();
    assert_eq!(t.len(), 910);
    assert_eq!((t[0], t[909]), (0.0, 909.0));
    assert!(t.windows(2).all(|w| (w[1] - w[0] - 1.0).abs() < 1e-9));
    let every = tempfile::tempdir().expect("temp dir");
    let o = fly(&mission, every.path(), &["--telemetry-period", "0.1"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s: Value = serde_json::from_str(
        &std::fs::read_to_string(every.path().join("summary.json")).expect("summary"),
    )
    .expect("JSON");
    let rows = csv_rows(&every.path().join("telemetry.csv"));
    assert_eq!(rows.len() as u64, s["ticks"].as_u64().expect("ticks"));
}

/// The cross-track figure's caption: off leg 1 the error settles at about 9 m (the integral
/// correction of (9) is off in the vehicle file), and `integral_cross_track: true` brings it
/// to about 4 m before the turn for leg 2.
#[test]
fn the_tutorial_s_cross_track_caption_is_what_leg_1_flies() {
    let doc = tutorial();
    assert!(doc.contains("the error settles at about 9 m"));
    assert!(doc.contains("to about 4 m before the turn for leg 2"));
    let leg1 = |mission: &std::path::Path| -> Vec<(f64, f64)> {
        let out = tempfile::tempdir().expect("temp dir");
        let o = fly(mission, out.path(), &[]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        csv_rows(&out.path().join("telemetry.csv"))
            .iter()
            .filter(|r| r["helm.behaviour"].ends_with("leg 1 north"))
            .map(|r| {
                (
                    r["t"].parse().expect("t"),
                    r["guidance.cross_track_m"].parse().expect("cross track"),
                )
            })
            .collect()
    };
    let plain = leg1(&common::root().join(MISSION));
    // From 150 s to 245 s the error holds at 9 m ± 0.5 m (the leg ends at 262 s; in its last
    // 20 m, inside the acceptance radius of (3), the vehicle starts to turn for leg 2).
    let settled: Vec<f64> = plain
        .iter()
        .filter(|(t, _)| (150.0..=245.0).contains(t))
        .map(|(_, e)| *e)
        .collect();
    assert!(settled.len() > 50, "{}", settled.len());
    assert!(
        settled.iter().all(|e| (8.5..=9.5).contains(e)),
        "{settled:?}"
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let text = in_a_scratch_folder(&mission_text()).replace(
        "  min_altitude: 10 m\n",
        "  min_altitude: 10 m\n  integral_cross_track: true\n",
    );
    assert!(text.contains("integral_cross_track: true"));
    let ict = dir.path().join("three-legs.yaml");
    std::fs::write(&ict, text).expect("write");
    let with = leg1(&ict);
    // Before the turn for leg 2 (at 240 s).
    let at_240 = |v: &[(f64, f64)]| {
        v.iter()
            .find(|(t, _)| *t >= 240.0)
            .expect("leg 1 flown past 240 s")
            .1
    };
    assert!((3.0..=5.0).contains(&at_240(&with)), "{}", at_240(&with));
    assert!(at_240(&with) < at_240(&plain) - 3.0);
}

/// "Try a fault": the depth sensor silent from 300 s trips `depth_sensor` 5 s later, the
/// emergency surfaces the vehicle, and the run ends `TUTORIAL: emergency after 604 s`, exit 1.
#[test]
fn the_tutorial_s_suggested_fault_trips_the_check_it_names() {
    let doc = tutorial();
    let snippet = doc
        .split_once("- Try a fault: add `")
        .and_then(|(_, r)| r.split_once('`'))
        .map(|(s, _)| s.to_string())
        .expect("the tutorial suggests a fault");
    assert!(snippet.starts_with("faults: ["), "{snippet}");
    let text = mission_text();
    assert_eq!(text.matches("\nsimulation:\n").count(), 1);
    let text = in_a_scratch_folder(&text)
        .replace("\nsimulation:\n", &format!("\nsimulation:\n  {snippet}\n"));
    let dir = tempfile::tempdir().expect("temp dir");
    let mission = dir.path().join("three-legs.yaml");
    std::fs::write(&mission, text).expect("write");
    let out = tempfile::tempdir().expect("temp dir");
    let o = fly(&mission, out.path(), &[]);
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    assert!(
        common::stdout(&o).starts_with("TUTORIAL: emergency after 604 s"),
        "{}",
        common::stdout(&o)
    );
    assert!(doc.contains("`TUTORIAL: emergency after 604 s`, exit code 1"));
    let s: Value = serde_json::from_str(
        &std::fs::read_to_string(out.path().join("summary.json")).expect("summary"),
    )
    .expect("JSON");
    let events = s["events"].as_array().expect("events");
    let trip = events
        .iter()
        .find(|e| e["kind"] == "health_tripped")
        .expect("a health check trips");
    assert!(
        trip["detail"]
            .as_str()
            .unwrap_or("")
            .starts_with("depth_sensor: tripped, countermeasure emergency"),
        "{trip}"
    );
    // 5 s after the fault (its `stale_after`), to the tick.
    let t = trip["t"].as_f64().expect("t");
    assert!((304.5..=305.1).contains(&t), "{t}");
    assert!(events.iter().any(|e| e["kind"] == "emergency_surfaced"));
}
