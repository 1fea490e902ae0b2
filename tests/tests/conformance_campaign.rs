//! `seahelm conformance PLUGIN.so --campaign`: a plugin flown in place of the standard one
//! over battery campaigns, paired by seed, with the real binary, the real plugins and the
//! shipped battery files. The standard plugin against itself differs by exactly nothing; a
//! real alternative's figures are the paired differences the test computes again from the
//! run records; a plugin that faults ends its pairs worse and fails the check; bad input is
//! refused with exit 2.

mod common;

use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn battery(name: &str) -> PathBuf {
    common::root().join("campaigns/conformance").join(name)
}

fn lib(name: &str) -> PathBuf {
    common::seahelm_bin().parent().unwrap().join(name)
}

/// The run records of a campaign folder, by index.
fn records(dir: &Path) -> BTreeMap<u64, Value> {
    std::fs::read_dir(dir.join("runs"))
        .unwrap()
        .map(|e| {
            let v: Value =
                serde_json::from_str(&std::fs::read_to_string(e.unwrap().path()).unwrap()).unwrap();
            (v["index"].as_u64().unwrap(), v)
        })
        .collect()
}

fn comparison(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("comparison.json")).unwrap()).unwrap()
}

/// `seahelm -q conformance FILE [--plugin ID] --campaign --battery three-legs.yaml --runs N
/// --out OUT EXTRA...`.
fn closed_loop(
    file: &Path,
    plugin: Option<&str>,
    runs: &str,
    out: &Path,
    extra: &[&str],
) -> std::process::Output {
    let three = battery("three-legs.yaml");
    let mut args = vec!["-q", "conformance", s(file)];
    if let Some(id) = plugin {
        args.extend(["--plugin", id]);
    }
    args.extend([
        "--campaign",
        "--battery",
        s(&three),
        "--runs",
        runs,
        "--out",
        s(out),
    ]);
    args.extend_from_slice(extra);
    common::seahelm(&args)
}

#[test]
fn the_standard_plugin_against_itself_differs_by_exactly_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = closed_loop(
        &lib("libseahelm_guidance.so"),
        Some("seahelm.guidance.track_following"),
        "2",
        &out,
        &[],
    );
    let text = common::stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{text}{}", common::stderr(&o));
    let c = comparison(&out);
    let sc = &c["scenarios"][0];
    assert_eq!(sc["path"], "defaults.modes.horizontal");
    assert_eq!(sc["in_place_of"][0], "seahelm.guidance.track_following");
    let cmp = &sc["comparison"];
    assert_eq!(cmp["pairs"], 2);
    assert_eq!(cmp["baseline_completed"], 2);
    assert_eq!(cmp["candidate_completed"], 2);
    let metrics = cmp["metrics"].as_array().unwrap();
    assert!(metrics.len() >= 5, "{cmp}");
    for m in metrics {
        assert_eq!(m["verdict"], "identical", "{m}");
        assert_eq!(m["mean_difference"], 0.0, "{m}");
    }
    // The pairs share their flight seed and their current; different pairs do not.
    let r = records(&out.join("three-legs"));
    assert_eq!(r.len(), 4);
    assert_eq!(r[&0]["seed"], r[&1]["seed"]);
    assert_eq!(
        r[&0]["params"]["current_speed"],
        r[&1]["params"]["current_speed"]
    );
    assert_ne!(r[&0]["seed"], r[&2]["seed"]);
    assert_eq!(r[&0]["params"]["plugin"], "track_following");
    assert_eq!(
        r[&1]["params"]["plugin"],
        "seahelm.guidance.track_following"
    );
    assert!(text.contains("passed: over 2 pairs"), "{text}");
}

/// t(0.975, 2) from the tables (NIST/SEMATECH e-Handbook 1.3.6.7.2).
const T95_DOF2: f64 = 4.303;

