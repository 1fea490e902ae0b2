//! What the suite found: one result per check and plugin, as text for a terminal or JSON.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What the suite concluded about a plugin file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Every check of every plugin passed.
    Passed,
    /// A check failed: not fit to fly.
    Failed,
    /// The file could not be tested (not found, not a plugin, no such plugin in it).
    BadInput,
}

/// The verdict of one check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Pass,
    Fail,
    /// Failed, but at this strictness the check only warns (the time budget below 5).
    Advisory,
    /// Not run: not applicable to this plugin, below the strictness, or impossible here
    /// (the reason says which).
    Skip,
}

impl Outcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Pass => "pass",
            Outcome::Fail => "FAIL",
            Outcome::Advisory => "advisory",
            Outcome::Skip => "skip",
        }
    }
}

/// One check on one plugin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// The check's name, as listed in docs/CONFORMANCE.md.
    pub check: String,
    pub outcome: Outcome,
    /// Why, in one or a few lines: the first counter-example, the measured value.
    pub reason: String,
    /// Captured output of a crashed child (signal report and backtrace), when there is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub details: Option<String>,
}

impl CheckResult {
    pub fn new(check: &str, outcome: Outcome, reason: impl Into<String>) -> CheckResult {
        CheckResult {
            check: check.to_string(),
            outcome,
            reason: reason.into(),
            details: None,
        }
    }

    pub fn pass(check: &str, reason: impl Into<String>) -> CheckResult {
        CheckResult::new(check, Outcome::Pass, reason)
    }

    pub fn fail(check: &str, reason: impl Into<String>) -> CheckResult {
        CheckResult::new(check, Outcome::Fail, reason)
    }

    pub fn skip(check: &str, reason: impl Into<String>) -> CheckResult {
        CheckResult::new(check, Outcome::Skip, reason)
    }

    pub fn failed(&self) -> bool {
        self.outcome == Outcome::Fail
    }
}

/// Every check on one plugin of the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PluginReport {
    pub id: String,
    /// Kind and role as the plugin declares them ("guidance", "horizontal").
    pub kind: String,
    pub role: String,
    pub version: String,
    pub checks: Vec<CheckResult>,
}

impl PluginReport {
    pub fn passed(&self) -> bool {
        !self.checks.iter().any(CheckResult::failed)
    }

    /// The result of check `name`, if it was reported.
    pub fn check(&self, name: &str) -> Option<&CheckResult> {
        self.checks.iter().find(|c| c.check == name)
    }
}

/// The outcome of `seahelm conformance FILE`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub file: PathBuf,
    /// The seed every random input came from: `--seed` reproduces the run.
    pub seed: u64,
    pub strictness: u8,
    /// The plugin API version the file was built against, when it could be read.
    pub api_version: Option<String>,
    /// Set when the suite could not run at all: the file is missing, is not a Seahelm
    /// plugin, or `--plugin` names an id the file does not export (exit status 2).
    pub input_error: Option<String>,
    /// Checks on the file as a whole (`abi`).
    pub file_checks: Vec<CheckResult>,
    pub plugins: Vec<PluginReport>,
}

impl Report {
    /// True when no check failed and the suite could run.
    pub fn passed(&self) -> bool {
        self.input_error.is_none()
            && !self.file_checks.iter().any(CheckResult::failed)
            && self.plugins.iter().all(PluginReport::passed)
    }

    /// The suite's verdict: the command line turns it into the exit status (0 passed,
    /// 1 a check failed, 2 bad input).
    pub fn verdict(&self) -> Verdict {
        if self.input_error.is_some() {
            Verdict::BadInput
        } else if self.passed() {
            Verdict::Passed
        } else {
            Verdict::Failed
        }
    }

    /// The report of plugin `id`.
    pub fn plugin(&self, id: &str) -> Option<&PluginReport> {
        self.plugins.iter().find(|p| p.id == id)
    }

    /// Every failed check, as (plugin id or "file", check).
    pub fn failures(&self) -> Vec<(&str, &CheckResult)> {
        let file = self
            .file_checks
            .iter()
            .filter(|c| c.failed())
            .map(|c| ("file", c));
        let plugins = self.plugins.iter().flat_map(|p| {
            p.checks
                .iter()
                .filter(|c| c.failed())
                .map(|c| (p.id.as_str(), c))
        });
        file.chain(plugins).collect()
    }

    /// The report for a terminal.
    pub fn to_text(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "seahelm conformance {}  (seed {}, strictness {}{})",
            self.file.display(),
            self.seed,
            self.strictness,
            self.api_version
                .as_deref()
                .map_or(String::new(), |v| format!(", plugin API {v}"))
        );
        if let Some(e) = &self.input_error {
            let _ = writeln!(s, "error: {e}");
            return s;
        }
        for c in &self.file_checks {
            write_check(&mut s, c);
        }
        for p in &self.plugins {
            let _ = writeln!(s, "\n{}  {}/{}  v{}", p.id, p.kind, p.role, p.version);
            for c in &p.checks {
                write_check(&mut s, c);
            }
        }
        let failed = self.failures().len();
        let _ = writeln!(
            s,
            "\n{}: {} plugin(s), {} failed check(s); reproduce with --seed {} --strictness {}",
            if failed == 0 { "PASS" } else { "FAIL" },
            self.plugins.len(),
            failed,
            self.seed,
            self.strictness
        );
        s
    }
}

fn write_check(s: &mut String, c: &CheckResult) {
    use std::fmt::Write;
    let _ = writeln!(
        s,
        "  [{:>8}] {:<36} {}",
        c.outcome.as_str(),
        c.check,
        c.reason
    );
    if let Some(d) = &c.details {
        for line in d.lines().take(60) {
            let _ = writeln!(s, "             | {line}");
        }
    }
}
