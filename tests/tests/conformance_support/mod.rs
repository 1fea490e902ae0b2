//! Helpers for the conformance tests: the workspace's build folder, the `seahelm` binary and
//! the allocation probe built by `cargo build --workspace`, and the fixture plugins, built
//! here into `target/fixtures` (never where the executive looks for plugins by default).

#![allow(dead_code)] // each test file uses a different subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

// The workspace root and the fixture builder are the loader tests' own (tests/common).
#[allow(unused_imports)] // each test file uses a different subset
pub use super::common::{fixture, root};

/// target/<profile> of this test run (the test executable is in target/<profile>/deps).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows its own path");
    exe.parent()
        .and_then(Path::parent)
        .expect("the test executable is in target/<profile>/deps")
        .to_path_buf()
}

fn built(name: &str) -> PathBuf {
    let p = profile_dir().join(name);
    assert!(
        p.is_file(),
        "{} is missing: build the workspace first, as the README says \
         (`cargo build --release --workspace && cargo test --release --workspace`)",
        p.display()
    );
    p
}

/// The `seahelm` binary of this profile.
pub fn seahelm_bin() -> PathBuf {
    built("seahelm")
}

/// The allocation probe of this profile (tools/alloc-probe).
pub fn probe() -> PathBuf {
    built("libseahelm_alloc_probe.so")
}

/// `seahelm ARGS` without the caller's plugin path or log settings.
pub fn seahelm(args: &[&str]) -> Output {
    Command::new(seahelm_bin())
        .args(args)
        .env_remove("SEAHELM_PLUGIN_PATH")
        .env_remove("SEAHELM_ALLOC_PROBE")
        .env_remove("RUST_LOG")
        .output()
        .expect("seahelm runs")
}

pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A scratch folder under target/ (removed first if it exists), mode 0700.
pub fn scratch(name: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = root().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder can be made");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700))
        .expect("the scratch folder's mode can be set");
    dir
}

/// The strictness at which the tests require a plugin to pass everything: from 3 every
/// check runs, and below 5 the time budget is advisory. Wall time on a shared, loaded
/// machine (and in a debug build) says nothing about the plugin, so no test may fail on it;
/// `time_budget` must still run and report its figures ([`time_budget_problem`]).
pub const STRICTNESS: u8 = 4;

/// What is wrong with a `time_budget` result that is not a pass: nothing when it is
/// advisory and reports its percentiles over a real sample, else why.
pub fn time_budget_problem(outcome: &str, reason: &str) -> Option<String> {
    let calls = reason
        .split_once(" over ")
        .and_then(|(_, r)| r.split_whitespace().next())
        .and_then(|n| n.parse::<u64>().ok())
        .unwrap_or(0);
    let figures = reason.contains("p50 ") && reason.contains("p99 ") && calls >= 100;
    match outcome {
        "pass" | "advisory" if figures => None,
        "pass" | "advisory" => Some(format!("time_budget reported no figures: {reason}")),
        other => Some(format!("time_budget {other}: {reason}")),
    }
}

/// A check a plugin may skip: (plugin id, checks, why the checks cannot apply to it).
pub type MaySkip<'a> = (&'a str, &'a [&'a str], &'a str);

/// Everything short of a full pass in a `seahelm conformance --json` report: a check that
/// failed, a skip not listed in `may_skip` (or a listed one that no longer skips), a time
/// budget without figures, an abi check that did not pass.
pub fn report_problems(
    file: &str,
    report: &serde_json::Value,
    may_skip: &[MaySkip],
) -> Vec<String> {
    let mut problems = Vec::new();
    let seed = &report["seed"];
    for c in report["file_checks"].as_array().into_iter().flatten() {
        if c["outcome"] != "pass" {
            problems.push(format!(
                "{file}: {} {} (seed {seed}): {}",
                c["check"], c["outcome"], c["reason"]
            ));
        }
    }
    for p in report["plugins"].as_array().into_iter().flatten() {
        let id = p["id"].as_str().unwrap_or("");
        for c in p["checks"].as_array().into_iter().flatten() {
            let name = c["check"].as_str().unwrap_or("");
            let outcome = c["outcome"].as_str().unwrap_or("");
            let reason = c["reason"].as_str().unwrap_or("");
            let listed = may_skip
                .iter()
                .any(|(pid, checks, _)| *pid == id && checks.contains(&name));
            let problem = match (name, outcome) {
                ("time_budget", _) => time_budget_problem(outcome, reason),
                (_, "skip") if listed && reason.starts_with("not applicable") => None,
                (_, "pass") if !listed => None,
                (_, "pass") => {
                    Some("passes now: take it off the list of checks that may skip".into())
                }
                _ => Some(format!("{outcome}: {reason}")),
            };
            if let Some(why) = problem {
                problems.push(format!("{id} {name} (seed {seed}): {why}"));
            }
        }
    }
    problems
}