#[test]
fn an_alternative_s_differences_are_the_pairs_differences_with_their_interval() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = closed_loop(
        &lib("libseahelm_los_guidance.so"),
        Some("seahelm.guidance.adaptive_los"),
        "3",
        &out,
        &["--json"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let c: Value = serde_json::from_str(&common::stdout(&o)).unwrap();
    assert_eq!(c, comparison(&out));
    assert_eq!(c["passed"], true);
    let cmp = &c["scenarios"][0]["comparison"];
    assert_eq!(cmp["pairs"], 3);
    // Recomputed from the records: runs 2k (standard) and 2k + 1 (candidate).
    let r = records(&out.join("three-legs"));
    let metric = |i: u64| r[&i]["metrics"]["cross_track_true_rms_m"].as_f64().unwrap();
    let d: Vec<f64> = (0..3).map(|k| metric(2 * k + 1) - metric(2 * k)).collect();
    assert!(
        d.iter().all(|x| *x != 0.0),
        "a different plugin flies differently: {d:?}"
    );
    let mean = d.iter().sum::<f64>() / 3.0;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    let half = T95_DOF2 * sd / 3f64.sqrt();
    let m = cmp["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["metric"] == "cross_track_true_rms_m")
        .unwrap();
    assert_eq!(m["pairs"], 3);
    let got = m["mean_difference"].as_f64().unwrap();
    assert!((got - mean).abs() < 1e-9, "{got} vs {mean}");
    let (lo, hi) = (
        m["interval"][0].as_f64().unwrap(),
        m["interval"][1].as_f64().unwrap(),
    );
    // The table's t is given to 3 decimals.
    let tol = 1e-3 * sd / 3f64.sqrt() + 1e-9;
    assert!((lo - (mean - half)).abs() < tol, "{lo} vs {}", mean - half);
    assert!((hi - (mean + half)).abs() < tol, "{hi} vs {}", mean + half);
    let expected = if lo > 0.0 {
        "worse"
    } else if hi < 0.0 {
        "better"
    } else {
        "no_clear_difference"
    };
    assert_eq!(m["verdict"], expected, "{m}");
}

#[test]
fn a_plugin_that_faults_ends_its_pairs_worse_and_fails() {
    let so = common::fixture("broken-segfault-late");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = closed_loop(&so, None, "2", &out, &[]);
    let text = common::stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{text}{}", common::stderr(&o));
    let c = comparison(&out);
    assert_eq!(c["plugin"], "fixture.guidance.segfault_late");
    assert_eq!(c["passed"], false);
    let cmp = &c["scenarios"][0]["comparison"];
    assert_eq!(cmp["baseline_completed"], 2);
    assert_eq!(cmp["candidate_completed"], 0);
    let worse = cmp["candidate_worse"].as_array().unwrap();
    assert_eq!(worse.len(), 2, "{cmp}");
    for w in worse {
        assert_eq!(w["baseline_outcome"], "completed");
        assert_ne!(w["candidate_outcome"], "completed");
    }
    // The report names each worse pair with the command that replays its candidate run.
    assert!(text.contains("FAILED: 2 of 2 pairs"), "{text}");
    assert!(
        text.contains("campaign replay") && text.contains("three-legs.campaign.yaml 1"),
        "{text}"
    );
    // The plugin was copied into a folder of its own for the runs.
    assert!(out.join("plugins").join(so.file_name().unwrap()).is_file());
}

#[test]
fn bad_input_is_refused_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let guidance = lib("libseahelm_guidance.so");
    let three = battery("three-legs.yaml");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        // No --out.
        (
            vec!["conformance", s(&guidance), "--campaign"],
            "--campaign needs --out DIR",
        ),
        // A file of several plugins and no --plugin.
        (
            vec![
                "conformance",
                s(&guidance),
                "--campaign",
                "--battery",
                s(&three),
                "--out",
                s(&out),
            ],
            "name the one to fly with --plugin ID",
        ),
        // No place for it: the mission flies no such standard mode.
        (
            vec![
                "conformance",
                s(&guidance),
                "--plugin",
                "seahelm.guidance.track_following",
                "--in-place-of",
                "seahelm.guidance.no_such_mode",
                "--campaign",
                "--battery",
                s(&three),
                "--out",
                s(&out),
            ],
            "has a place in none of the battery's 1 campaigns",
        ),
        // A battery that is not there.
        (
            vec![
                "conformance",
                s(&guidance),
                "--plugin",
                "seahelm.guidance.track_following",
                "--campaign",
                "--battery",
                "no/such/battery",
                "--out",
                s(&out),
            ],
            "--battery no/such/battery: no such file or folder",
        ),
    ];
    for (args, expected) in cases {
        let o = common::seahelm(&args);
        let err = common::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    // A battery campaign with an error is refused at its line.
    let bad = dir.path().join("bad.yaml");
    std::fs::write(
        &bad,
        format!(
            "mission: {}\nruns: 2\nseed: 1\nvary:\n  - name: x\n    path: defaults.speed\n    uniform: [2, 1]\n",
            common::root().join("missions/tutorial/three-legs.yaml").display()
        ),
    )
    .unwrap();
    let o = common::seahelm(&[
        "conformance",
        s(&guidance),
        "--plugin",
        "seahelm.guidance.track_following",
        "--campaign",
        "--battery",
        s(&bad),
        "--out",
        s(&out),
    ]);
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.yaml:7:"), "{err}");
}
