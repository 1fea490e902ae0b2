//! Run records (`DIR/runs/NNNNNN.json`) and the campaign's own record (`DIR/campaign.json`).
//!
//! A record is written atomically: to a temporary file in the same folder, synced, then
//! renamed over its name (and the folder synced), so a record either exists whole or not at
//! all, whenever the campaign is killed. Resuming skips the runs whose record exists.

use crate::variant::Variant;
use crate::Campaign;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What became of a run that did not report a flight's outcome.
pub mod outcome {
    /// The child died of a signal, or panicked (exit status 101).
    pub const CRASHED: &str = "crashed";
    /// The child was still running at the campaign's `timeout_s` and was killed.
    pub const TIMED_OUT: &str = "timed_out";
    /// The child refused its variant (a patch or a pre-launch check failed) or could not
    /// be started.
    pub const ERROR: &str = "error";
}

/// The most of a failed run's stderr a record keeps, bytes (its end).
pub const STDERR_TAIL_BYTES: usize = 4096;

/// One run of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    pub index: u64,
    /// The flight seed.
    pub seed: u64,
    /// Each parameter's value (name → value).
    pub params: Map<String, Value>,
    /// The summary's outcome (`completed`, `aborted`, `emergency`, `failed`), or
    /// [`outcome::CRASHED`], [`outcome::TIMED_OUT`], [`outcome::ERROR`].
    pub outcome: String,
    /// How the child ended when it did not fly to an outcome: `exit 2`, `signal 11 (SIGSEGV)`,
    /// `killed after 600 s`; `None` for a flown run.
    #[serde(default)]
    pub exit: Option<String>,
    /// The end of the child's stderr when it did not fly to an outcome.
    #[serde(default)]
    pub stderr_tail: Option<String>,
    /// The summary's figures: `sim_time_s`, `ticks` and every entry of its `metrics` (true and
    /// estimated), `null` where the summary has none; empty for a run that was not flown.
    pub metrics: BTreeMap<String, Option<f64>>,
    /// Wall time of the child, spawn to exit, s.
    pub wall_time_s: f64,
}

impl RunRecord {
    /// The record of a flown run, from its `summary.json`.
    pub fn flown(variant: &Variant, summary: &Value, wall_time_s: f64) -> RunRecord {
        RunRecord {
            outcome: summary["outcome"].as_str().unwrap_or("unknown").to_string(),
            metrics: metrics(summary),
            ..RunRecord::failed(variant, "", None, None, wall_time_s)
        }
    }

    /// The record of a run that did not fly to an outcome.
    pub fn failed(
        variant: &Variant,
        outcome: &str,
        exit: Option<String>,
        stderr_tail: Option<String>,
        wall_time_s: f64,
    ) -> RunRecord {
        RunRecord {
            index: variant.index,
            seed: variant.seed,
            params: variant.params.iter().cloned().collect(),
            outcome: outcome.to_string(),
            exit,
            stderr_tail,
            metrics: BTreeMap::new(),
            wall_time_s,
        }
    }

    /// The record without what differs between two flights of the same run on different
    /// machines or days: its wall time. Two records of one run agree when these are equal.
    pub fn content(&self) -> RunRecord {
        RunRecord {
            wall_time_s: 0.0,
            ..self.clone()
        }
    }
}

/// The figures of a summary a record keeps: `sim_time_s`, `ticks`, and each entry of
/// `metrics` that is a number or null.
pub fn metrics(summary: &Value) -> BTreeMap<String, Option<f64>> {
    let mut m = BTreeMap::new();
    for k in ["sim_time_s", "ticks"] {
        m.insert(k.to_string(), summary[k].as_f64());
    }
    if let Some(o) = summary["metrics"].as_object() {
        for (k, v) in o {
            if v.is_number() || v.is_null() {
                m.insert(k.clone(), v.as_f64());
            }
        }
    }
    m
}

/// The end of `text`, at most [`STDERR_TAIL_BYTES`], cut at a character boundary.
pub fn tail(text: &str) -> String {
    let mut start = text.len().saturating_sub(STDERR_TAIL_BYTES);
    while !text.is_char_boundary(start) {
        start += 1;
    }
    text[start..].to_string()
}

