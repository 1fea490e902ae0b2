//! `seahelm report RUN_DIR`: SVG figures like the paper's Figs. 12–24 and an offline
//! `index.html`, from a run's `telemetry.csv` and `summary.json`.

mod plot;

use plot::{Series, TimePlot};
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
        let mut texts: Vec<Vec<String>> = vec![Vec::new(); headers.len()];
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
                            texts[i].push(c.to_string());
                        }
                    },
                }
            }
        }
        if cols.first().is_none_or(Vec::is_empty) {
            return Err(err("no telemetry rows".into()));
        }
        Ok(Columns {
            cols: headers.iter().cloned().zip(cols).collect(),
            texts: headers
                .into_iter()
                .zip(texts)
                .filter(|(_, t)| !t.is_empty())
                .collect(),
        })
    }

    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.cols.get(name).map(Vec::as_slice)
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.cols.keys().map(String::as_str)
    }

    /// Text values of a column that holds words (the behaviour name), one per row.
    pub fn text(&self, name: &str) -> Option<&[String]> {
        self.texts.get(name).map(Vec::as_slice)
    }
}

/// A time marker drawn on every time axis: an event or a behaviour switch.
#[derive(Debug, Clone)]
pub struct Marker {
    pub t: f64,
    pub label: String,
    pub behaviour: bool,
}

fn markers(summary: &serde_json::Value) -> Vec<Marker> {
    let mut out = Vec::new();
    for b in summary["behaviours"].as_array().into_iter().flatten() {
        if let Some(t) = b["start_s"].as_f64() {
            out.push(Marker {
                t,
                label: b["name"].as_str().unwrap_or("").to_string(),
                behaviour: true,
            });
        }
    }
    for e in summary["events"].as_array().into_iter().flatten() {
        if let Some(t) = e["t"].as_f64() {
            out.push(Marker {
                t,
                label: e["kind"].as_str().unwrap_or("").to_string(),
                behaviour: false,
            });
        }
    }
    out
}

