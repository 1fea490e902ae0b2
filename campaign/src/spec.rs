//! The campaign file as written (`campaigns/*.yaml`, docs/CAMPAIGNS.md): plain serde types
//! mirroring the YAML. Every mapping denies unknown keys; values keep their place in the
//! file where a later check may need to point at them.

use schemars::JsonSchema;
use serde::Deserialize;
use serde_json::Value;
use serde_saphyr::Spanned;

/// A whole campaign file.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// The mission every run flies, relative to the campaign file.
    #[schemars(with = "String")]
    pub mission: Spanned<String>,
    /// A vehicle file instead of the one the mission names, relative to the campaign file.
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub vehicle: Option<Spanned<String>>,
    /// Number of runs, indices 0 … runs − 1. Without it, a `matrix` gives one run per cell;
    /// with both, run i flies cell i mod (number of cells).
    #[serde(default)]
    #[schemars(with = "Option<u64>", range(min = 1))]
    pub runs: Option<Spanned<u64>>,
    /// Names of `values` variations whose lists are the axes of a grid: the runs walk the
    /// cartesian product, the last axis fastest.
    #[serde(default)]
    #[schemars(with = "Vec<String>")]
    pub matrix: Vec<Spanned<String>>,
    /// A `matrix` axis whose entries are compared run against run: runs whose cells differ
    /// only in this axis share their flight seed and every random draw (common random
    /// numbers), so each difference between them is the axis's alone.
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub pair: Option<Spanned<String>>,
    /// The campaign seed: every random draw of every run, and each run's flight seed with
    /// `seed: per_run`, is derived from it and the run index.
    pub seed: u64,
    /// Wall-clock limit of one run, s; a run still flying then is killed and recorded as
    /// `timed_out` (default 600).
    #[serde(default)]
    #[schemars(with = "Option<f64>", range(min = 0.0))]
    pub timeout_s: Option<Spanned<f64>>,
    /// What changes from run to run, applied to the files in this order.
    #[serde(default)]
    #[schemars(with = "Vec<VariationSpec>")]
    pub vary: Vec<Spanned<VariationSpec>>,
}

/// Which file a variation patches.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// The mission file.
    #[default]
    Mission,
    /// The vehicle file (the campaign's `vehicle`, else the one the mission names).
    Vehicle,
}

/// How each run's flight seed is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SeedRule {
    /// Each run flies with its own seed, derived from the campaign seed and its index.
    PerRun,
}

/// One variation: a value written at `path` of the mission or vehicle file, drawn from
/// exactly one source (`values`, `uniform`, `normal`, `choice`); or, alone, `seed: per_run`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VariationSpec {
    /// The parameter's name: its column in the results table (letters, digits and `_`).
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub name: Option<Spanned<String>>,
    /// The file it patches (default: mission).
    #[serde(default)]
    pub target: Option<Target>,
    /// Dotted path of keys and list indices from the file's root, e.g.
    /// `simulation.current.constant.speed` or `simulation.faults.0.at`.
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub path: Option<Spanned<String>>,
    /// The last key of `path` may be new in an existing mapping (default: false).
    #[serde(default)]
    pub create: bool,
    /// Unit the number is written with in the patched file (`s`, `deg`, `m/s`): a value 0.35
    /// with unit `m/s` is written `0.35 m/s`; the table keeps the number.
    #[serde(default)]
    #[schemars(with = "Option<String>")]
    pub unit: Option<Spanned<String>>,
    /// A list of values: run i takes entry i mod length, or its matrix axis's entry.
    #[serde(default)]
    #[schemars(with = "Option<Vec<Value>>", length(min = 1))]
    pub values: Option<Spanned<Vec<Value>>>,
    /// `[lo, hi]`: uniform in [lo, hi), lo ≤ hi.
    #[serde(default)]
    #[schemars(with = "Option<[f64; 2]>")]
    pub uniform: Option<Spanned<Vec<f64>>>,
    /// Normal with `mean` and standard deviation `sd`, clamped to [`min`, `max`] when given.
    #[serde(default)]
    #[schemars(with = "Option<NormalSpec>")]
    pub normal: Option<Spanned<NormalSpec>>,
    /// One of these, drawn with equal probability.
    #[serde(default)]
    #[schemars(with = "Option<Vec<Value>>", length(min = 1))]
    pub choice: Option<Spanned<Vec<Value>>>,
    /// `per_run`: each run flies with its own flight seed (alone in its entry).
    #[serde(default)]
    #[schemars(with = "Option<SeedRule>")]
    pub seed: Option<Spanned<SeedRule>>,
}

/// A normal distribution, optionally clamped.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// Mean, in the value's unit.
    pub mean: f64,
    /// Standard deviation, ≥ 0.
    pub sd: f64,
    /// Draws below are set to this.
    #[serde(default)]
    pub min: Option<f64>,
    /// Draws above are set to this.
    #[serde(default)]
    pub max: Option<f64>,
}
