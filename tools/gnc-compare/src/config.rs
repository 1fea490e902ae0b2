//! The comparison's configuration (docs/gnc-compare.yaml): scenarios, variants as patches on
//! the vehicle and mission files, which variants fly on which scenario, and the offline
//! allocation-under-saturation trial. Paths are relative to the configuration file.

use crate::patch::Patch;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Simulator seed of every flight.
    pub seed: u64,
    pub scenarios: Vec<Scenario>,
    pub variants: Vec<Variant>,
    /// Table rows: each scenario with the variants flown on it, in this order.
    pub runs: Vec<Run>,
    pub allocation_saturation: Option<Saturation>,
}

/// A mission to fly, optionally with another vehicle file and patches of its own.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    /// Mission file.
    pub mission: PathBuf,
    /// Vehicle file instead of the one the mission names.
    pub vehicle: Option<PathBuf>,
    /// Patches on the mission that make this scenario (applied before the variant's).
    #[serde(default)]
    pub mission_patches: Vec<Patch>,
}

/// A choice of plugins and parameters: patches on the vehicle file and on the mission file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    pub name: String,
    /// One line for the doc.
    pub description: String,
    #[serde(default)]
    pub vehicle: Vec<Patch>,
    #[serde(default)]
    pub mission: Vec<Patch>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    pub scenario: String,
    pub variants: Vec<String>,
}

/// The offline trial of `seahelm_testkit::allocation::saturation_trial`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Saturation {
    /// Seed of the demand generator; one generator runs through the geometries in order.
    pub seed: u64,
    /// Demands per geometry.
    pub demands: usize,
    /// `ah1`, `autosub5` (seahelm_testkit::allocation::GEOMETRIES).
    pub geometries: Vec<String>,
    /// Allocation plugins, each with its parameters.
    pub solvers: Vec<Solver>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    pub plugin: String,
    #[serde(default)]
    pub params: serde_json::Value,
}

/// A configuration error, located in the file when the place is known.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    pub file: PathBuf,
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file.display(),
                self.line,
                self.column,
                self.message
            )
        } else {
            write!(f, "{}: {}", self.file.display(), self.message)
        }
    }
}

/// The loaded configuration, with its file and text for locating later errors.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub config: Config,
    pub file: PathBuf,
    pub text: String,
}

/// The comparison's configuration file (`docs/gnc-compare.yaml` is a few kB).
pub const CONFIG: seahelm::input::Cap = seahelm::input::Cap {
    what: "comparison configuration",
    max_bytes: 1024 * 1024,
    why: "the shipped configuration is a few kilobytes",
};

/// The document whose tables the comparison regenerates (docs/GNC.md is tens of kB).
pub const DOC: seahelm::input::Cap = seahelm::input::Cap {
    what: "comparison document",
    max_bytes: 4 * 1024 * 1024,
    why: "docs/GNC.md is tens of kilobytes",
};

impl Loaded {
    /// Reads, parses and checks a configuration file.
    pub fn load(file: &Path) -> Result<Loaded, ConfigError> {
        let text = seahelm::input::read_text(file, CONFIG).map_err(|e| ConfigError {
            file: file.to_path_buf(),
            line: 0,
            column: 0,
            message: format!("cannot read the configuration: {e}"),
        })?;
        Loaded::from_str(&text, file)
    }

    /// Parses and checks configuration text; `file` names it in errors and anchors paths.
    pub fn from_str(text: &str, file: &Path) -> Result<Loaded, ConfigError> {
        let config: Config = serde_saphyr::from_str(text).map_err(|e| {
            let (line, column) = e
                .location()
                .map(|l| (l.line() as usize, l.column() as usize))
                .unwrap_or((0, 0));
            let mut message = e.without_snippet().to_string();
            if let Some(i) = message.rfind(" at line ") {
                message.truncate(i);
            }
            ConfigError {
                file: file.to_path_buf(),
                line,
                column,
                message,
            }
        })?;
        let l = Loaded {
            config,
            file: file.to_path_buf(),
            text: text.to_string(),
        };
        l.check()?;
        Ok(l)
    }

