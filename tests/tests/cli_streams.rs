//! What the binary prints where: a command's result on stdout, errors, warnings and logs on
//! stderr; `seahelm run --json` prints the run's summary on stdout.

mod common;

use serde_json::Value;

const TUTORIAL: &str = "missions/tutorial/three-legs.yaml";

fn mission() -> String {
    common::root().join(TUTORIAL).display().to_string()
}

/// The tutorial with `pitch_min` written without its unit (line 16, column 14), in `dir`.
fn tutorial_with_bad_pitch(dir: &std::path::Path) -> String {
    let bad = dir.join("bad.yaml");
    let text = std::fs::read_to_string(common::root().join(TUTORIAL)).expect("the tutorial");
    std::fs::write(
        &bad,
        text.replace("  pitch_min: -15 deg", "  pitch_min: -15"),
    )
    .expect("a scratch file");
    bad.display().to_string()
}

#[test]
fn run_json_prints_what_summary_json_holds_on_stdout() {
    let out = tempfile::tempdir().expect("a temp folder");
    let dir = out.path().display().to_string();
    let o = common::seahelm(&["run", &mission(), "--out", &dir, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let printed: Value =
        serde_json::from_str(&common::stdout(&o)).expect("stdout is one JSON document");
    let written: Value = serde_json::from_str(
        &std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    assert_eq!(printed, written, "stdout holds exactly summary.json");
    assert_eq!(printed["outcome"], "completed");
    assert_eq!(printed["mission"], "TUTORIAL");
    // The tutorial's four behaviours of the tree (the abort branch is not flown), at 10 Hz
    // for 910 s of mission time.
    let names: Vec<&str> = printed["behaviours"]
        .as_array()
        .expect("behaviours")
        .iter()
        .filter_map(|b| b["name"].as_str())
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
    assert_eq!(printed["ticks"], 9100);
    let err = common::stderr(&o);
    assert!(!err.contains("TUTORIAL: completed"), "{err}");

    // No --out: the same summary, nothing written.
    let o = common::seahelm(&["run", &mission(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let alone: Value = serde_json::from_str(&common::stdout(&o)).expect("JSON on stdout");
    for key in [
        "outcome",
        "ticks",
        "sim_time_s",
        "behaviours",
        "events",
        "metrics",
    ] {
        assert_eq!(alone[key], written[key], "{key}");
    }
}

#[test]
fn results_go_to_stdout_and_errors_to_stderr() {
    let out = tempfile::tempdir().expect("a temp folder");
    let dir = out.path().display().to_string();
    let o = common::seahelm(&["run", &mission(), "--out", &dir]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let result = common::stdout(&o);
    let lines: Vec<&str> = result.lines().collect();
    assert_eq!(lines.len(), 2, "{result}");
    assert!(
        lines[0].starts_with("TUTORIAL: completed after 910 s simulated in "),
        "{result}"
    );
    assert_eq!(
        lines[1],
        format!("wrote {}", out.path().join("summary.json").display())
    );
    assert_eq!(
        common::stderr(&o),
        "",
        "a clean run writes nothing to stderr"
    );

    // report: what it wrote, on stdout.
    let r = common::seahelm(&["report", &dir]);
    assert_eq!(r.status.code(), Some(0), "{}", common::stderr(&r));
    let said = common::stdout(&r);
    assert!(
        said.starts_with("wrote ") && said.contains("index.html"),
        "{said}"
    );
    assert_eq!(common::stderr(&r), "");

    // A bad input: nothing on stdout, the located error on stderr, exit 2 (with --json too).
    let dir = tempfile::tempdir().expect("a temp folder");
    let bad = tutorial_with_bad_pitch(dir.path());
    let vehicles = common::root().join("vehicles").display().to_string();
    for json in [false, true] {
        let mut args = vec!["run", bad.as_str(), "--vehicle-dir", vehicles.as_str()];
        if json {
            args.push("--json");
        }
        let o = common::seahelm(&args);
        assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
        assert_eq!(common::stdout(&o), "", "--json {json}");
        assert!(
            common::stderr(&o).starts_with(&format!("{bad}:16:14: error: ")),
            "{}",
            common::stderr(&o)
        );
    }
}

/// The progress bar, on a terminal only: mission time out of the mission's `max_time`, the
/// percentage of it, the ETA and the behaviour flying.
#[test]
fn the_progress_bar_shows_mission_time_percentage_eta_and_behaviour_on_a_terminal() {
    let (status, text) = common::stderr_on_a_terminal(common::seahelm_cmd(&["run", &mission()]));
    assert_eq!(status.code(), Some(0), "{text}");
    let text = common::without_escapes(&text);
    // Each redraw starts at a carriage return.
    let frames: Vec<&str> = text
        .split(['\r', '\n'])
        .map(str::trim)
        .filter(|f| f.contains("% t "))
        .collect();
    assert!(!frames.is_empty(), "no progress bar on a terminal:\n{text}");
    let mut behaviours = Vec::new();
    for f in &frames {
        // "█░░…   5% t 180/3600 s, ETA 1s: tree/triangle/leg 1 north"
        let (head, behaviour) = f.split_once(": ").unwrap_or_else(|| panic!("{f}"));
        let words: Vec<&str> = head.split_whitespace().collect();
        let percent: f64 = words[1]
            .trim_end_matches('%')
            .parse()
            .expect("a percentage");
        let (t, max) = words[3].split_once('/').expect("t/max_time");
        let (t, max): (f64, f64) = (t.parse().expect("t"), max.parse().expect("max"));
        // The tutorial's `simulation: max_time: 1 h`.
        assert_eq!(max, 3600.0, "{f}");
        assert_eq!(percent, (100.0 * t / max).round(), "{f}");
        assert_eq!(words[5], "ETA", "{f}");
        behaviours.push(behaviour.to_string());
    }
    assert!(
        behaviours.iter().all(|b| b.starts_with("tree/triangle/")),
        "{behaviours:?}"
    );
    assert!(
        behaviours[0] == "tree/triangle/leg 1 north",
        "the first leg flies first: {behaviours:?}"
    );

    // Not on a pipe: stderr stays clean.
    let o = common::seahelm(&["run", &mission()]);
    assert!(
        !common::stderr(&o).contains("% t "),
        "{}",
        common::stderr(&o)
    );
}

/// With nowhere to write its error (stderr full, or a pipe its reader has closed), a bad
/// input is still exit 2 and a good one exit 0: the exit code says what happened, never a
/// panic's 101.
#[test]
fn an_unwritable_stderr_keeps_the_exit_code() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let bad = tutorial_with_bad_pitch(dir.path());
    let vehicles = common::root().join("vehicles").display().to_string();
    let good = mission();
    for (file, code) in [(bad.as_str(), 2), (good.as_str(), 0)] {
        // stderr full.
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let s = common::seahelm_cmd(&["check", file, "--vehicle-dir", &vehicles])
            .stdout(std::process::Stdio::null())
            .stderr(full)
            .status()
            .expect("seahelm runs");
        assert_eq!(s.code(), Some(code), "{file}, stderr full");
        // stderr a pipe whose reader is gone before anything is written.
        let mut c = common::seahelm_cmd(&["check", file, "--vehicle-dir", &vehicles]);
        c.stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped());
        let mut child = c.spawn().expect("seahelm runs");
        drop(child.stderr.take());
        let s = child.wait().expect("seahelm ends");
        assert_eq!(s.code(), Some(code), "{file}, stderr closed");
    }
}

/// A mission whose tree fails says where, on the line after its result.
#[test]
fn a_failed_mission_says_where_its_tree_failed() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let text = std::fs::read_to_string(common::root().join(TUTORIAL)).expect("the tutorial");
    let head = &text[..text.find("\ntree:").expect("a tree") + 1];
    let file = dir.path().join("early.yaml");
    std::fs::write(
        &file,
        format!("{head}tree: {{sequence: {{name: go, children: [{{elapsed: {{at_least: 1 h}}}}, {{surface: {{}}}}]}}}}\n"),
    )
    .expect("a scratch file");
    let vehicles = common::root().join("vehicles").display().to_string();
    let out = dir.path().join("out").display().to_string();
    let file = file.display().to_string();
    let o = common::seahelm(&["run", &file, "--vehicle-dir", &vehicles, "--out", &out]);
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    let said = common::stdout(&o);
    let lines: Vec<&str> = said.lines().collect();
    assert!(lines[0].starts_with("TUTORIAL: failed after "), "{said}");
    assert_eq!(
        lines[1], "mission_failed: failed at tree/go/0:elapsed",
        "{said}"
    );
}
