//! `seahelm check FILE...` through the binary: every file is checked, the exit status is the
//! worst of them, and `--json` prints one document on stdout whose diagnostics carry the file,
//! line, column, severity, message and the stable code of the kind of error.

mod common;

use std::path::{Path, PathBuf};

/// The tutorial mission with `edit` applied to its text, written to `dir/name`.
fn tutorial_with(dir: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(common::root().join("missions/tutorial/three-legs.yaml"))
        .expect("the tutorial mission is readable");
    let p = dir.join(name);
    std::fs::write(&p, edit(&text)).expect("a scratch file can be written");
    p
}

fn vehicle_dir() -> String {
    common::root().join("vehicles").display().to_string()
}

fn check(args: &[&str]) -> std::process::Output {
    let dir = vehicle_dir();
    let mut all = vec!["check", "--vehicle-dir", dir.as_str()];
    all.extend_from_slice(args);
    common::seahelm(&all)
}

#[test]
fn json_lists_every_file_in_order_with_located_coded_diagnostics() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let good = tutorial_with(dir.path(), "good.yaml", str::to_string);
    // Line 8, column 1: `author:` misspelt.
    let unknown_key = tutorial_with(dir.path(), "key.yaml", |t| {
        t.replace("\nauthor:", "\nautor:")
    });
    // Line 16, column 14: an angle without its unit.
    let no_unit = tutorial_with(dir.path(), "unit.yaml", |t| {
        t.replace("  pitch_min: -15 deg", "  pitch_min: -15")
    });
    // Line 13, column 10: 7000 m is beyond Autosub5's 6000 m rating, flown by two legs at
    // the default depth (the third climbs to the surface).
    let too_deep = tutorial_with(dir.path(), "deep.yaml", |t| {
        t.replace("\n  depth: 30 m", "\n  depth: 7000 m")
    });
    let missing = dir.path().join("missing.yaml");
    let files = [&good, &unknown_key, &no_unit, &too_deep, &missing];
    let mut args = vec!["--json".to_string()];
    args.extend(files.iter().map(|p| p.display().to_string()));
    let out = check(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert_eq!(
        common::stderr(&out),
        "",
        "--json writes nothing but logs to stderr"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&common::stdout(&out)).expect("stdout is one JSON document");
    assert_eq!(doc["ok"], false);
    let reported = doc["files"].as_array().expect("files is a list");
    assert_eq!(
        reported.len(),
        files.len(),
        "every file is checked: {doc:#}"
    );

    let expect = |i: usize, line: Option<u64>, column: Option<u64>, code: &str, count: usize| {
        let f = &reported[i];
        assert_eq!(f["file"], files[i].display().to_string());
        assert_eq!(f["ok"], false, "{f:#}");
        let d = f["diagnostics"].as_array().expect("diagnostics is a list");
        assert_eq!(d.len(), count, "{f:#}");
        for e in d {
            assert_eq!(e["file"], files[i].display().to_string(), "{e:#}");
            assert_eq!(e["line"].as_u64(), line, "{e:#}");
            assert_eq!(e["column"].as_u64(), column, "{e:#}");
            assert_eq!(e["severity"], "error");
            assert_eq!(e["code"], code, "{e:#}");
            assert!(!e["message"].as_str().unwrap_or("").is_empty());
        }
    };
    assert_eq!(reported[0]["ok"], true, "{:#}", reported[0]);
    assert_eq!(reported[0]["mission"], "TUTORIAL");
    assert_eq!(reported[0]["behaviours"], 5);
    assert_eq!(reported[0]["diagnostics"], serde_json::json!([]));
    expect(1, Some(8), Some(1), "yaml.unknown_key", 1);
    expect(2, Some(16), Some(14), "yaml.invalid_value", 1);
    expect(3, Some(13), Some(10), "preflight.too_deep", 2);
    // No line or column for a file that cannot be opened.
    expect(4, None, None, "read.io", 1);
}

#[test]
fn every_file_is_checked_and_the_worst_verdict_is_the_exit_status() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let a = tutorial_with(dir.path(), "a.yaml", str::to_string);
    let b = tutorial_with(dir.path(), "b.yaml", |t| t.replace("TUTORIAL", "SECOND"));
    let bad = tutorial_with(dir.path(), "bad.yaml", |t| {
        t.replace("  pitch_min: -15 deg", "  pitch_min: -15")
    });
    let (a, b, bad) = (
        a.display().to_string(),
        b.display().to_string(),
        bad.display().to_string(),
    );

    let ok = check(&[&a, &b]);
    assert_eq!(ok.status.code(), Some(0), "{}", common::stderr(&ok));
    let ready: Vec<String> = common::stdout(&ok)
        .lines()
        .filter(|l| l.contains("is ready"))
        .map(String::from)
        .collect();
    assert_eq!(ready.len(), 2, "one ready line per file: {ready:?}");
    assert!(ready[0].starts_with(&format!("{a}: mission TUTORIAL ")));
    assert!(ready[1].starts_with(&format!("{b}: mission SECOND ")));

    // A bad file in the middle: the files after it are still checked.
    let mixed = check(&[&a, &bad, &b]);
    assert_eq!(mixed.status.code(), Some(2));
    assert_eq!(
        common::stdout(&mixed)
            .lines()
            .filter(|l| l.contains("is ready"))
            .count(),
        2
    );
    let err = common::stderr(&mixed);
    assert!(
        err.lines()
            .any(|l| l.starts_with(&format!("{bad}:16:14: error: angle `-15` needs a unit"))),
        "{err}"
    );
    assert!(err.contains(&format!("{bad}: 1 error(s)")), "{err}");

    let none = common::seahelm(&["check"]);
    assert_eq!(none.status.code(), Some(2), "no file is a usage error");
}