/// The folder of the run records in an output folder.
pub fn runs_dir(out: &Path) -> PathBuf {
    out.join("runs")
}

/// Run `index`'s record file.
pub fn record_path(out: &Path, index: u64) -> PathBuf {
    runs_dir(out).join(format!("{index:06}.json"))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, fsync, rename,
/// fsync of the folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    // A bare file name's parent is the empty path: the working folder.
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("record");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path)?;
    std::fs::File::open(dir)?.sync_all()
}

/// Writes `record` to its file in `out` (atomically).
pub fn write(out: &Path, record: &RunRecord) -> std::io::Result<()> {
    let mut text = serde_json::to_string_pretty(record).map_err(std::io::Error::other)?;
    text.push('\n');
    write_atomic(&record_path(out, record.index), text.as_bytes())
}

/// Reads the record at `path`.
pub fn read(path: &Path) -> Result<RunRecord, String> {
    let text = seahelm_input::read_text(path, seahelm_input::CAMPAIGN_RECORD)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: not a run record: {e}", path.display()))
}

/// Every record in `out`'s `runs/` folder, by index (none when there is no such folder).
/// A file that is not a record is an error; temporary files are ignored.
pub fn read_all(out: &Path) -> Result<BTreeMap<u64, RunRecord>, String> {
    let mut all = BTreeMap::new();
    let dir = runs_dir(out);
    let entries = match std::fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(all),
        Err(e) => return Err(format!("{}: {e}", dir.display())),
    };
    for e in entries {
        let p = e.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        let Some(name) = p.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        if name.starts_with('.') || !name.ends_with(".json") {
            continue;
        }
        let r = read(&p)?;
        if record_path(out, r.index) != p {
            return Err(format!(
                "{}: holds the record of run {}, not of its name",
                p.display(),
                r.index
            ));
        }
        all.insert(r.index, r);
    }
    Ok(all)
}

/// `DIR/campaign.json`: which campaign the records of a folder belong to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignRecord {
    /// The campaign file as it was given.
    pub file: String,
    /// SHA-256 of the campaign file's bytes.
    pub sha256: String,
    /// SHA-256 of the mission file's bytes.
    pub mission_sha256: String,
    pub seed: u64,
    pub runs: u64,
    /// The parameters, in the table's order.
    pub parameters: Vec<String>,
}

pub const CAMPAIGN_JSON: &str = "campaign.json";

impl CampaignRecord {
    pub fn of(c: &Campaign) -> Result<CampaignRecord, String> {
        let mission = seahelm_input::read(&c.mission, seahelm_input::MISSION)
            .map_err(|e| format!("{}: {e}", c.mission.display()))?;
        Ok(CampaignRecord {
            file: c.file.display().to_string(),
            sha256: c.hash.clone(),
            mission_sha256: crate::campaign::sha256_hex(&mission),
            seed: c.seed,
            runs: c.runs,
            parameters: c.parameters().iter().map(|s| s.to_string()).collect(),
        })
    }

    /// Whether two folders hold runs of the same campaign (the file's path may differ).
    pub fn same_campaign(&self, other: &CampaignRecord) -> bool {
        CampaignRecord {
            file: String::new(),
            ..self.clone()
        } == CampaignRecord {
            file: String::new(),
            ..other.clone()
        }
    }

    pub fn read(out: &Path) -> Result<Option<CampaignRecord>, String> {
        let p = out.join(CAMPAIGN_JSON);
        if !p.exists() {
            return Ok(None);
        }
        let text = seahelm_input::read_text(&p, seahelm_input::CAMPAIGN_RECORD)
            .map_err(|e| format!("{}: {e}", p.display()))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: not a campaign record: {e}", p.display()))
    }

    pub fn write(&self, out: &Path) -> std::io::Result<()> {
        let mut text = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        text.push('\n');
        write_atomic(&out.join(CAMPAIGN_JSON), text.as_bytes())
    }
}
