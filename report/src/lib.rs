//! `seahelm report RUN_DIR`: SVG figures like the paper's Figs. 12–24 and an offline
//! `index.html`, from a run's `telemetry.csv` and `summary.json`.
//!
//! The figures follow the conventions written at the top of `plot.rs`; `figures.rs` says what
//! each one draws; `html.rs` writes the page (figures inline, zoomable without a network).

mod decimate;
mod figures;
pub mod format;
pub mod html;
mod plot;
pub mod png;
pub mod screenshot;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw {path}: {message}")]
    Draw { path: PathBuf, message: String },
}

/// The columns of `telemetry.csv`, by header name; empty cells are NaN.
pub struct Columns {
    cols: BTreeMap<String, Vec<f64>>,
    texts: BTreeMap<String, Vec<String>>,
}

impl Columns {
    pub fn read(path: &Path) -> Result<Columns, ReportError> {
        let err = |message: String| ReportError::Input {
            path: path.to_path_buf(),
            message,
        };
        let file = seahelm_input::open(path, seahelm_input::TELEMETRY_CSV)
            .map_err(|e| err(e.to_string()))?;
        let mut rd = csv::Reader::from_reader(file);
        let headers: Vec<String> = rd
            .headers()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); headers.len()];
        // Words (the behaviour's name, the navigation source), with their row.
        let mut words: Vec<Vec<(usize, String)>> = vec![Vec::new(); headers.len()];
        let mut rows = 0;
        for (line, rec) in rd.records().enumerate() {
            let rec = rec.map_err(|e| err(format!("row {}: {e}", line + 2)))?;
            for (i, cell) in rec.iter().enumerate().take(headers.len()) {
                match cell {
                    "" => cols[i].push(f64::NAN),
                    "true" => cols[i].push(1.0),
                    "false" => cols[i].push(0.0),
                    c => match c.parse::<f64>() {
                        Ok(v) => cols[i].push(v),
                        Err(_) => {
                            cols[i].push(f64::NAN);
                            words[i].push((line, c.to_string()));
                        }
                    },
                }
            }
            rows = line + 1;
        }
        if cols.first().is_none_or(Vec::is_empty) {
            return Err(err("no telemetry rows".into()));
        }
        let texts = headers
            .iter()
            .zip(words)
            .filter(|(_, w)| !w.is_empty())
            .map(|(h, w)| {
                let mut column = vec![String::new(); rows];
                for (row, word) in w {
                    column[row] = word;
                }
                (h.clone(), column)
            })
            .collect();
        Ok(Columns {
            cols: headers.into_iter().zip(cols).collect(),
            texts,
        })
    }

    /// Columns from name–values pairs (all of one length), for figures built in memory.
    pub fn from_values(cols: Vec<(&str, Vec<f64>)>, texts: Vec<(&str, Vec<String>)>) -> Columns {
        Columns {
            cols: cols.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            texts: texts.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
        }
    }

    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.cols.get(name).map(Vec::as_slice)
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.cols.keys().map(String::as_str)
    }

    /// Text values of a column that holds words (the behaviour name), one per row; empty
    /// where the row had none.
    pub fn text(&self, name: &str) -> Option<&[String]> {
        self.texts.get(name).map(Vec::as_slice)
    }
}

/// What a time marker stands for, by severity; each class has its colour (`plot.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum MarkerClass {
    Behaviour,
    Event,
    Warning,
    Alarm,
}

impl MarkerClass {
    /// The class of an event, by its kind (`seahelm_common::events::Event::kind`).
    pub fn of_event(kind: &str) -> MarkerClass {
        match kind {
            "emergency"
            | "emergency_not_surfaced"
            | "mission_failed"
            | "plugin_failed"
            | "actuator_fault"
            | "abort_started"
            | "vehicle_io"
            | "time_limit"
            | "telemetry_error"
            | "health_escalated" => MarkerClass::Alarm,
            "warning"
            | "health_tripped"
            | "behaviour_timeout"
            | "timeout_expired"
            | "behaviour_skipped"
            | "retry"
            | "plugin_fault"
            | "recommendation_rejected"
            | "events_dropped"
            | "telemetry_dropped"
            | "interrupted"
            | "abort_finished"
            | "emergency_surfaced" => MarkerClass::Warning,
            _ => MarkerClass::Event,
        }
    }
}

/// A time marker drawn on every time axis: a behaviour switch or an event.
#[derive(Debug, Clone)]
pub struct Marker {
    pub t: f64,
    pub label: String,
    pub class: MarkerClass,
}

