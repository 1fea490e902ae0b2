//! The mission format: YAML read with serde-saphyr (exact line and column for every error,
//! bounded resources whatever the file holds), expanded into a [`Plan`] the helm runs, and
//! described by a JSON Schema (`seahelm schema mission`).
//!
//! Reading happens in three steps, each reporting `file:line:column`:
//! 1. [`spec`]: the file as written, every mapping denying unknown keys, units parsed;
//! 2. [`expand`]: subtrees inlined (cycles caught), parameters substituted, lawnmowers turned
//!    into tracks, defaults merged, positions converted to {n}, ranges checked;
//! 3. `seahelm check` adds what needs the vehicle and the plugins.
//!
//! Each node kind is one file of [`nodes`] and each health check one file of [`checks`]:
//! its YAML form, its numeric fields as data ([`fields::Field`]) and its expansion, with one
//! registration line that the mission's `NodeSpec`/`CheckSpec`, the schema and
//! `docs/REFERENCE.md` come from.

pub mod checks;
pub mod editor;
pub mod error;
pub mod expand;
pub mod fields;
pub mod geo;
pub mod nodes;
pub mod plan;
pub mod simulation;
pub mod spec;
pub mod units;

pub use error::MissionError;
pub use plan::Plan;
pub use spec::MissionFile;

use serde_saphyr::{Budget, DuplicateKeyPolicy, Location, Options};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest mission file accepted, bytes ([`seahelm_input::MISSION`]).
pub const MAX_FILE_BYTES: u64 = seahelm_input::MISSION.max_bytes;

/// A loaded, expanded mission.
#[derive(Debug, Clone)]
pub struct Mission {
    /// The file it was read from (as given).
    pub file: PathBuf,
    /// Its text, for error snippets.
    pub source: Arc<str>,
    /// The file as written.
    pub spec: MissionFile,
    /// The expanded mission the helm runs.
    pub plan: Plan,
}

/// serde-saphyr options: tight budgets against YAML bombs and deep nesting, duplicate keys
/// are errors.
fn options() -> Options {
    let mut budget = Budget::default();
    budget.max_depth = 96;
    budget.max_nodes = 200_000;
    budget.max_events = 400_000;
    budget.max_aliases = 1_000;
    budget.max_anchors = 1_000;
    budget.max_documents = 1;
    budget.max_total_scalar_bytes = MAX_FILE_BYTES as usize;
    budget.max_recorded_anchor_bytes = 1024 * 1024;
    let mut o = Options::default();
    o.budget = Some(budget);
    o.duplicate_keys = DuplicateKeyPolicy::Error;
    o.with_snippet = false;
    o
}

impl Mission {
    /// Reads, parses and expands a mission file. Never panics; every error is located.
    /// Only a regular file of at most [`MAX_FILE_BYTES`] is read ([`seahelm_input`]).
    pub fn load(path: &Path) -> Result<Mission, MissionError> {
        let text = seahelm_input::read_text(path, seahelm_input::MISSION).map_err(|e| {
            let at = match e {
                seahelm_input::InputError::Io(_) => (0, 0),
                // The whole file is at fault; point at its start.
                seahelm_input::InputError::NotRegular { .. }
                | seahelm_input::InputError::TooLarge { .. } => (1, 1),
                seahelm_input::InputError::NotUtf8 { line, column } => (line, column),
            };
            MissionError {
                file: path.to_path_buf(),
                line: at.0,
                column: at.1,
                message: format!("cannot read the mission: {e}"),
                code: e.code(),
                width: 0,
                source_text: None,
            }
        })?;
        Mission::from_str(&text, path)
    }

    /// Parses and expands mission text; `file` names it in errors.
    pub fn from_str(text: &str, file: &Path) -> Result<Mission, MissionError> {
        let source: Arc<str> = Arc::from(text);
        let spec: MissionFile = serde_saphyr::from_str_with_options(text, options())
            .map_err(|e| saphyr_error(file, &e).with_source(&source))?;
        let plan = expand::expand(file, &spec).map_err(|e| e.with_source(&source))?;
        Ok(Mission {
            file: file.to_path_buf(),
            source,
            spec,
            plan,
        })
    }

