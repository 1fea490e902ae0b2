//! Every broken fixture fails the conformance suite, for its own reason.
//! Each fixture is correct except for one defect, so the test pins the set of
//! failing checks, not only that something failed.

mod common;
mod conformance_support;

use conformance_support as support;
use seahelm::conformance::Verdict;
use seahelm::conformance::{run_suite, Options, Report};
use std::collections::BTreeSet;

const SEED: u64 = 20_261_213;

/// The suite on `fixture` at [`support::STRICTNESS`]: every check runs, and the time budget
/// (wall time of a debug build on a shared machine) cannot fail, so "fails X only" is about
/// the fixture's own defect. The slow fixture is judged on the time budget with
/// [`suite_at`] at the default strictness.
fn suite(fixture: &str) -> Report {
    suite_at(fixture, support::STRICTNESS)
}

fn suite_at(fixture: &str, strictness: u8) -> Report {
    let so = support::fixture(fixture);
    // The probe beside the binary is found by the runner; make sure it is there.
    support::probe();
    let opts = Options {
        seed: Some(SEED),
        strictness,
        seahelm: Some(support::seahelm_bin()),
        ..Options::default()
    };
    run_suite(&so, &opts)
}

/// The failing checks of the file's only plugin.
fn failing(report: &Report) -> BTreeSet<String> {
    assert_eq!(report.plugins.len(), 1, "{}", report.to_text());
    report.plugins[0]
        .checks
        .iter()
        .filter(|c| c.failed())
        .map(|c| c.check.clone())
        .collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

fn reason<'a>(report: &'a Report, check: &str) -> &'a str {
    &report.plugins[0]
        .check(check)
        .unwrap_or_else(|| panic!("no {check} in {}", report.to_text()))
        .reason
}

#[test]
fn allocating_on_every_tick_fails_no_tick_allocation_only() {
    let r = suite("broken-allocating");
    assert_eq!(failing(&r), set(&["no_tick_allocation"]), "{}", r.to_text());
    let why = reason(&r, "no_tick_allocation");
    // One Vec per tick: as many allocations as calls (and as many frees of the old one).
    assert!(why.contains("1.00 allocations per call"), "{why}");
    assert_eq!(r.verdict(), Verdict::Failed);
}

#[test]
fn a_slow_plugin_fails_the_time_budget_only() {
    // 2 ms of busy waiting per call is forty times the budget: a loaded machine only makes
    // it slower, so this verdict does not depend on the machine.
    let r = suite_at("broken-slow", seahelm::conformance::DEFAULT_STRICTNESS);
    assert_eq!(failing(&r), set(&["time_budget"]), "{}", r.to_text());
    assert!(reason(&r, "time_budget").contains("budget: p99 ≤ 50 µs"));
    // Below strictness 5 the same finding is advisory, with its figures.
    let r = suite("broken-slow");
    assert!(failing(&r).is_empty(), "{}", r.to_text());
    let tb = r.plugins[0]
        .check("time_budget")
        .expect("time_budget reported");
    assert_eq!(
        tb.outcome,
        seahelm::conformance::Outcome::Advisory,
        "{}",
        r.to_text()
    );
    assert!(
        tb.reason.contains("advisory below strictness 5"),
        "{}",
        tb.reason
    );
}

#[test]
fn a_static_counter_fails_determinism_only() {
    let r = suite("broken-nondeterministic");
    assert_eq!(failing(&r), set(&["deterministic"]), "{}", r.to_text());
    assert!(reason(&r, "deterministic").contains("after reset()"));
}

#[test]
fn nan_output_fails_finite_outputs() {
    let r = suite("broken-nan");
    let f = failing(&r);
    assert!(f.contains("finite_outputs"), "{}", r.to_text());
    assert!(reason(&r, "finite_outputs").contains("non-finite pitch"));
    // The NaN also breaks the pitch limits and the non-finite check; nothing unrelated fails.
    assert!(
        f.is_subset(&set(&[
            "finite_outputs",
            "non_finite_inputs",
            "guidance_respects_limits"
        ])),
        "{f:?}"
    );
}

#[test]
fn a_default_outside_its_range_fails_self_description_naming_it() {
    let r = suite("broken-bad-schema");
    assert!(failing(&r).contains("self_description"), "{}", r.to_text());
    let why = reason(&r, "self_description");
    assert!(why.contains("`gain_n`") && why.contains("500"), "{why}");
}

#[test]
fn a_panicking_plugin_fails_no_panic_and_the_suite_carries_on() {
    let r = suite("panicking-plugin");
    let f = failing(&r);
    assert!(f.contains("no_panic"), "{}", r.to_text());
    assert!(reason(&r, "no_panic").contains("fixture panics at t ="));
    // Caught panics are not crashes.
    assert!(!f.contains("no_crash"), "{}", r.to_text());
    assert!(!f.contains("constructs_with_defaults"));
}

#[test]
fn a_segfault_is_a_reported_failure_with_the_signal_and_a_backtrace() {
    let r = suite("broken-segfault");
    let f = failing(&r);
    assert!(f.contains("no_crash"), "{}", r.to_text());
    let crash = r.plugins[0].check("no_crash").expect("no_crash reported");
    assert!(crash.reason.contains("SIGSEGV"), "{}", crash.reason);
    let details = crash.details.as_deref().unwrap_or("");
    assert!(details.contains("fatal signal SIGSEGV"), "{details}");
    assert!(details.contains("backtrace"), "{details}");
    // The suite went on after the crash: the checks that never call step still ran and passed.
    let p = &r.plugins[0];
    for ok in [
        "self_description",
        "constructs_with_defaults",
        "rejects_invalid_parameters",
        "no_panic",
    ] {
        assert!(
            p.check(ok).is_some_and(|c| !c.failed()),
            "{ok}: {}",
            r.to_text()
        );
    }
}

#[test]
fn a_hanging_plugin_is_killed_after_the_timeout_and_reported() {
    let so = support::fixture("broken-hanging");
    let opts = Options {
        seed: Some(SEED),
        seahelm: Some(support::seahelm_bin()),
        timeout: std::time::Duration::from_secs(3),
        ..Options::default()
    };
    let r = run_suite(&so, &opts);
    let p = &r.plugins[0];
    let crash = p.check("no_crash").expect("no_crash reported");
    assert!(
        crash.failed() && crash.reason.contains("timed out after 3 s"),
        "{}",
        r.to_text()
    );
    // The check that hung failed; the suite did not wait again for the others, and said so.
    let hung = p.check("deterministic").expect("deterministic reported");
    assert!(
        hung.failed() && hung.reason.contains("timed out"),
        "{}",
        r.to_text()
    );
    let skipped = p.check("finite_outputs").expect("finite_outputs reported");
    assert!(skipped.reason.contains("not run"), "{}", r.to_text());
    assert!(p
        .check("constructs_with_defaults")
        .is_some_and(|c| !c.failed()));
    assert_eq!(r.verdict(), Verdict::Failed);
}

#[test]
fn a_wrong_abi_major_fails_the_abi_check_naming_both_versions() {
    let r = suite("major-2-plugin");
    assert!(r.input_error.is_none(), "{:?}", r.input_error);
    let abi = r
        .file_checks
        .iter()
        .find(|c| c.check == "abi")
        .expect("abi reported");
    assert!(abi.failed());
    assert!(
        abi.reason.contains("2.0.0") && abi.reason.contains("1.1.0"),
        "{}",
        abi.reason
    );
    assert!(r.plugins.is_empty());
    assert_eq!(r.verdict(), Verdict::Failed);
}