/// The behaviours' starts and the events, in time order. `behaviour_started` and
/// `behaviour_ended` events are the behaviour markers already and are not repeated.
pub fn markers(summary: &serde_json::Value) -> Vec<Marker> {
    let mut out = Vec::new();
    for b in summary["behaviours"].as_array().into_iter().flatten() {
        if let Some(t) = b["start_s"].as_f64() {
            out.push(Marker {
                t,
                label: b["name"].as_str().unwrap_or("").to_string(),
                class: MarkerClass::Behaviour,
            });
        }
    }
    for e in summary["events"].as_array().into_iter().flatten() {
        let kind = e["kind"].as_str().unwrap_or("");
        if kind == "behaviour_started" || kind == "behaviour_ended" {
            continue;
        }
        if let Some(t) = e["t"].as_f64() {
            out.push(Marker {
                t,
                label: kind.to_string(),
                class: MarkerClass::of_event(kind),
            });
        }
    }
    out.sort_by(|a, b| a.t.total_cmp(&b.t));
    out
}

fn read_summary(dir: &Path) -> Result<serde_json::Value, ReportError> {
    let summary_path = dir.join("summary.json");
    match seahelm_input::read_text(&summary_path, seahelm_input::SUMMARY_JSON) {
        Ok(text) => serde_json::from_str(&text).map_err(|e| ReportError::Input {
            path: summary_path.clone(),
            message: e.to_string(),
        }),
        // A run without a summary still has its figures, without the event markers.
        Err(seahelm_input::InputError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
            Ok(serde_json::Value::Null)
        }
        Err(e) => Err(ReportError::Input {
            path: summary_path,
            message: e.to_string(),
        }),
    }
}

/// Writes the figures and `index.html` into `dir`; returns the SVG paths.
pub fn generate(dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let cols = Columns::read(&dir.join("telemetry.csv"))?;
    let summary = read_summary(dir)?;
    let written = write_figures(dir, &cols, &summary)?;
    let html = dir.join("index.html");
    let page = html::index(&summary, &written)
        .map_err(|(path, source)| ReportError::Write { path, source })?;
    std::fs::write(&html, page).map_err(|source| ReportError::Write {
        path: html.clone(),
        source,
    })?;
    Ok(written)
}

/// Writes every figure of `cols` into `dir`; returns their paths, the track first.
pub fn write_figures(
    dir: &Path,
    cols: &Columns,
    summary: &serde_json::Value,
) -> Result<Vec<PathBuf>, ReportError> {
    let t = cols.get("t").ok_or_else(|| ReportError::Input {
        path: dir.join("telemetry.csv"),
        message: "telemetry has no `t` column".into(),
    })?;
    let marks = markers(summary);
    let clock = format::Clock::of(summary);
    let mut written = Vec::new();
    let track = dir.join("track.svg");
    figures::track(&track, cols)?;
    written.push(track);
    for fig in figures::time_figures(cols, summary) {
        let path = dir.join(fig.file);
        plot::time_plot(&path, &fig, t, &marks, clock.as_ref())?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod figure_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_telemetry::{record::sample, OnFull, Telemetry, TelemetryMeta};

    #[test]
    fn figures_are_well_formed_svg_and_the_page_links_them() {
        let dir = std::env::temp_dir().join(format!("seahelm-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let meta = TelemetryMeta {
            effectors: vec!["propeller".into(), "rudder".into()],
            behaviours: vec!["leg".into()],
            ..Default::default()
        };
        let mut tel = Telemetry::start(&dir, meta, OnFull::Wait).unwrap();
        for i in 0..300 {
            tel.record(&sample(i as f64));
        }
        tel.finish().unwrap();
        let summary = serde_json::json!({
            "mission": "test <mission>", "vehicle": "alr", "outcome": "completed",
            "behaviours": [{"name": "leg", "status": "success", "start_s": 0.0, "end_s": 299.0}],
            "events": [{"t": 120.0, "kind": "nav_source", "detail": "dvl lost"}],
            "metrics": {"cross_track_rms_m": 0.5}
        });
        std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
        let svgs = generate(&dir).unwrap();
        assert_eq!(svgs.len(), 11);
        for svg in &svgs {
            let text = std::fs::read_to_string(svg).unwrap();
            let doc = roxmltree::Document::parse(&text)
                .unwrap_or_else(|e| panic!("{}: {e}", svg.display()));
            assert_eq!(doc.root_element().tag_name().name(), "svg");
            // Every figure draws data, not only axes: at least one polyline or path.
            assert!(
                doc.descendants()
                    .any(|n| n.has_tag_name("polyline") || n.has_tag_name("path")),
                "{}",
                svg.display()
            );
        }
        let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
        assert!(html.contains("test &lt;mission&gt;") && !html.contains("https:"));
        for svg in &svgs {
            assert!(html.contains(svg.file_name().unwrap().to_str().unwrap()));
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_missing_run_folder_is_an_input_error() {
        let e = generate(Path::new("/nonexistent/run")).unwrap_err();
        assert!(matches!(e, ReportError::Input { .. }), "{e}");
    }
}
