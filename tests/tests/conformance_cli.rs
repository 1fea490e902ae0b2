//! `seahelm conformance` on the command line: exit status 0 / 1 / 2, `--json`, `--seed`
//! reproducing a run, `--plugin` selecting one plugin.

mod common;
mod conformance_support;

use conformance_support as support;
use serde_json::Value;

#[test]
fn a_failing_check_exits_1_and_prints_the_seed() {
    let so = support::fixture("broken-nondeterministic");
    let out = support::seahelm(&["conformance", &so.display().to_string(), "--seed", "42"]);
    assert_eq!(out.status.code(), Some(1), "{}", support::text(&out.stdout));
    let text = support::text(&out.stdout);
    assert!(text.contains("seed 42"), "{text}");
    assert!(
        text.contains("--seed 42"),
        "the footer says how to reproduce: {text}"
    );
    assert!(text.contains("FAIL] deterministic"), "{text}");
}

#[test]
fn the_json_report_has_the_seed_and_a_verdict_per_check_and_a_seed_reproduces_it() {
    let so = support::fixture("broken-nan");
    let file = so.display().to_string();
    let run = || {
        let out = support::seahelm(&[
            "conformance",
            &file,
            "--json",
            "--seed",
            "7",
            "--strictness",
            "2",
        ]);
        assert_eq!(out.status.code(), Some(1));
        serde_json::from_slice::<Value>(&out.stdout).expect("--json prints JSON")
    };
    let a = run();
    assert_eq!(a["seed"], 7);
    assert_eq!(a["strictness"], 2);
    let checks = a["plugins"][0]["checks"].as_array().expect("checks");
    let finite = checks
        .iter()
        .find(|c| c["check"] == "finite_outputs")
        .expect("finite_outputs");
    assert_eq!(finite["outcome"], "fail");
    // Below strictness 3 the robustness checks are skipped, and say so.
    let det = checks
        .iter()
        .find(|c| c["check"] == "deterministic")
        .expect("deterministic");
    assert_eq!(det["outcome"], "skip");
    assert!(det["reason"]
        .as_str()
        .unwrap_or("")
        .contains("strictness ≥ 3"));
    // The same seed gives the same verdicts and counter-examples; only `time_budget`
    // reports measured times.
    let untimed = |r: &Value| {
        let mut p = r["plugins"].clone();
        for plugin in p.as_array_mut().into_iter().flatten() {
            if let Some(c) = plugin["checks"].as_array_mut() {
                c.retain(|c| c["check"] != "time_budget");
            }
        }
        p
    };
    assert_eq!(untimed(&run()), untimed(&a));
}

#[test]
fn bad_input_exits_2() {
    let missing = support::seahelm(&["conformance", "/no/such/plugin.so"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(support::text(&missing.stderr).contains("no such file"));

    let probe = support::probe().display().to_string();
    let foreign = support::seahelm(&["conformance", &probe]);
    assert_eq!(foreign.status.code(), Some(2));
    assert!(
        support::text(&foreign.stderr).contains("not a Seahelm plugin"),
        "{}",
        support::text(&foreign.stderr)
    );

    let so = support::fixture("broken-nan").display().to_string();
    let unknown = support::seahelm(&["conformance", &so, "--plugin", "acme.guidance.nope"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        support::text(&unknown.stderr).contains("fixture.guidance.nan_pitch"),
        "lists what the file exports"
    );

    let strict = support::seahelm(&["conformance", &so, "--strictness", "11"]);
    assert_eq!(strict.status.code(), Some(2));
}
