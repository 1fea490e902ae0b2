//! The error codes `seahelm check --json` prints and the table of them in docs/MISSIONS.md
//! ("Checking in CI") name the same codes: every code the sources define is documented, and
//! every documented code is defined.

mod common;

use std::collections::BTreeSet;

/// The files that define codes: each kind of error's `code()` and the checks' constants.
const SOURCES: &[&str] = &[
    "input/src/lib.rs",
    "vehicle-model/src/error.rs",
    "host/src/error.rs",
    "chain/src/build.rs",
    "mission/src/error.rs",
    "flight/src/preflight.rs",
    "sim/src/scenario.rs",
    "seahelm/src/cli/check.rs",
];

const AREAS: &[&str] = &[
    "read",
    "yaml",
    "mission",
    "vehicle",
    "preflight",
    "plugin",
    "chain",
    "simulation",
];

/// `area.kind` in snake_case, of a known area.
fn is_code(s: &str) -> bool {
    s.split_once('.').is_some_and(|(area, kind)| {
        AREAS.contains(&area)
            && !kind.is_empty()
            && kind.chars().all(|c| c.is_ascii_lowercase() || c == '_')
    })
}

/// The string literals on the lines that define a code: a match arm (`=> "…"`) or a
/// `&str` constant (`: &str = "…"`).
fn defined() -> BTreeSet<String> {
    let mut codes = BTreeSet::new();
    for file in SOURCES {
        let text = std::fs::read_to_string(common::root().join(file)).expect("a source file");
        for line in text.lines() {
            for marker in ["=> \"", ": &str = \""] {
                if let Some((_, rest)) = line.split_once(marker) {
                    if let Some((lit, _)) = rest.split_once('"') {
                        if is_code(lit) {
                            codes.insert(lit.to_string());
                        }
                    }
                }
            }
        }
    }
    codes
}

/// The codes in backticks in the first column of the table under "## Checking in CI".
fn documented() -> BTreeSet<String> {
    let doc =
        std::fs::read_to_string(common::root().join("docs/MISSIONS.md")).expect("MISSIONS.md");
    let section = doc
        .split("## Checking in CI")
        .nth(1)
        .and_then(|s| s.split("\n## ").next())
        .expect("docs/MISSIONS.md has a section \"Checking in CI\"");
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .filter_map(|l| l.split('|').nth(1))
        .flat_map(|cell| cell.split('`').skip(1).step_by(2).map(String::from))
        .filter(|c| is_code(c))
        .collect()
}

#[test]
fn every_error_code_is_documented_and_every_documented_code_exists() {
    let defined = defined();
    let documented = documented();
    // The codes of each area at least: a parser that found nothing would pass vacuously.
    assert!(defined.len() >= 40, "{defined:?}");
    for area in AREAS {
        assert!(
            defined.iter().any(|c| c.starts_with(&format!("{area}."))),
            "no code of `{area}` found in the sources"
        );
    }
    let undocumented: Vec<_> = defined.difference(&documented).collect();
    let unknown: Vec<_> = documented.difference(&defined).collect();
    assert!(
        undocumented.is_empty(),
        "codes missing from docs/MISSIONS.md: {undocumented:?}"
    );
    assert!(
        unknown.is_empty(),
        "docs/MISSIONS.md documents codes nothing defines: {unknown:?}"
    );
}
