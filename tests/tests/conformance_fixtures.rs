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
fn a_slow_plugin_fails_the_time_budget_only_at_every_strictness_from_2() {
    // 2 ms of busy waiting per call is forty times the budget: a loaded machine only makes
    // it slower, so this verdict does not depend on the machine. More than 10× fails at every
    // strictness the check runs at, as an overrun with its figures.
    for strictness in [
        2,
        support::STRICTNESS,
        seahelm::conformance::DEFAULT_STRICTNESS,
    ] {
        let r = suite_at("broken-slow", strictness);
        assert_eq!(failing(&r), set(&["time_budget"]), "{}", r.to_text());
        let why = reason(&r, "time_budget");
        assert!(
            why.starts_with("overrun: p50 ")
                && why.contains("p99 ")
                && why.contains("budget: p99 ≤ 50 µs"),
            "{why}"
        );
    }
    // At strictness 1 the time budget does not run.
    let r = suite_at("broken-slow", 1);
    assert!(failing(&r).is_empty(), "{}", r.to_text());
}

#[test]
fn a_sleeping_plugin_is_caught_by_the_probe_and_as_an_overrun_not_a_hang() {
    // 50 ms of sleep per call: no CPU used, 1000× the budget. The default timeout is 60 s;
    // the suite ends long before it, with an overrun, not a killed child.
    let r = suite("broken-sleeping");
    let f = failing(&r);
    assert!(
        f.contains("no_tick_syscalls") && f.contains("time_budget"),
        "{}",
        r.to_text()
    );
    assert!(!f.contains("no_crash"), "{}", r.to_text());
    assert!(
        reason(&r, "no_tick_syscalls").contains("sleep"),
        "{}",
        r.to_text()
    );
    let tb = reason(&r, "time_budget");
    assert!(
        tb.starts_with("overrun: p50 ") && tb.contains("p99 "),
        "{tb}"
    );
    // The sweeps after it would take minutes: skipped, saying why.
    let p = &r.plugins[0];
    let skipped = p.check("deterministic").expect("deterministic reported");
    assert!(skipped.reason.contains("more than 10×"), "{}", r.to_text());
}

#[test]
fn printing_on_every_tick_fails_the_system_call_probe() {
    let r = suite("broken-printing");
    assert!(failing(&r).contains("no_tick_syscalls"), "{}", r.to_text());
    let why = reason(&r, "no_tick_syscalls");
    assert!(why.contains("writes (stdout, stderr or a file)"), "{why}");
}

#[test]
fn spawning_a_thread_on_every_tick_fails_the_system_call_probe() {
    let r = suite("broken-spawning");
    assert!(failing(&r).contains("no_tick_syscalls"), "{}", r.to_text());
    let why = reason(&r, "no_tick_syscalls");
    assert!(why.contains("spawned"), "{why}");
}

#[test]
fn a_correct_plugin_makes_no_forbidden_system_call() {
    let r = suite("pd-plugin");
    let c = r.plugins[0].check("no_tick_syscalls").expect("reported");
    assert_eq!(
        c.outcome,
        seahelm::conformance::Outcome::Pass,
        "{}",
        r.to_text()
    );
}

#[test]
fn a_nan_after_3000_calls_fails_the_integral_check_instead_of_settling() {
    let r = suite("broken-late-nan");
    // The short sweeps never reach call 3000; the integral check's long run does.
    assert_eq!(
        failing(&r),
        set(&["regulator_integral_bounded"]),
        "{}",
        r.to_text()
    );
    let why = reason(&r, "regulator_integral_bounded");
    assert!(
        why.contains("step 3000") && why.contains("non-finite"),
        "{why}"
    );
}

fn file_check<'a>(r: &'a Report, name: &str) -> &'a seahelm::conformance::CheckResult {
    r.file_checks
        .iter()
        .find(|c| c.check == name)
        .unwrap_or_else(|| panic!("no {name} in {}", r.to_text()))
}

#[test]
fn the_same_plugin_exported_twice_fails_unique_ids() {
    let r = suite("broken-duplicate");
    let c = file_check(&r, "unique_ids");
    assert!(c.failed(), "{}", r.to_text());
    assert!(
        c.reason
            .contains("`fixture.regulator.twice` is exported 2 times by this file"),
        "{}",
        c.reason
    );
    assert_eq!(r.verdict(), Verdict::Failed);
}

#[test]
fn an_id_of_the_standard_catalogue_fails_unique_ids_naming_the_installed_file() {
    let r = suite("broken-clash");
    let c = file_check(&r, "unique_ids");
    assert!(c.failed(), "{}", r.to_text());
    assert!(
        c.reason
            .contains("`seahelm.regulator.velocity_pid` clashes with the installed plugin")
            && c.reason.contains("libseahelm_control.so"),
        "{}",
        c.reason
    );
    // Everything else about it is fine.
    assert!(failing(&r).is_empty(), "{}", r.to_text());
    assert_eq!(r.verdict(), Verdict::Failed);
}

