//! A campaign file read and checked: every error names `file:line:column` and what was
//! expected (the mission's [`MissionError`], with its snippet), and every run's patches are
//! applied once to the mission and vehicle files before anything flies, so that a misspelt
//! path is an error at the line of that path.

use crate::patch::{self, Patch};
use crate::spec::{CampaignFile, NormalSpec, SeedRule, Target, VariationSpec};
use crate::variant::{self, Variant};
use seahelm_mission::{Mission, MissionError};
use serde_json::Value;
use serde_saphyr::{Budget, DuplicateKeyPolicy, Location, Options, Spanned};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A run's wall-clock limit when the file gives none, s.
pub const DEFAULT_TIMEOUT_S: f64 = 600.0;

/// Names the results table uses for its own columns; no parameter may take one.
pub const RESERVED: &[&str] = &["index", "seed", "outcome", "exit", "wall_time_s"];

/// The code of every error in a campaign file (`seahelm campaign` exits 2 on it).
pub const CAMPAIGN_INVALID: &str = "campaign.invalid";

/// Where a variation's value comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Entry `i mod len`, or, on a matrix axis, the axis's digit of the cell.
    Values(Vec<Value>),
    /// Uniform in [lo, hi).
    Uniform { lo: f64, hi: f64 },
    /// mean + sd·z, clamped to [min, max].
    Normal {
        mean: f64,
        sd: f64,
        min: Option<f64>,
        max: Option<f64>,
    },
    /// One entry, drawn with equal probability.
    Choice(Vec<Value>),
}

/// The type of a parameter's column in the results table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// Every value it can take is a number.
    Number,
    /// Every value is a string.
    Text,
    /// Mixed or structured values, written as JSON text.
    Json,
}

/// One checked variation.
#[derive(Debug, Clone)]
pub struct Variation {
    pub name: String,
    pub target: Target,
    pub path: String,
    pub create: bool,
    pub unit: Option<String>,
    pub source: Source,
    /// Its place in the matrix (index into [`Campaign::axes`]), if it is an axis.
    pub axis: Option<usize>,
    /// Where `path:` is written, for errors of the patch.
    pub path_at: Location,
    /// Where the variation starts.
    pub at: Location,
}

impl Variation {
    pub fn column_type(&self) -> ColumnType {
        let of = |vs: &[Value]| {
            if vs.iter().all(Value::is_number) {
                ColumnType::Number
            } else if vs.iter().all(Value::is_string) {
                ColumnType::Text
            } else {
                ColumnType::Json
            }
        };
        match &self.source {
            Source::Uniform { .. } | Source::Normal { .. } => ColumnType::Number,
            Source::Values(v) | Source::Choice(v) => of(v),
        }
    }
}

/// A campaign file, read, parsed and checked.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The campaign file, as given.
    pub file: PathBuf,
    pub source: Arc<str>,
    pub spec: CampaignFile,
    /// SHA-256 of the campaign file's bytes, hex.
    pub hash: String,
    /// The mission file, resolved against the campaign file's folder.
    pub mission: PathBuf,
    /// The vehicle file the campaign names, resolved likewise.
    pub vehicle: Option<PathBuf>,
    /// Number of runs.
    pub runs: u64,
    pub seed: u64,
    pub timeout_s: f64,
    pub per_run_seed: bool,
    pub variations: Vec<Variation>,
    /// The matrix's axes, as indices into `variations`, slowest first.
    pub axes: Vec<usize>,
    /// The `pair` axis: its position in `axes`.
    pub pair: Option<usize>,
}