/// Writes the figures and `index.html` into `dir`; returns the SVG paths.
pub fn generate(dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let csv_path = dir.join("telemetry.csv");
    let cols = Columns::read(&csv_path)?;
    let summary_path = dir.join("summary.json");
    let summary: serde_json::Value =
        match seahelm_input::read_text(&summary_path, seahelm_input::SUMMARY_JSON) {
            Ok(text) => serde_json::from_str(&text).map_err(|e| ReportError::Input {
                path: summary_path.clone(),
                message: e.to_string(),
            })?,
            // A run without a summary still has its figures, without the event markers.
            Err(seahelm_input::InputError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
                serde_json::Value::Null
            }
            Err(e) => {
                return Err(ReportError::Input {
                    path: summary_path,
                    message: e.to_string(),
                })
            }
        };
    let marks = markers(&summary);
    let mut written = Vec::new();

    let track = dir.join("track.svg");
    plot::track(&track, &cols)?;
    written.push(track);

    let s = |col: &str, label: &str| Series {
        col: col.into(),
        label: label.into(),
        dashed: false,
    };
    let d = |col: &str, label: &str| Series {
        col: col.into(),
        label: label.into(),
        dashed: true,
    };
    let actuator_series: Vec<Series> = cols
        .names()
        .filter(|n| n.starts_with("actuators.") && n.ends_with("_command"))
        .map(|n| {
            s(
                n,
                n.trim_start_matches("actuators.")
                    .trim_end_matches("_command"),
            )
        })
        .collect();
    let figures = vec![
        TimePlot {
            file: "depth.svg",
            title: "Depth and altitude with their demands (cf. Fig. 13)",
            panels: vec![
                (
                    "depth (m, down)",
                    vec![
                        s("navigation.depth_m", "depth"),
                        d("goal.target_depth_m", "target depth"),
                        d("goal.safe_depth_m", "safe depth (6)"),
                    ],
                ),
                (
                    "altitude (m)",
                    vec![
                        s("navigation.altitude_m", "altitude (DVL)"),
                        s("truth.altitude_m", "true altitude"),
                        d("goal.min_altitude_m", "min altitude"),
                    ],
                ),
            ],
            invert_first: true,
        },
        TimePlot {
            file: "pitch.svg",
            title: "Pitch demand against its limits (cf. Figs. 13, 18)",
            panels: vec![(
                "pitch (deg)",
                vec![
                    s("guidance.pitch_deg", "pitch demand"),
                    s("navigation.pitch_deg", "pitch"),
                    d("goal.pitch_min_deg", "pitch min"),
                    d("goal.pitch_max_deg", "pitch max"),
                ],
            )],
            invert_first: false,
        },
        TimePlot {
            file: "range_to_go.svg",
            title: "Range to go (cf. Fig. 14)",
            panels: vec![(
                "range to go (m)",
                vec![
                    s("guidance.range_to_go_m", "range to go"),
                    d("goal.acceptance_radius_m", "acceptance radius"),
                ],
            )],
            invert_first: false,
        },
        TimePlot {
            file: "cross_track.svg",
            title: "Cross-track error (cf. Figs. 14, 18)",
            panels: vec![(
                "cross-track (m, + starboard)",
                vec![s("guidance.cross_track_m", "cross-track error")],
            )],
            invert_first: false,
        },
        TimePlot {
            file: "heading.svg",
            title: "Heading, demanded against actual (cf. Figs. 14, 19b, 21)",
            panels: vec![(
                "heading (deg)",
                vec![
                    d("guidance.heading_deg", "heading demand"),
                    s("navigation.heading_deg", "heading"),
                ],
            )],
            invert_first: false,
        },
        TimePlot {
            file: "surge_sway.svg",
            title: "Surge and sway demands (cf. Figs. 15, 21)",
            panels: vec![
                (
                    "surge (m/s)",
                    vec![
                        d("guidance.surge_mps", "surge demand"),
                        s("navigation.u_mps", "u"),
                    ],
                ),
                (
                    "sway (m/s)",
                    vec![
                        d("guidance.sway_mps", "sway demand"),
                        s("navigation.v_mps", "v"),
                    ],
                ),
            ],
            invert_first: false,
        },
        TimePlot {
            file: "forces.svg",
            title: "Demanded against allocated forces (cf. Figs. 16, 24)",
            panels: vec![
                (
                    "X (N)",
                    vec![
                        d("wrench.demand_x_n", "demanded"),
                        s("wrench.allocated_x_n", "allocated"),
                    ],
                ),
                (
                    "Y (N)",
                    vec![
                        d("wrench.demand_y_n", "demanded"),
                        s("wrench.allocated_y_n", "allocated"),
                    ],
                ),
                (
                    "Z (N)",
                    vec![
                        d("wrench.demand_z_n", "demanded"),
                        s("wrench.allocated_z_n", "allocated"),
                    ],
                ),
            ],
            invert_first: false,
        },
        TimePlot {
            file: "moments.svg",
            title: "Demanded against allocated moments (cf. Figs. 16, 19, 24)",
            panels: vec![
                (
                    "K (N·m)",
                    vec![
                        d("wrench.demand_k_nm", "demanded"),
                        s("wrench.allocated_k_nm", "allocated"),
                    ],
                ),
                (
                    "M (N·m)",
                    vec![
                        d("wrench.demand_m_nm", "demanded"),
                        s("wrench.allocated_m_nm", "allocated"),
                    ],
                ),
                (
                    "N (N·m)",
                    vec![
                        d("wrench.demand_n_nm", "demanded"),
                        s("wrench.allocated_n_nm", "allocated"),
                    ],
                ),
            ],
            invert_first: false,
        },
        TimePlot {
            file: "actuators.svg",
            title: "Actuator commands (rad/s for thrusters, rad for control surfaces)",
            panels: vec![("command", actuator_series)],
            invert_first: false,
        },
    ];
    for fig in &figures {
        let path = dir.join(fig.file);
        plot::time_plot(&path, fig, &cols, &marks)?;
        written.push(path);
    }
    let html = dir.join("index.html");
    std::fs::write(&html, index_html(&summary, &written)).map_err(|source| ReportError::Write {
        path: html.clone(),
        source,
    })?;
    Ok(written)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn index_html(summary: &serde_json::Value, figures: &[PathBuf]) -> String {
    let title = summary["mission"].as_str().unwrap_or("Seahelm run");
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">");
    h.push_str(&format!("<title>{}</title>", escape(title)));
    h.push_str("<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}img{max-width:100%;border:1px solid #eee;margin:1em 0}</style></head><body>\n");
    h.push_str(&format!("<h1>{}</h1>\n", escape(title)));
    h.push_str(&format!(
        "<p>Vehicle: <b>{}</b>. Outcome: <b>{}</b>. Simulated {:.0} s in {:.2} s of wall time.</p>\n",
        escape(summary["vehicle"].as_str().unwrap_or("?")),
        escape(summary["outcome"].as_str().unwrap_or("?")),
        summary["sim_time_s"].as_f64().unwrap_or(0.0),
        summary["wall_time_s"].as_f64().unwrap_or(0.0),
    ));
    if let Some(m) = summary["metrics"].as_object() {
        h.push_str("<h2>Metrics</h2><table>");
        for (k, v) in m {
            h.push_str(&format!(
                "<tr><th>{}</th><td>{}</td></tr>",
                escape(k),
                escape(&v.to_string())
            ));
        }
        h.push_str("</table>\n");
    }
    h.push_str("<h2>Figures</h2>\n");
    for f in figures {
        if let Some(name) = f.file_name().and_then(|n| n.to_str()) {
            h.push_str(&format!(
                "<p><img src=\"{0}\" alt=\"{0}\"></p>\n",
                escape(name)
            ));
        }
    }
    if let Some(b) = summary["behaviours"].as_array() {
        h.push_str("<h2>Behaviours</h2><table><tr><th>name</th><th>status</th><th>start (s)</th><th>end (s)</th></tr>");
        for x in b {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(x["name"].as_str().unwrap_or("")),
                escape(x["status"].as_str().unwrap_or("")),
                x["start_s"],
                x["end_s"]
            ));
        }
        h.push_str("</table>\n");
    }
    if let Some(e) = summary["events"].as_array() {
        h.push_str("<h2>Events</h2><table><tr><th>t (s)</th><th>kind</th><th>detail</th></tr>");
        for x in e {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
                x["t"],
                escape(x["kind"].as_str().unwrap_or("")),
                escape(x["detail"].as_str().unwrap_or(""))
            ));
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body></html>\n");
    h
}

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
        assert_eq!(svgs.len(), 10);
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
        assert!(html.contains("test &lt;mission&gt;") && !html.contains("http"));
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
