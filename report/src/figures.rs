//! What each figure draws, from the telemetry's columns (units as recorded: m, m/s, deg, N,
//! N·m; actuator commands rad for control surfaces, rad/s for thrusters).

use super::plot::{self, Figure, Leg, Line, Panel, Series};
use super::{Columns, ReportError};
use std::path::Path;

fn col(cols: &Columns, name: &str) -> Vec<f64> {
    cols.get(name)
        .map(<[f64]>::to_vec)
        .unwrap_or_else(|| vec![f64::NAN; cols.get("t").map_or(0, <[f64]>::len)])
}

fn s(cols: &Columns, name: &str, label: &str, line: Line) -> Series {
    Series::new(label, col(cols, name), line)
}

/// Element-wise f(a, b), NaN where either is missing.
fn zip(a: &[f64], b: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| {
            if x.is_finite() && y.is_finite() {
                f(x, y)
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// ḋ by central differences over about `window_s` (m/s, positive down, descending):
/// ḋ_i = (d_{i+k} − d_{i−k}) / (t_{i+k} − t_{i−k}), with k samples making half the window. A
/// 10 s window keeps the climbs and dives of Fig. 18 and damps the sensor noise that a
/// one-sample difference multiplies by the telemetry rate. NaN near the ends and around
/// missing samples.
pub fn rate(t: &[f64], d: &[f64], window_s: f64) -> Vec<f64> {
    let dt = if t.len() > 1 {
        (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64
    } else {
        1.0
    };
    let k = ((window_s / 2.0 / dt).round() as usize).max(1);
    (0..d.len())
        .map(|i| {
            if i < k || i + k >= d.len() {
                return f64::NAN;
            }
            let span = t[i + k] - t[i - k];
            let v = (d[i + k] - d[i - k]) / span;
            if span > 0.0 && v.is_finite() {
                v
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// The safe depth of (6), d_safe = max(0, (d̂ + ĥ) − h_des), where the minimum-altitude
/// strategy applies it (an altitude is known and h_des > 0); NaN elsewhere. It is the
/// strategy's own formula: `saturate_depth` of the deepest possible demand is the limit.
pub fn safe_depth(depth: &[f64], altitude: &[f64], h_des: &[f64]) -> Vec<f64> {
    depth
        .iter()
        .zip(altitude)
        .zip(h_des)
        .map(|((&d, &h), &hd)| {
            if d.is_finite() && h.is_finite() && hd.is_finite() && hd > 0.0 {
                seahelm_gnc::altitude::saturate_depth(f64::INFINITY, d, h, hd).depth_m
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// An actuator's kind, from the effector model its slot ran (the `plugins` of
/// `summary.json`, roles `effector.NAME`): it decides the panel and the unit.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum ActuatorKind {
    /// `seahelm.effector.thruster`: shaft speed, rad/s.
    Thruster,
    /// `seahelm.effector.control_surface`: deflection, drawn in degrees.
    ControlSurface,
    /// Another model: its own panel, values as recorded.
    Other(String),
}

pub fn actuator_kinds(summary: &serde_json::Value) -> Vec<(String, ActuatorKind)> {
    summary["plugins"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|p| {
            let name = p["role"].as_str()?.strip_prefix("effector.")?;
            let kind = match p["id"].as_str()? {
                "seahelm.effector.thruster" => ActuatorKind::Thruster,
                "seahelm.effector.control_surface" => ActuatorKind::ControlSurface,
                other => ActuatorKind::Other(other.to_string()),
            };
            Some((name.to_string(), kind))
        })
        .collect()
}

/// Actuator panels, one per kind, each effector one colour: command dashed, measured solid.
fn actuator_panels(cols: &Columns, summary: &serde_json::Value) -> Vec<Panel> {
    let kinds = actuator_kinds(summary);
    let names: Vec<String> = cols
        .names()
        .filter_map(|n| {
            n.strip_prefix("actuators.")?
                .strip_suffix("_command")
                .map(str::to_string)
        })
        .collect();
    let mut groups: Vec<(ActuatorKind, Vec<String>)> = Vec::new();
    for n in names {
        let kind = kinds
            .iter()
            .find(|(k, _)| *k == n)
            .map(|(_, kind)| kind.clone())
            .unwrap_or_else(|| ActuatorKind::Other("model not recorded".into()));
        match groups.iter_mut().find(|(k, _)| *k == kind) {
            Some((_, v)) => v.push(n),
            None => groups.push((kind, vec![n])),
        }
    }
    groups.sort_by(|a, b| a.0.cmp(&b.0));
    groups
        .into_iter()
        .map(|(kind, names)| {
            let (ylabel, scale) = match &kind {
                ActuatorKind::Thruster => ("propellers and thrusters (rad/s)".to_string(), 1.0),
                ActuatorKind::ControlSurface => (
                    "planes and rudders (deg)".to_string(),
                    180.0 / std::f64::consts::PI,
                ),
                ActuatorKind::Other(m) => (format!("{m} (as recorded)"), 1.0),
            };
            let mut series = Vec::new();
            for (i, n) in names.iter().enumerate() {
                let colour = plot::PALETTE[i % plot::PALETTE.len()];
                for (suffix, what, line) in [
                    ("_command", "command", Line::Dashed),
                    ("_measured", "measured", Line::Solid),
                ] {
                    let Some(v) = cols.get(&format!("actuators.{n}{suffix}")) else {
                        continue;
                    };
                    let mut s = Series::new(
                        &format!("{n} {what}"),
                        v.iter().map(|x| x * scale).collect(),
                        line,
                    );
                    s.colour = Some(colour);
                    series.push(s);
                }
            }
            Panel::new(&ylabel, series)
        })
        .collect()
}

/// The time figures, in the order of the page.
pub fn time_figures(cols: &Columns, summary: &serde_json::Value) -> Vec<Figure> {
    use Line::{Dashed, Limit, Solid};
    let t = col(cols, "t");
    let depth = col(cols, "navigation.depth_m");
    let altitude = col(cols, "navigation.altitude_m");
    let true_depth = col(cols, "truth.depth_m");
    let true_altitude = col(cols, "truth.altitude_m");
    let h_des = col(cols, "goal.min_altitude_m");
    let add = |a: f64, b: f64| a + b;
    let mut depth_panel = Panel::new(
        "depth (m, down)",
        vec![
            Series::new("depth d̂", depth.clone(), Solid),
            s(cols, "goal.target_depth_m", "depth demand d_des", Dashed),
            Series::new(
                "safe depth (6): d̂ + ĥ − h_des",
                safe_depth(&depth, &altitude, &h_des),
                Dashed,
            ),
            s(cols, "goal.safe_depth_m", "demand after (6)", Dashed),
            Series::new("seabed d̂ + ĥ", zip(&depth, &altitude, add), Solid),
            Series::new("true seabed", zip(&true_depth, &true_altitude, add), Solid),
        ],
    );
    depth_panel.invert = true;
    let mut heading = Panel::new(
        "heading (deg, from north)",
        vec![
            s(cols, "guidance.heading_deg", "heading demand", Dashed),
            s(cols, "navigation.heading_deg", "heading", Solid),
        ],
    );
    heading.fixed = Some((-180.0, 180.0));
    for s in &mut heading.series {
        s.wraps = true;
    }
    let wrench = |axis: &str, unit: &str, key: &str| {
        Panel::new(
            &format!("{axis} ({unit})"),
            vec![
                s(cols, &format!("wrench.demand_{key}"), "demanded", Dashed),
                s(cols, &format!("wrench.allocated_{key}"), "allocated", Solid),
            ],
        )
    };
    vec![
        Figure {
            file: "depth.svg",
            title: "Depth and altitude with their demands and the seabed (cf. Fig. 13)".into(),
            panels: vec![
                depth_panel,
                Panel::new(
                    "altitude (m)",
                    vec![
                        Series::new("altitude ĥ (DVL)", altitude.clone(), Solid),
                        Series::new("true altitude", true_altitude.clone(), Solid),
                        Series::new("min altitude h_des", h_des.clone(), Limit),
                    ],
                ),
            ],
        },
        Figure {
            file: "depth_rate.svg",
            title: "Depth rate (cf. Fig. 18)".into(),
            panels: vec![Panel::new(
                "depth rate (m/s, + descending)",
                vec![
                    Series::new("depth rate (estimate, 10 s)", rate(&t, &depth, 10.0), Solid),
                    Series::new("true depth rate", rate(&t, &true_depth, 10.0), Solid),
                ],
            )],
        },
        Figure {
            file: "pitch.svg",
            title: "Pitch demand against its limits (cf. Figs. 13, 18)".into(),
            panels: vec![Panel::new(
                "pitch (deg, + nose up)",
                vec![
                    s(cols, "guidance.pitch_deg", "pitch demand", Dashed),
                    s(cols, "navigation.pitch_deg", "pitch", Solid),
                    s(cols, "goal.pitch_min_deg", "pitch min θ_min", Limit),
                    s(cols, "goal.pitch_max_deg", "pitch max θ_max", Limit),
                ],
            )],
        },
        Figure {
            file: "range_to_go.svg",
            title: "Range to go (cf. Fig. 14)".into(),
            panels: vec![Panel::new(
                "range to go (m)",
                vec![
                    s(cols, "guidance.range_to_go_m", "range to go", Solid),
                    s(cols, "goal.acceptance_radius_m", "acceptance radius", Limit),
                ],
            )],
        },
        Figure {
            file: "cross_track.svg",
            title: "Cross-track error (cf. Figs. 14, 18)".into(),
            panels: vec![Panel::new(
                "cross-track (m, + starboard)",
                vec![s(
                    cols,
                    "guidance.cross_track_m",
                    "cross-track error",
                    Solid,
                )],
            )],
        },
        Figure {
            file: "heading.svg",
            title: "Heading, demanded against actual (cf. Figs. 14, 19b, 21)".into(),
            panels: vec![heading],
        },
        Figure {
            file: "surge_sway.svg",
            title: "Surge and sway, demanded against estimated (cf. Figs. 15, 21)".into(),
            panels: vec![
                Panel::new(
                    "surge (m/s)",
                    vec![
                        s(cols, "guidance.surge_mps", "surge demand", Dashed),
                        s(cols, "navigation.u_mps", "surge u", Solid),
                    ],
                ),
                Panel::new(
                    "sway (m/s)",
                    vec![
                        s(cols, "guidance.sway_mps", "sway demand", Dashed),
                        s(cols, "navigation.v_mps", "sway v", Solid),
                    ],
                ),
            ],
        },
        Figure {
            file: "forces.svg",
            title: "Demanded against allocated forces, body frame (cf. Figs. 16, 24)".into(),
            panels: vec![
                wrench("X", "N", "x_n"),
                wrench("Y", "N", "y_n"),
                wrench("Z", "N", "z_n"),
            ],
        },
        Figure {
            file: "moments.svg",
            title: "Demanded against allocated moments, body frame (cf. Figs. 16, 19, 24)".into(),
            panels: vec![
                wrench("K", "N·m", "k_nm"),
                wrench("M", "N·m", "m_nm"),
                wrench("N", "N·m", "n_nm"),
            ],
        },
        Figure {
            file: "actuators.svg",
            title: "Actuators by kind: commands (dashed) and measured (solid)".into(),
            panels: actuator_panels(cols, summary),
        },
    ]
}

/// The track figure: the estimated track cut by behaviour (the `helm.behaviour` column), each
/// with the legs it was given, and the true track.
pub fn track(path: &Path, cols: &Columns) -> Result<(), ReportError> {
    let (n, e) = (
        col(cols, "navigation.north_m"),
        col(cols, "navigation.east_m"),
    );
    let (tn, te) = (col(cols, "truth.north_m"), col(cols, "truth.east_m"));
    let (sn, se, dn, de) = (
        col(cols, "goal.start_north_m"),
        col(cols, "goal.start_east_m"),
        col(cols, "goal.dest_north_m"),
        col(cols, "goal.dest_east_m"),
    );
    let none: Vec<String> = vec!["track".into(); n.len()];
    let behaviour = cols.text("helm.behaviour").unwrap_or(&none);
    let mut legs: Vec<Leg> = Vec::new();
    let mut current: Option<usize> = None;
    for i in 0..n.len() {
        let name = behaviour.get(i).map(String::as_str).unwrap_or("");
        if name.is_empty() {
            current = None;
            continue;
        }
        let k = match legs.iter().position(|l| l.name == name) {
            Some(k) => k,
            None => {
                legs.push(Leg {
                    name: name.to_string(),
                    planned: Vec::new(),
                    flown: Vec::new(),
                });
                legs.len() - 1
            }
        };
        let leg = &mut legs[k];
        if current != Some(k) {
            leg.flown.push(Vec::new());
            current = Some(k);
        }
        if e[i].is_finite() && n[i].is_finite() {
            if let Some(run) = leg.flown.last_mut() {
                run.push((e[i], n[i]));
            }
        }
        let planned = [(se[i], sn[i]), (de[i], dn[i])];
        if planned.iter().all(|p| p.0.is_finite() && p.1.is_finite())
            && planned[0] != planned[1]
            && !leg.planned.contains(&planned)
        {
            leg.planned.push(planned);
        }
    }
    for l in &mut legs {
        l.flown.retain(|r| !r.is_empty());
    }
    let truth: Vec<(f64, f64)> = te
        .iter()
        .zip(&tn)
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|(&x, &y)| (x, y))
        .collect();
    let flown: Vec<(f64, f64)> = e
        .iter()
        .zip(&n)
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|(&x, &y)| (x, y))
        .collect();
    plot::track(
        path,
        &legs,
        &truth,
        flown.first().copied(),
        flown.last().copied(),
    )
}