/// The YAML reader's options: the mission's budgets, duplicate keys are errors.
fn options() -> Options {
    let mut budget = Budget::default();
    budget.max_depth = 64;
    budget.max_nodes = 100_000;
    budget.max_events = 200_000;
    budget.max_aliases = 100;
    budget.max_anchors = 100;
    budget.max_documents = 1;
    budget.max_total_scalar_bytes = seahelm_input::CAMPAIGN.max_bytes as usize;
    let mut o = Options::default();
    o.budget = Some(budget);
    o.duplicate_keys = DuplicateKeyPolicy::Error;
    o.with_snippet = false;
    o
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Campaign {
    /// Reads, parses and checks a campaign file, including every run's patches on the
    /// mission and vehicle files. Never panics; every error is located.
    pub fn load(file: &Path) -> Result<Campaign, MissionError> {
        let text = read_campaign(file)?;
        Campaign::checked(&text, file)
    }

    /// [`Campaign::from_str`], then every run's patches tried on the mission and vehicle
    /// files, and run 0's patched mission parsed.
    pub fn checked(text: &str, file: &Path) -> Result<Campaign, MissionError> {
        let c = Campaign::from_str(text, file)?;
        c.check_patches()?;
        Ok(c)
    }

    /// Reads and parses a campaign file without opening the mission: what a run's child
    /// does, the campaign having been checked whole before it started.
    pub fn read(file: &Path) -> Result<Campaign, MissionError> {
        let text = read_campaign(file)?;
        Campaign::from_str(&text, file)
    }

    /// Parses and checks campaign text (`file` names it in errors and anchors its paths),
    /// without opening the mission or the vehicle file.
    pub fn from_str(text: &str, file: &Path) -> Result<Campaign, MissionError> {
        let source: Arc<str> = Arc::from(text);
        let spec: CampaignFile =
            serde_saphyr::from_str_with_options(text, options()).map_err(|e| {
                let at = e.location().unwrap_or(Location::UNKNOWN);
                let mut message = e.without_snippet().to_string();
                if let Some(i) = message.rfind(" at line ") {
                    message.truncate(i);
                }
                MissionError::new(file, at, message)
                    .with_code(seahelm_mission::error::codes::yaml(&e))
                    .with_source(&source)
            })?;
        let err = |at: Location, msg: String| {
            MissionError::new(file, at, msg)
                .with_code(CAMPAIGN_INVALID)
                .with_source(&source)
        };
        let here = file.parent().unwrap_or(Path::new("."));
        let mission = here.join(&spec.mission.value);
        if !mission.is_file() {
            return Err(err(
                spec.mission.referenced,
                format!("mission file `{}` not found", mission.display()),
            ));
        }
        let vehicle = match &spec.vehicle {
            Some(v) => {
                let p = here.join(&v.value);
                if !p.is_file() {
                    return Err(err(
                        v.referenced,
                        format!("vehicle file `{}` not found", p.display()),
                    ));
                }
                Some(p)
            }
            None => None,
        };
        let timeout_s = match &spec.timeout_s {
            Some(t) if !(t.value.is_finite() && t.value > 0.0) => {
                return Err(err(
                    t.referenced,
                    format!(
                        "timeout_s must be a positive number of seconds, not {}",
                        t.value
                    ),
                ))
            }
            Some(t) => t.value,
            None => DEFAULT_TIMEOUT_S,
        };
        let mut variations: Vec<Variation> = Vec::new();
        let mut per_run_seed: Option<Location> = None;
        for v in &spec.vary {
            match variation(&v.value, v.referenced).map_err(|(at, m)| err(at, m))? {
                Checked::Seed => {
                    if per_run_seed.is_some() {
                        return Err(err(v.referenced, "`seed: per_run` is given twice".into()));
                    }
                    per_run_seed = Some(v.referenced);
                }
                Checked::Value(var) => {
                    if let Some(prev) = variations.iter().find(|p| p.name == var.name) {
                        return Err(err(
                            var.at,
                            format!(
                                "a variation named `{}` is already defined at line {}",
                                var.name,
                                prev.at.line()
                            ),
                        ));
                    }
                    variations.push(var);
                }
            }
        }
        let mut axes = Vec::new();
        for a in &spec.matrix {
            let Some(k) = variations.iter().position(|v| v.name == a.value) else {
                let hint = seahelm_common::suggest::did_you_mean(
                    &a.value,
                    variations.iter().map(|v| v.name.as_str()),
                );
                return Err(err(
                    a.referenced,
                    format!("matrix: no variation named `{}`{hint}", a.value),
                ));
            };
            if !matches!(variations[k].source, Source::Values(_)) {
                return Err(err(
                    a.referenced,
                    format!(
                        "matrix: `{}` must be a `values` variation (a list to walk)",
                        a.value
                    ),
                ));
            }
            if axes.contains(&k) {
                return Err(err(
                    a.referenced,
                    format!("matrix: `{}` is listed twice", a.value),
                ));
            }
            variations[k].axis = Some(axes.len());
            axes.push(k);
        }
        let pair = match &spec.pair {
            None => None,
            Some(p) => match axes.iter().position(|&k| variations[k].name == p.value) {
                Some(a) => Some(a),
                None => {
                    return Err(err(
                        p.referenced,
                        format!(
                            "pair: `{}` is not a matrix axis (the matrix is [{}])",
                            p.value,
                            axes.iter()
                                .map(|&k| variations[k].name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    ))
                }
            },
        };
        let cells: Option<u64> = (!axes.is_empty()).then(|| {
            axes.iter()
                .map(|&k| match &variations[k].source {
                    Source::Values(v) => v.len() as u64,
                    _ => 1,
                })
                .fold(1u64, u64::saturating_mul)
        });
        let runs = match (&spec.runs, cells) {
            (Some(r), _) if r.value == 0 => {
                return Err(err(r.referenced, "runs must be at least 1".into()))
            }
            (Some(r), _) => r.value,
            (None, Some(c)) => c,
            (None, None) => {
                return Err(at_start(
                    file,
                    &source,
                    "a campaign needs `runs: N` or a `matrix` of `values` variations",
                ))
            }
        };
        Ok(Campaign {
            file: file.to_path_buf(),
            hash: sha256_hex(text.as_bytes()),
            source,
            mission,
            vehicle,
            runs,
            seed: spec.seed,
            timeout_s,
            per_run_seed: per_run_seed.is_some(),
            variations,
            axes,
            pair,
            spec,
        })
    }

    /// The parameters' names, in the file's order (the table's parameter columns).
    pub fn parameters(&self) -> Vec<&str> {
        self.variations.iter().map(|v| v.name.as_str()).collect()
    }

    /// The length of each matrix axis, in the matrix's order.
    pub fn axis_lengths(&self) -> Vec<u64> {
        self.axes
            .iter()
            .map(|&k| match &self.variations[k].source {
                Source::Values(v) => v.len() as u64,
                _ => 1,
            })
            .collect()
    }

    /// Run `index`'s matrix cell: the entry of each axis, in the matrix's order (index mod
    /// the number of cells, the last axis fastest). Empty without a matrix.
    pub fn cell(&self, index: u64) -> Vec<usize> {
        let lens = self.axis_lengths();
        let cells = lens.iter().product::<u64>().max(1);
        let mut digits = vec![0usize; lens.len()];
        let mut cell = index % cells;
        for (d, len) in digits.iter_mut().zip(&lens).rev() {
            *d = (cell % len) as usize;
            cell /= len;
        }
        digits
    }

    /// The index whose random draws and flight seed run `index` takes: `index` itself, or
    /// with a `pair` axis, the run of the same repetition and cell with that axis at its
    /// first entry — the same for every run of a pair.
    pub fn draw_index(&self, index: u64) -> u64 {
        let Some(a) = self.pair else {
            return index;
        };
        let lens = self.axis_lengths();
        let cells = lens.iter().product::<u64>().max(1);
        let mut digits = self.cell(index);
        digits[a] = 0;
        let cell = digits
            .iter()
            .zip(&lens)
            .fold(0u64, |acc, (&d, &len)| acc * len + d as u64);
        index - index % cells + cell
    }

    /// Run `index`'s variant: a pure function of the campaign and the index.
    pub fn variant(&self, index: u64) -> Variant {
        variant::of(self, index)
    }

    /// An error located at `at` in the campaign file.
    pub fn error(&self, at: Location, message: impl Into<String>) -> MissionError {
        MissionError::new(&self.file, at, message)
            .with_code(CAMPAIGN_INVALID)
            .with_source(&self.source)
    }

    /// The mission's and the vehicle's documents, unpatched: the mission as YAML read into
    /// JSON values, and the vehicle file (the campaign's, else the one the mission names)
    /// with its path, when a variation patches it.
    pub fn documents(&self) -> Result<Documents, MissionError> {
        let mission = Mission::load(&self.mission)?;
        let mission_doc = yaml_value(&self.mission, seahelm_input::MISSION)?;
        let needs_vehicle = self.variations.iter().any(|v| v.target == Target::Vehicle);
        let vehicle = match (&self.vehicle, needs_vehicle) {
            (_, false) => None,
            (Some(p), true) => Some(p.clone()),
            (None, true) => Some(mission.vehicle_path(&[])?),
        };
        let vehicle_doc = match &vehicle {
            Some(p) => Some((p.clone(), yaml_value(p, seahelm_input::VEHICLE)?)),
            None => None,
        };
        Ok(Documents {
            mission: mission_doc,
            vehicle: vehicle_doc,
        })
    }

    /// Applies run `variant`'s patches to `docs` in the campaign's order. A failing patch is
    /// an error at its variation's `path:`.
    pub fn apply(&self, variant: &Variant, docs: &mut Documents) -> Result<(), MissionError> {
        for (var, value) in self.variations.iter().zip(&variant.written) {
            let doc = match var.target {
                Target::Mission => &mut docs.mission,
                Target::Vehicle => match &mut docs.vehicle {
                    Some((_, d)) => d,
                    None => continue,
                },
            };
            let p = Patch {
                path: var.path.clone(),
                value: value.clone(),
                create: var.create,
            };
            patch::apply(doc, &p).map_err(|e| {
                self.error(
                    var.path_at,
                    format!(
                        "run {}: `{}` cannot patch the {}: {e}",
                        variant.index,
                        var.name,
                        match var.target {
                            Target::Mission => "mission",
                            Target::Vehicle => "vehicle",
                        }
                    ),
                )
            })?;
        }
        Ok(())
    }

    /// Every run's patches applied once to the files (the paths depend on earlier patches
    /// and on the values, so each run is tried), and run 0's patched mission parsed.
    fn check_patches(&self) -> Result<(), MissionError> {
        let docs = self.documents()?;
        for i in 0..self.runs {
            let mut d = docs.clone();
            let v = self.variant(i);
            self.apply(&v, &mut d)?;
            if i == 0 {
                let text = serde_json::to_string_pretty(&d.mission).unwrap_or_default();
                Mission::from_str(&text, &self.mission).map_err(|e| {
                    at_start(
                        &self.file,
                        &self.source,
                        format!(
                            "run 0's patched mission is not a valid mission: {}",
                            e.message
                        ),
                    )
                })?;
            }
        }
        Ok(())
    }
}

fn read_campaign(file: &Path) -> Result<String, MissionError> {
    seahelm_input::read_text(file, seahelm_input::CAMPAIGN).map_err(|e| {
        let (line, column) = match e {
            seahelm_input::InputError::Io(_) => (0, 0),
            seahelm_input::InputError::NotUtf8 { line, column } => (line, column),
            _ => (1, 1),
        };
        MissionError {
            file: file.to_path_buf(),
            line,
            column,
            message: format!("cannot read the campaign: {e}"),
            code: e.code(),
            width: 0,
            source_text: None,
        }
    })
}

/// An error about the whole file, at its start.
fn at_start(file: &Path, source: &Arc<str>, message: impl Into<String>) -> MissionError {
    MissionError {
        file: file.to_path_buf(),
        line: 1,
        column: 1,
        message: message.into(),
        code: CAMPAIGN_INVALID,
        width: 0,
        source_text: Some(source.clone()),
    }
}

/// The files a variant patches, as JSON values (JSON is YAML: the executive's own parsers
/// read the patched text).
#[derive(Debug, Clone)]
pub struct Documents {
    pub mission: Value,
    /// The vehicle file's path and document, when a variation patches it.
    pub vehicle: Option<(PathBuf, Value)>,
}

/// A YAML file read into a JSON value (at most `cap` bytes), its errors located.
pub fn yaml_value(path: &Path, cap: seahelm_input::Cap) -> Result<Value, MissionError> {
    let text = seahelm_input::read_text(path, cap).map_err(|e| MissionError {
        file: path.to_path_buf(),
        line: 0,
        column: 0,
        message: format!("cannot read it: {e}"),
        code: e.code(),
        width: 0,
        source_text: None,
    })?;
    serde_saphyr::from_str::<Value>(&text).map_err(|e| {
        let at = e.location().unwrap_or(Location::UNKNOWN);
        MissionError::new(path, at, e.without_snippet().to_string())
    })
}

enum Checked {
    Seed,
    Value(Variation),
}

/// One variation checked: exactly one source, a name and a path, sound numbers.
fn variation(v: &VariationSpec, at: Location) -> Result<Checked, (Location, String)> {
    let sources: Vec<&str> = [
        ("values", v.values.is_some()),
        ("uniform", v.uniform.is_some()),
        ("normal", v.normal.is_some()),
        ("choice", v.choice.is_some()),
        ("seed", v.seed.is_some()),
    ]
    .into_iter()
    .filter_map(|(n, on)| on.then_some(n))
    .collect();
    if sources.len() != 1 {
        return Err((
            at,
            format!(
                "a variation needs exactly one of `values`, `uniform`, `normal`, `choice` \
                 (or is `seed: per_run` alone); this one has {}",
                if sources.is_empty() {
                    "none".to_string()
                } else {
                    sources.join(", ")
                }
            ),
        ));
    }
    if let Some(s) = &v.seed {
        let SeedRule::PerRun = s.value;
        if v.name.is_some() || v.path.is_some() || v.unit.is_some() || v.target.is_some() {
            return Err((
                at,
                "`seed: per_run` stands alone: no name, target, path or unit (the flight \
                 seed is the table's `seed` column)"
                    .into(),
            ));
        }
        return Ok(Checked::Seed);
    }
    let Some(name) = &v.name else {
        return Err((at, "a variation needs a `name` (its column)".into()));
    };
    let n = &name.value;
    if n.is_empty() || !n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err((
            name.referenced,
            format!("`{n}` is not a parameter name (letters, digits and _)"),
        ));
    }
    if RESERVED.contains(&n.as_str()) {
        return Err((
            name.referenced,
            format!(
                "`{n}` is a column of the results table ({}); name the parameter otherwise",
                RESERVED.join(", ")
            ),
        ));
    }
    let Some(path) = &v.path else {
        return Err((at, format!("variation `{n}` needs a `path`")));
    };
    let unit = match &v.unit {
        Some(u) if u.value.trim().is_empty() => {
            return Err((u.referenced, "unit: empty; leave it out instead".into()))
        }
        Some(u) => Some(u.value.trim().to_string()),
        None => None,
    };
    let list = |l: &Spanned<Vec<Value>>, what: &str| -> Result<Vec<Value>, (Location, String)> {
        if l.value.is_empty() {
            return Err((l.referenced, format!("{what}: the list is empty")));
        }
        if unit.is_some() {
            if let Some(k) = l.value.iter().position(|x| !x.is_number()) {
                return Err((
                    l.referenced,
                    format!("{what}: entry {k} is not a number, and `unit` needs numbers"),
                ));
            }
        }
        Ok(l.value.clone())
    };
    let source = if let Some(l) = &v.values {
        Source::Values(list(l, "values")?)
    } else if let Some(l) = &v.choice {
        Source::Choice(list(l, "choice")?)
    } else if let Some(u) = &v.uniform {
        let [lo, hi] = u.value[..] else {
            return Err((
                u.referenced,
                format!(
                    "uniform: expected [lo, hi], two numbers, not {}",
                    u.value.len()
                ),
            ));
        };
        if !(lo.is_finite() && hi.is_finite()) {
            return Err((u.referenced, "uniform: lo and hi must be finite".into()));
        }
        if lo > hi {
            return Err((
                u.referenced,
                format!("uniform: lo {lo} is above hi {hi}; expected [lo, hi] with lo ≤ hi"),
            ));
        }
        Source::Uniform { lo, hi }
    } else if let Some(s) = &v.normal {
        let NormalSpec { mean, sd, min, max } = s.value;
        let finite = [Some(mean), Some(sd), min, max]
            .into_iter()
            .flatten()
            .all(f64::is_finite);
        if !finite {
            return Err((s.referenced, "normal: every number must be finite".into()));
        }
        if sd < 0.0 {
            return Err((
                s.referenced,
                format!("normal: sd {sd} is negative; expected sd ≥ 0"),
            ));
        }
        if let (Some(a), Some(b)) = (min, max) {
            if a > b {
                return Err((s.referenced, format!("normal: min {a} is above max {b}")));
            }
        }
        Source::Normal { mean, sd, min, max }
    } else {
        // Exactly one source was counted above; seed returned already.
        return Err((at, "a variation needs a value source".into()));
    };
    Ok(Checked::Value(Variation {
        name: n.clone(),
        target: v.target.unwrap_or_default(),
        path: path.value.clone(),
        create: v.create,
        unit,
        source,
        axis: None,
        path_at: path.referenced,
        at,
    }))
}
