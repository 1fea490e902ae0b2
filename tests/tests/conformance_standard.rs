//! Every plugin file in the default catalogue (`seahelm plugins --json`) passes every check
//! of `seahelm conformance` that concerns it: a skip counts as a pass only where it is listed
//! with its reason. The catalogue holds the standard plugins only: no fixture lands where the
//! executive looks by default.
//!
//! Needs the README's build first (`cargo build --release --workspace`), which puts the
//! standard plugins beside `seahelm` in target/<profile>.

mod common;
mod conformance_support;

use conformance_support as support;
use seahelm::conformance::{CHECKS, LINK_CHECKS};
use seahelm_plugin_api::PluginRole;
use serde_json::Value;
use std::collections::BTreeSet;

fn catalogue() -> Vec<Value> {
    let out = support::seahelm(&["plugins", "--json"]);
    assert!(out.status.success(), "{}", support::text(&out.stderr));
    serde_json::from_slice::<Value>(&out.stdout)
        .expect("plugins --json prints JSON")
        .as_array()
        .cloned()
        .expect("a JSON list")
}

#[test]
fn the_default_catalogue_holds_standard_plugins_only() {
    let list = catalogue();
    assert!(
        !list.is_empty(),
        "no standard plugins beside {}",
        support::seahelm_bin().display()
    );
    for p in &list {
        let id = p["id"].as_str().unwrap_or("");
        assert!(
            id.starts_with("seahelm."),
            "non-standard plugin `{id}` in the default catalogue: {p}"
        );
        let file = p["file"].as_str().unwrap_or("");
        assert!(
            !file.contains("fixtures"),
            "a fixture in the default catalogue: {file}"
        );
    }
}

/// The checks a standard plugin may skip, and why they cannot apply to it. Every other check
/// must pass (the time budget: pass, or advisory with its figures, see
/// [`support::STRICTNESS`]).
const MAY_SKIP: &[support::MaySkip] = &[(
    "seahelm.guidance.horizontal_disabled",
    &["guidance_heading_along_track", "guidance_range_to_go_falls"],
    "a disabled mode writes no set-points and no feedback: there is no course to hold nor a \
     range to go to judge",
)];

/// The plugin role a report names by its kind and role strings.
fn role_of(kind: &str, role: &str) -> PluginRole {
    PluginRole::from_name(role)
        .filter(|r| r.kind().as_str() == kind)
        .unwrap_or_else(|| panic!("no plugin role {kind}/{role}"))
}

#[test]
fn every_standard_plugin_file_passes_every_conformance_check() {
    let list = catalogue();
    let files: BTreeSet<String> = list
        .iter()
        .filter_map(|p| p["file"].as_str().map(str::to_string))
        .collect();
    assert!(!files.is_empty());
    support::probe();
    let strictness = support::STRICTNESS.to_string();
    let mut problems = Vec::new();
    let mut plugins = 0;
    for f in &files {
        // A fresh seed each run (printed in the report): a failure names the seed to reproduce.
        let out = support::seahelm(&["conformance", f, "--json", "--strictness", &strictness]);
        let report: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
            panic!("{f}: no JSON report ({e}): {}", support::text(&out.stderr))
        });
        assert!(report["seed"].is_u64(), "the report carries its seed");
        assert_eq!(report["strictness"], support::STRICTNESS, "{f}");
        assert!(
            !report["file_checks"].as_array().is_none_or(Vec::is_empty),
            "{f}: no file checks"
        );
        // Every check that concerns the plugin is in its report, in the suite's order: none
        // can go missing and so pass unseen.
        for p in report["plugins"].as_array().into_iter().flatten() {
            plugins += 1;
            let want: Vec<&str> = if p["kind"] == "link" {
                LINK_CHECKS.to_vec()
            } else {
                let role = role_of(
                    p["kind"].as_str().unwrap_or(""),
                    p["role"].as_str().unwrap_or(""),
                );
                CHECKS
                    .iter()
                    .filter(|c| c.applies_to(role))
                    .map(|c| c.name)
                    .collect()
            };
            let got: Vec<&str> = p["checks"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|c| c["check"].as_str())
                .collect();
            assert_eq!(got, want, "{f}: {} reports other checks", p["id"]);
        }
        // The exit status agrees with the verdicts: 1 exactly when a check failed.
        let any_failed = report["file_checks"]
            .as_array()
            .into_iter()
            .flatten()
            .chain(
                report["plugins"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .flat_map(|p| p["checks"].as_array().into_iter().flatten()),
            )
            .any(|c| c["outcome"] == "fail");
        assert_eq!(
            out.status.code(),
            Some(i32::from(any_failed)),
            "{f}: {}",
            support::text(&out.stderr)
        );
        problems.extend(support::report_problems(f, &report, MAY_SKIP));
    }
    assert_eq!(
        plugins,
        list.len(),
        "every plugin of the catalogue was judged"
    );
    assert!(
        problems.is_empty(),
        "standard plugins short of passing every check:\n{}",
        problems.join("\n")
    );
}