    /// A path of the configuration, relative to its folder.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        self.file.parent().unwrap_or(Path::new(".")).join(p)
    }

    /// An error located at the first occurrence of `needle` in the file (at its start when
    /// it does not occur).
    pub fn error_at(&self, needle: &str, message: impl Into<String>) -> ConfigError {
        let (line, column) = self
            .text
            .find(needle)
            .map(|i| {
                let before = &self.text[..i];
                let line = before.matches('\n').count() + 1;
                let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                (line, column)
            })
            .unwrap_or((1, 1));
        ConfigError {
            file: self.file.clone(),
            line,
            column,
            message: message.into(),
        }
    }

    pub fn scenario(&self, name: &str) -> Option<&Scenario> {
        self.config.scenarios.iter().find(|s| s.name == name)
    }

    pub fn variant(&self, name: &str) -> Option<&Variant> {
        self.config.variants.iter().find(|v| v.name == name)
    }

    /// The table rows, (scenario, variant), in order.
    pub fn rows(&self) -> Vec<(&Scenario, &Variant)> {
        let mut out = Vec::new();
        for r in &self.config.runs {
            for v in &r.variants {
                if let (Some(s), Some(v)) = (self.scenario(&r.scenario), self.variant(v)) {
                    out.push((s, v));
                }
            }
        }
        out
    }

    /// Names unique, every reference known, every file present, geometries known.
    fn check(&self) -> Result<(), ConfigError> {
        let c = &self.config;
        let mut seen: Vec<&str> = Vec::new();
        for s in &c.scenarios {
            if seen.contains(&s.name.as_str()) {
                return Err(self.error_at(
                    &format!("name: {}", s.name),
                    format!("scenario `{}` is defined twice", s.name),
                ));
            }
            seen.push(&s.name);
            for f in std::iter::once(&s.mission).chain(s.vehicle.as_ref()) {
                if !self.resolve(f).is_file() {
                    return Err(self.error_at(
                        &f.display().to_string(),
                        format!(
                            "scenario `{}`: file {} not found",
                            s.name,
                            self.resolve(f).display()
                        ),
                    ));
                }
            }
        }
        let mut seen: Vec<&str> = Vec::new();
        for v in &c.variants {
            if seen.contains(&v.name.as_str()) {
                return Err(self.error_at(
                    &format!("name: {}", v.name),
                    format!("variant `{}` is defined twice", v.name),
                ));
            }
            seen.push(&v.name);
        }
        let mut rows: Vec<(&str, &str)> = Vec::new();
        for r in &c.runs {
            if self.scenario(&r.scenario).is_none() {
                return Err(self.error_at(
                    &format!("scenario: {}", r.scenario),
                    format!(
                        "runs: unknown scenario `{}`; the scenarios are: {}",
                        r.scenario,
                        names(c.scenarios.iter().map(|s| s.name.as_str()))
                    ),
                ));
            }
            if r.variants.is_empty() {
                return Err(self.error_at(
                    &format!("scenario: {}", r.scenario),
                    format!("runs: scenario `{}` has no variants", r.scenario),
                ));
            }
            for v in &r.variants {
                if self.variant(v).is_none() {
                    return Err(self.error_at(
                        v,
                        format!(
                            "runs: scenario `{}`: unknown variant `{v}`; the variants are: {}",
                            r.scenario,
                            names(c.variants.iter().map(|v| v.name.as_str()))
                        ),
                    ));
                }
                if rows.contains(&(r.scenario.as_str(), v.as_str())) {
                    return Err(
                        self.error_at(v, format!("runs: `{}` × `{v}` is listed twice", r.scenario))
                    );
                }
                rows.push((&r.scenario, v));
            }
        }
        if let Some(s) = &c.allocation_saturation {
            for g in &s.geometries {
                if !seahelm_testkit::allocation::GEOMETRIES.contains(&g.as_str()) {
                    return Err(self.error_at(
                        g,
                        format!(
                            "allocation_saturation: unknown geometry `{g}`; known: {}",
                            names(seahelm_testkit::allocation::GEOMETRIES.iter().copied())
                        ),
                    ));
                }
            }
            if s.demands == 0 {
                return Err(self.error_at(
                    "demands:",
                    "allocation_saturation: demands must be at least 1",
                ));
            }
        }
        Ok(())
    }
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    it.map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}