#[test]
fn a_role_export_mismatch_names_the_role_and_the_export() {
    let r = suite("broken-role-mismatch");
    assert!(
        failing(&r).contains("constructs_with_defaults"),
        "{}",
        r.to_text()
    );
    let why = reason(&r, "constructs_with_defaults");
    assert!(
        why.contains("declares role `reactive` (an avoidance plugin)")
            && why.contains("exported as a regulator plugin"),
        "{why}"
    );
}

#[test]
fn a_bare_file_name_is_a_file_in_the_current_folder_never_a_system_library() {
    let dir = common::folder_with(&[&support::fixture("pd-plugin")]);
    let pd = dir.path().join("libseahelm_fixture_pd.so");
    // A plugin file that happens to share a system library's name is still the file here.
    std::fs::copy(&pd, dir.path().join("libz.so.1")).unwrap();
    for name in ["libseahelm_fixture_pd.so", "libz.so.1"] {
        let o = common::seahelm_cmd(&["conformance", name, "--strictness", "1"])
            .current_dir(dir.path())
            .output()
            .unwrap();
        let out = common::stdout(&o);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{name}: {out}\n{}",
            common::stderr(&o)
        );
        assert!(out.contains("fixture.regulator.pd"), "{name}: {out}");
    }
    // A system library's name with no such file here is no such file, not the system's.
    let o = common::seahelm_cmd(&["conformance", "libm.so.6"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains("no such file"),
        "{}",
        common::stderr(&o)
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
    // The NaN also fails every other check that reads the pitch demand (a NaN never passes
    // a comparison); nothing unrelated fails.
    assert!(
        f.is_subset(&set(&[
            "finite_outputs",
            "non_finite_inputs",
            "guidance_respects_limits",
            "guidance_writes_own_plane"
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
    // The check that hung (the first one that calls `step`) failed; the suite did not wait
    // again for the others, and said so.
    let hung = p
        .check("no_tick_syscalls")
        .expect("no_tick_syscalls reported");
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
        abi.reason.contains("2.0.0") && abi.reason.contains(&seahelm::host::host_api_version()),
        "{}",
        abi.reason
    );
    assert!(r.plugins.is_empty());
    assert_eq!(r.verdict(), Verdict::Failed);
}

/// The suite on plugin `id` of the isolation fixture.
fn escaping_suite(id: &str) -> Report {
    let so = support::fixture("broken-escaping");
    support::probe();
    let opts = Options {
        seed: Some(SEED),
        strictness: support::STRICTNESS,
        seahelm: Some(support::seahelm_bin()),
        plugin: Some(id.to_string()),
        ..Options::default()
    };
    run_suite(&so, &opts)
}

/// A plugin that replaces its process with another program (`execve`) is caught by
/// `survives_isolation`: its sandboxed host is killed by SIGSYS, reported as the check's
/// failure with the signal, before any in-process call lets it replace the suite's child.
#[test]
fn an_exec_fails_survives_isolation_with_sigsys() {
    let r = escaping_suite("fixture.regulator.exec");
    let c = r.plugins[0]
        .check("survives_isolation")
        .unwrap_or_else(|| panic!("{}", r.to_text()));
    assert!(c.failed(), "{}", r.to_text());
    assert!(
        c.reason
            .contains("plugin host process killed by SIGSYS (signal 31)"),
        "{}",
        c.reason
    );
    assert_eq!(r.verdict(), Verdict::Failed);
}

/// A plugin that writes outside its scratch folder, connects over TCP and spawns a process
/// reports what happened as its output: isolated, every attempt is refused, so its outputs
/// differ from the in-process ones and `survives_isolation` fails, naming why.
#[test]
fn an_escaping_plugin_fails_survives_isolation() {
    let r = escaping_suite("fixture.regulator.escaping");
    // The in-process calls of the other checks did escape: the probe file of port 9 (the
    // default) is created in the system temporary folder.
    let _ = std::fs::remove_file(std::env::temp_dir().join("seahelm-escape-probe-9"));
    let c = r.plugins[0]
        .check("survives_isolation")
        .unwrap_or_else(|| panic!("{}", r.to_text()));
    assert!(c.failed(), "{}", r.to_text());
    assert!(
        c.reason.contains("gave another output than in-process")
            && c.reason.contains("something its sandbox refuses"),
        "{}",
        c.reason
    );
}

/// A well-behaved plugin survives isolation, bit for bit, under the complete sandbox.
#[test]
fn a_correct_plugin_survives_isolation_bit_for_bit() {
    let r = suite("pd-plugin");
    let c = r.plugins[0].check("survives_isolation").expect("reported");
    assert_eq!(
        c.outcome,
        seahelm::conformance::Outcome::Pass,
        "{}",
        r.to_text()
    );
    assert_eq!(
        c.reason,
        "20 calls in a sandboxed host process (no_new_privs enforced, seccomp enforced, \
         Landlock enforced), bit-identical to in-process"
    );
}
