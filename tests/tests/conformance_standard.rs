//! Every plugin file in the default catalogue (`seahelm plugins --json`) passes
//! `seahelm conformance`, and the catalogue holds the standard plugins
//! only: no fixture lands where the executive looks by default.
//!
//! Needs the README's build first (`cargo build --release --workspace`), which puts the
//! standard plugins beside `seahelm` in target/<profile>.

mod common;
mod conformance_support;

use conformance_support as support;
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

#[test]
fn every_standard_plugin_file_passes_conformance() {
    let files: BTreeSet<String> = catalogue()
        .iter()
        .filter_map(|p| p["file"].as_str().map(str::to_string))
        .collect();
    assert!(!files.is_empty());
    support::probe();
    let mut failed = Vec::new();
    for f in &files {
        // A fresh seed each run (printed in the report): a failure names the seed to reproduce.
        let out = support::seahelm(&["conformance", f, "--json"]);
        let report: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
            panic!("{f}: no JSON report ({e}): {}", support::text(&out.stderr))
        });
        assert!(report["seed"].is_u64(), "the report carries its seed");
        let seed = &report["seed"];
        if let Some(abi) = report["file_checks"].as_array().and_then(|c| c.first()) {
            assert_eq!(abi["outcome"], "pass", "{f}: {abi}");
        }
        for p in report["plugins"].as_array().into_iter().flatten() {
            let id = p["id"].as_str().unwrap_or("");
            for c in p["checks"].as_array().into_iter().flatten() {
                let name = c["check"].as_str().unwrap_or("");
                if c["outcome"].as_str() == Some("fail") {
                    failed.push(format!("{id} {name} (seed {seed}): {}", c["reason"]));
                }
            }
        }
        assert_ne!(
            out.status.code(),
            Some(2),
            "{f}: bad input: {}",
            support::text(&out.stderr)
        );
    }
    assert!(
        failed.is_empty(),
        "standard plugin files failing conformance:\n{}",
        failed.join("\n")
    );
}