    /// The vehicle file: `vehicle:` ending in `.yaml`/`.yml` is a path relative to the mission
    /// file; otherwise `vehicles/<name>.yaml` is looked up in `extra_dirs` first, then in the
    /// mission's folder and each parent folder.
    pub fn vehicle_path(&self, extra_dirs: &[PathBuf]) -> Result<PathBuf, MissionError> {
        let v = &self.spec.vehicle;
        let name = v.value.trim();
        let here = self.file.parent().unwrap_or(Path::new("."));
        let err = |msg: String| {
            MissionError::new(&self.file, v.referenced, msg).with_source(&self.source)
        };
        if name.ends_with(".yaml") || name.ends_with(".yml") || name.contains('/') {
            let p = here.join(name);
            return if p.is_file() {
                Ok(p)
            } else {
                Err(err(format!("vehicle file `{}` not found", p.display()))
                    .with_code(error::codes::VEHICLE_NOT_FOUND))
            };
        }
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(err(format!(
                "`{name}` is not a vehicle name (letters, digits, - and _)"
            ))
            .with_code(error::codes::BAD_VEHICLE_NAME));
        }
        let file = format!("{name}.yaml");
        let mut tried = Vec::new();
        for d in extra_dirs {
            let p = d.join(&file);
            if p.is_file() {
                return Ok(p);
            }
            tried.push(p);
        }
        let start = if here.as_os_str().is_empty() {
            Path::new(".")
        } else {
            here
        };
        let mut dir = Some(start.canonicalize().unwrap_or_else(|_| start.to_path_buf()));
        while let Some(d) = dir {
            let p = d.join("vehicles").join(&file);
            if p.is_file() {
                return Ok(p);
            }
            tried.push(p);
            dir = d
                .parent()
                .map(Path::to_path_buf)
                .filter(|p| !p.as_os_str().is_empty());
        }
        // The vehicles that are there: every `*.yaml` beside the files looked for.
        let mut known: Vec<String> = Vec::new();
        for dir in tried.iter().filter_map(|p| p.parent()) {
            let Ok(entries) = std::fs::read_dir(dir) else {
                continue;
            };
            known.extend(entries.filter_map(|e| {
                let p = e.ok()?.path();
                (p.extension()? == "yaml").then(|| p.file_stem()?.to_str().map(String::from))?
            }));
        }
        known.sort_unstable();
        known.dedup();
        Err(err(format!(
            "no vehicle `{name}`: looked for {}{}",
            tried
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            seahelm_common::suggest::did_you_mean(name, known.iter().map(String::as_str)),
        ))
        .with_code(error::codes::VEHICLE_NOT_FOUND))
    }
}

/// A serde-saphyr error as a located [`MissionError`].
fn saphyr_error(file: &Path, e: &serde_saphyr::Error) -> MissionError {
    let at = e.location().unwrap_or(Location::UNKNOWN);
    let mut message = e.without_snippet().to_string();
    // serde-saphyr appends "at line L column C"; the location is already in front.
    if let Some(i) = message.rfind(" at line ") {
        message.truncate(i);
    }
    MissionError::new(file, at, message).with_code(error::codes::yaml(e))
}

/// The JSON Schema (draft-07) of mission files: the types of [`spec`] as schemars derives
/// them, then, as transforms of the generator, no `"default": null`, the ranges and
/// defaults of [`fields`] and what editors need ([`editor`]).
pub fn schema() -> serde_json::Value {
    use seahelm_common::schema::{on_value, NoNullDefaults};
    let generator = schemars::generate::SchemaSettings::draft07()
        .with_transform(NoNullDefaults)
        .with_transform(on_value(fields::annotate))
        .with_transform(on_value(editor::annotate))
        .into_generator();
    generator.into_root_schema_for::<MissionFile>().to_value()
}

#[cfg(test)]
mod tests;
