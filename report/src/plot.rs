//! Drawing the report's figures with plotters' SVG backend (no system fonts needed).

use super::{Columns, Marker, ReportError};
use plotters::prelude::*;
use std::path::Path;

/// One line on a panel: a CSV column, its legend label, solid or dashed (demands are dashed).
pub struct Series {
    pub col: String,
    pub label: String,
    pub dashed: bool,
}

/// A figure of one or more stacked panels sharing the time axis.
pub struct TimePlot {
    pub file: &'static str,
    pub title: &'static str,
    pub panels: Vec<(&'static str, Vec<Series>)>,
    /// Draw the first panel's y axis downwards (depth).
    pub invert_first: bool,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn draw_err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return None;
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    Some((lo - pad, hi + pad))
}

/// Points of a column against time, split at NaN gaps (inactive set-points, lost altitude).
fn segments(t: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (&ti, &yi) in t.iter().zip(y) {
        if yi.is_finite() && ti.is_finite() {
            if let Some(last) = out.last_mut() {
                last.push((ti, yi));
            }
        } else if out.last().is_some_and(|s| !s.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// Decimates to at most ~4000 points per series so long missions stay light.
fn thin(t: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let step = (t.len() / 4000).max(1);
    (
        t.iter().step_by(step).copied().collect(),
        y.iter().step_by(step).copied().collect(),
    )
}

pub fn time_plot(
    path: &Path,
    fig: &TimePlot,
    cols: &Columns,
    marks: &[Marker],
) -> Result<(), ReportError> {
    let t = cols
        .get("t")
        .ok_or_else(|| draw_err(path, "telemetry has no `t` column"))?;
    let (t0, t1) = finite_range(t.iter().copied()).unwrap_or((0.0, 1.0));
    let height = 260 * fig.panels.len() as u32 + 40;
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| draw_err(path, e))?;
    let root = root
        .titled(fig.title, ("sans-serif", 20))
        .map_err(|e| draw_err(path, e))?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (k, ((ylabel, series), area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let values = series
            .iter()
            .filter_map(|s| cols.get(&s.col))
            .flat_map(|c| c.iter().copied());
        let (lo, hi) = finite_range(values).unwrap_or((-1.0, 1.0));
        let (ylo, yhi) = if k == 0 && fig.invert_first {
            (hi, lo)
        } else {
            (lo, hi)
        };
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, ylo..yhi)
            .map_err(|e| draw_err(path, e))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(*ylabel)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| draw_err(path, e))?;
        for m in marks {
            let color = if m.behaviour {
                RGBColor(170, 170, 170)
            } else {
                RGBColor(230, 120, 0)
            };
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(m.t, ylo), (m.t, yhi)],
                    color.stroke_width(1),
                )))
                .map_err(|e| draw_err(path, e))?;
        }
        for (i, s) in series.iter().enumerate() {
            let Some(y) = cols.get(&s.col) else { continue };
            let color = PALETTE[i % PALETTE.len()];
            let (tt, yy) = thin(t, y);
            let mut first = true;
            for seg in segments(&tt, &yy) {
                let style = color.stroke_width(if s.dashed { 1 } else { 2 });
                let drawn = if s.dashed {
                    chart.draw_series(DashedLineSeries::new(seg, 6, 4, style))
                } else {
                    chart.draw_series(LineSeries::new(seg, style))
                }
                .map_err(|e| draw_err(path, e))?;
                if first {
                    drawn.label(s.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                    first = false;
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| draw_err(path, e))?;
    }
    root.present().map_err(|e| draw_err(path, e))
}

/// Planned against estimated track on the north–east plane, with waypoints (cf. Fig. 12).
/// East is the horizontal axis and north the vertical one, as on a chart.
pub fn track(path: &Path, cols: &Columns) -> Result<(), ReportError> {
    let get = |c: &str| {
        cols.get(c)
            .ok_or_else(|| draw_err(path, format!("telemetry has no `{c}` column")))
    };
    let (n, e) = (get("navigation.north_m")?, get("navigation.east_m")?);
    let (tn, te) = (get("truth.north_m")?, get("truth.east_m")?);
    let (sn, se, dn, de) = (
        get("goal.start_north_m")?,
        get("goal.start_east_m")?,
        get("goal.dest_north_m")?,
        get("goal.dest_east_m")?,
    );
    let mut legs: Vec<[(f64, f64); 2]> = Vec::new();
    for i in 0..sn.len() {
        let leg = [(se[i], sn[i]), (de[i], dn[i])];
        if leg.iter().all(|p| p.0.is_finite() && p.1.is_finite()) && legs.last() != Some(&leg) {
            legs.push(leg);
        }
    }
    let xs = e.iter().chain(te).chain(se).chain(de).copied();
    let ys = n.iter().chain(tn).chain(sn).chain(dn).copied();
    let (mut x0, mut x1) = finite_range(xs).unwrap_or((-1.0, 1.0));
    let (mut y0, mut y1) = finite_range(ys).unwrap_or((-1.0, 1.0));
    // Equal scales on both axes, so tracks keep their shape.
    let span = (x1 - x0).max(y1 - y0);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (x0, x1, y0, y1) = (
        cx - span / 2.0,
        cx + span / 2.0,
        cy - span / 2.0,
        cy + span / 2.0,
    );
    let root = SVGBackend::new(path, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|er| draw_err(path, er))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Planned against estimated track (cf. Figs. 12, 17, 20)",
            ("sans-serif", 20),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|er| draw_err(path, er))?;
    chart
        .configure_mesh()
        .x_desc("east (m)")
        .y_desc("north (m)")
        .draw()
        .map_err(|er| draw_err(path, er))?;
    let grey = RGBColor(120, 120, 120);
    chart
        .draw_series(
            legs.iter()
                .map(|l| PathElement::new(l.to_vec(), grey.stroke_width(2))),
        )
        .map_err(|er| draw_err(path, er))?
        .label("planned track")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    chart
        .draw_series(
            legs.iter()
                .flat_map(|l| l.iter().map(|&p| Circle::new(p, 4, grey.filled()))),
        )
        .map_err(|er| draw_err(path, er))?;
    for (label, xs, ys, color) in [
        ("estimated (navigation)", e, n, PALETTE[0]),
        ("true (simulator)", te, tn, PALETTE[1]),
    ] {
        let (xx, yy) = thin(xs, ys);
        let pts: Vec<(f64, f64)> = xx
            .into_iter()
            .zip(yy)
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(1)))
            .map_err(|er| draw_err(path, er))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|er| draw_err(path, er))?;
    root.present().map_err(|er| draw_err(path, er))
}
