//! Drawing the report's figures with plotters' SVG backend (no system fonts needed).
//!
//! Conventions every figure keeps, so an engineer reads them the same way:
//! - measured values are solid lines, demands dashed, limits thin near-black dashes; a legend
//!   swatch is drawn in its series' own dash style and colour;
//! - series colours come from a palette that holds no grey, amber, orange or red: those are
//!   the time markers' (behaviour switch, event, warning, alarm), so a limit or a series is
//!   never mistaken for an event;
//! - text is at least 12 px; legends sit beside the plot, never over the data;
//! - angles that wrap at ±180° (heading) are broken where consecutive samples differ by more
//!   than 180°, instead of drawing a vertical line across the axis: the axis stays the compass
//!   reading an operator compares with the vehicle's, and a southbound leg whose heading
//!   dithers across ±180° is drawn as two traces hugging the axis ends;
//! - long series are decimated by min/max per bucket (`decimate`), so spikes survive.

use super::{Marker, MarkerClass, ReportError};
use crate::decimate;
use crate::format;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

/// A linear axis with the ticks we chose (round values, h:mm on long runs) instead of
/// plotters' own; its labels come from the mesh's formatter.
#[derive(Clone)]
struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

fn ticked(from: f64, to: f64, ticks: Vec<f64>) -> Ticked {
    Ticked {
        inner: (from..to).into(),
        ticks,
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(v, limit)
    }

    fn key_points<H: KeyPointHint>(&self, _: H) -> Vec<f64> {
        self.ticks.clone()
    }
}

/// Font size given to plotters; its SVG backend writes 0.806 of it (16 → 12.9 px).
pub const FONT: f64 = 16.0;
const TITLE_FONT: f64 = 22.0;
/// Width of a figure, of its legend column, and height of one panel, px.
const WIDTH: u32 = 1200;
const LEGEND_W: u32 = 260;
const PANEL_H: u32 = 300;
const TITLE_H: u32 = 40;
/// Points kept per series at most (two per bucket).
const BUCKETS: usize = 2000;

/// Series colours: Okabe–Ito's colour-blind-safe blue, bluish green, reddish purple and sky
/// blue, then brown and black-olive; no amber, orange, red or grey (the markers' colours).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(140, 86, 75),
    RGBColor(60, 60, 140),
];
/// Limits (θ_min, θ_max, minimum altitude, acceptance radius).
pub const LIMIT: RGBColor = RGBColor(40, 40, 40);

impl MarkerClass {
    pub fn colour(self) -> RGBColor {
        match self {
            MarkerClass::Behaviour => RGBColor(175, 175, 175),
            MarkerClass::Event => RGBColor(230, 170, 0),
            MarkerClass::Warning => RGBColor(245, 110, 0),
            MarkerClass::Alarm => RGBColor(215, 0, 0),
        }
    }

    pub fn legend(self) -> &'static str {
        match self {
            MarkerClass::Behaviour => "behaviour switch",
            MarkerClass::Event => "event",
            MarkerClass::Warning => "warning",
            MarkerClass::Alarm => "alarm",
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Line {
    /// A measured or estimated value.
    Solid,
    /// A demand.
    Dashed,
    /// A limit or constraint.
    Limit,
}

/// One line on a panel.
pub struct Series {
    pub label: String,
    pub values: Vec<f64>,
    pub line: Line,
    /// Degrees that wrap at ±180°: broken where consecutive samples jump by more than 180°.
    pub wraps: bool,
    /// A colour of its own (an actuator's command and measurement share one).
    pub colour: Option<RGBColor>,
}

impl Series {
    pub fn new(label: &str, values: Vec<f64>, line: Line) -> Series {
        Series {
            label: label.into(),
            values,
            line,
            wraps: false,
            colour: None,
        }
    }
}

/// A panel: its y-axis description (quantity and unit) and its series.
pub struct Panel {
    pub ylabel: String,
    pub series: Vec<Series>,
    /// Draw the y axis downwards (depth).
    pub invert: bool,
    /// A fixed y range (heading: −180…180°).
    pub fixed: Option<(f64, f64)>,
}

impl Panel {
    pub fn new(ylabel: &str, series: Vec<Series>) -> Panel {
        Panel {
            ylabel: ylabel.into(),
            series,
            invert: false,
            fixed: None,
        }
    }
}

/// A figure of one or more stacked panels sharing the time axis.
pub struct Figure {
    pub file: &'static str,
    pub title: String,
    pub panels: Vec<Panel>,
}

fn draw_err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The y range of a panel: the data's with 5 % margins; a constant series gets ±10 % of its
/// value (at least ±1) around it, so it is drawn mid-panel on round ticks.
pub fn y_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-9 * lo.abs().max(1.0) {
        let half = (lo.abs() * 0.1).max(1.0);
        return (lo - half, hi + half);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Unbroken runs of (t, y): split at missing samples (inactive set-points, lost altitude) and,
/// for wrapping angles, where |Δy| > 180°.
pub fn pieces(t: &[f64], y: &[f64], wraps: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&ti, &yi) in t.iter().zip(y) {
        let Some(cur) = out.last_mut() else { break };
        if !(yi.is_finite() && ti.is_finite()) {
            if !cur.is_empty() {
                out.push(Vec::new());
            }
            continue;
        }
        if wraps && cur.last().is_some_and(|p| (yi - p.1).abs() > 180.0) {
            out.push(vec![(ti, yi)]);
        } else {
            cur.push((ti, yi));
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// The runs of a series, decimated together to about `BUCKETS` buckets.
fn drawable(t: &[f64], y: &[f64], wraps: bool) -> Vec<Vec<(f64, f64)>> {
    let runs = pieces(t, y, wraps);
    let total: usize = runs.iter().map(Vec::len).sum();
    let per_bucket = total.div_ceil(BUCKETS).max(1);
    runs.into_iter()
        .map(|r| {
            let b = r.len().div_ceil(per_bucket);
            decimate::min_max(&r, b)
        })
        .collect()
}

fn line_style(colour: RGBColor, line: Line) -> ShapeStyle {
    match line {
        Line::Solid | Line::Dashed => colour.stroke_width(2),
        Line::Limit => colour.stroke_width(2),
    }
}

/// A legend swatch, 30 px wide, in the series' dash style: three contiguous pieces when solid,
/// three dashes with gaps otherwise.
fn swatch(x: i32, y: i32, colour: RGBColor, line: Line) -> [PathElement<(i32, i32)>; 3] {
    let spans = match line {
        Line::Solid => [(0, 10), (10, 20), (20, 30)],
        Line::Dashed => [(0, 8), (12, 20), (24, 30)],
        Line::Limit => [(0, 5), (10, 15), (20, 25)],
    };
    spans.map(|(a, b)| PathElement::new(vec![(x + a, y), (x + b, y)], line_style(colour, line)))
}

/// A legend entry: label, colour, line.
pub type Entry = (String, RGBColor, Line);

/// Draws a legend column into `area` (pixel coordinates).
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[Entry],
) -> Result<(), String> {
    let text = TextStyle::from(("sans-serif", FONT).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (label, colour, line)) in entries.iter().enumerate() {
        let y = 24 + 22 * i as i32;
        for piece in swatch(10, y, *colour, *line) {
            area.draw(&piece).map_err(|e| e.to_string())?;
        }
        area.draw(&Text::new(label.clone(), (48, y), text.clone()))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Colour of each series of a panel: its own, else the palette in order.
fn colours(series: &[Series]) -> Vec<RGBColor> {
    let mut next = 0;
    series
        .iter()
        .map(|s| match (s.colour, s.line) {
            (Some(c), _) => c,
            (None, Line::Limit) => LIMIT,
            (None, _) => {
                next += 1;
                PALETTE[(next - 1) % PALETTE.len()]
            }
        })
        .collect()
}

/// A marker's short label: the last part of a behaviour's path, an event's kind.
fn short(label: &str) -> &str {
    label.rsplit('/').next().unwrap_or(label)
}

pub fn time_plot(
    path: &Path,
    fig: &Figure,
    t: &[f64],
    marks: &[Marker],
    clock: Option<&format::Clock>,
) -> Result<(), ReportError> {
    let err = |e: &dyn std::fmt::Display| draw_err(path, e);
    let (t0, t1) = t
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (t0, t1) = if t0 < t1 { (t0, t1) } else { (0.0, 1.0) };
    let (xticks, axis) = format::time_ticks(t0, t1);
    let height = PANEL_H * fig.panels.len().max(1) as u32 + TITLE_H;
    let root = SVGBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(&fig.title, ("sans-serif", TITLE_FONT))
        .map_err(|e| err(&e))?;
    let (plots, legends) = root.split_horizontally(WIDTH - LEGEND_W);
    let areas = plots.split_evenly((fig.panels.len().max(1), 1));
    let legend_areas = legends.split_evenly((fig.panels.len().max(1), 1));
    let mut classes: Vec<MarkerClass> = marks.iter().map(|m| m.class).collect();
    classes.sort();
    classes.dedup();
    for (k, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let (lo, hi) = panel
            .fixed
            .unwrap_or_else(|| y_range(panel.series.iter().flat_map(|s| s.values.iter().copied())));
        let (yticks, decimals) = match panel.fixed {
            Some((a, b)) if (b - a - 360.0).abs() < 1e-9 => {
                ((0..=4).map(|i| a + 90.0 * i as f64).collect(), 0)
            }
            _ => format::ticks(lo, hi, 6),
        };
        let (ylo, yhi) = if panel.invert { (hi, lo) } else { (lo, hi) };
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(50)
            .y_label_area_size(85)
            .build_cartesian_2d(ticked(t0, t1, xticks.clone()), ticked(ylo, yhi, yticks))
            .map_err(|e| err(&e))?;
        let xfmt = |v: &f64| axis.label(*v, clock);
        let yfmt = |v: &f64| format::fixed(*v, decimals);
        chart
            .configure_mesh()
            .x_desc(axis.description(clock))
            .y_desc(panel.ylabel.as_str())
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .label_style(("sans-serif", FONT))
            .axis_desc_style(("sans-serif", FONT))
            .bold_line_style(RGBColor(228, 228, 228))
            .draw()
            .map_err(|e| err(&e))?;
        let label_font = ("sans-serif", FONT).into_font();
        for m in marks {
            let colour = m.class.colour();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(m.t, ylo), (m.t, yhi)],
                    colour.stroke_width(if m.class == MarkerClass::Behaviour {
                        1
                    } else {
                        2
                    }),
                )))
                .map_err(|e| err(&e))?;
        }
        // Labels on the top panel, rotated to read downwards, none closer than 16 px to
        // another: alarms first, then warnings, events and behaviour switches, each in time
        // order. Drawn after the data so no trace hides them.
        let mut labels: Vec<(f64, String, RGBColor)> = Vec::new();
        if k == 0 {
            let mut order: Vec<&Marker> = marks.iter().collect();
            order.sort_by(|a, b| b.class.cmp(&a.class).then(a.t.total_cmp(&b.t)));
            let mut placed: Vec<i32> = Vec::new();
            for m in order {
                let px = chart.backend_coord(&(m.t, yhi)).0;
                if placed.iter().any(|p| (p - px).abs() < 16) {
                    continue;
                }
                placed.push(px);
                let text_colour = if m.class == MarkerClass::Behaviour {
                    RGBColor(90, 90, 90)
                } else {
                    m.class.colour()
                };
                labels.push((m.t, short(&m.label).to_string(), text_colour));
            }
        }
        let cols = colours(&panel.series);
        let mut entries: Vec<Entry> = Vec::new();
        for (s, &colour) in panel.series.iter().zip(&cols) {
            if !s.values.iter().any(|v| v.is_finite()) {
                continue;
            }
            let style = line_style(colour, s.line);
            for run in drawable(t, &s.values, s.wraps) {
                match s.line {
                    Line::Solid => chart.draw_series(LineSeries::new(run, style)),
                    Line::Dashed => chart.draw_series(DashedLineSeries::new(run, 8, 4, style)),
                    Line::Limit => chart.draw_series(DashedLineSeries::new(run, 5, 5, style)),
                }
                .map_err(|e| err(&e))?;
            }
            entries.push((s.label.clone(), colour, s.line));
        }
        for (t, text, colour) in labels {
            let style = TextStyle::from(label_font.clone())
                .transform(FontTransform::Rotate90)
                .color(&colour);
            // A translucent white band behind the text (rotated, it runs down from the anchor
            // and its glyphs stand to the left of it), so a trace under it does not hide it.
            let len = (text.chars().count() as f64 * 0.6 * FONT * 0.806).ceil() as i32;
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((t, yhi))
                        + Rectangle::new([(3, 3), (17, 6 + len)], WHITE.mix(0.75).filled())
                        + Text::new(text, (16, 4), style),
                ))
                .map_err(|e| err(&e))?;
        }
        if k == 0 {
            for c in &classes {
                entries.push((c.legend().to_string(), c.colour(), Line::Solid));
            }
        }
        legend(&legend_areas[k], &entries).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

/// One leg of the track figure: a behaviour's name, the planned legs it flew and the
/// estimated track while it ran.
pub struct Leg {
    pub name: String,
    pub planned: Vec<[(f64, f64); 2]>,
    pub flown: Vec<Vec<(f64, f64)>>,
}

/// Planned against estimated track on the north–east plane, one colour per behaviour (cf.
/// Fig. 20), the true track in grey, start and end marked. East is the horizontal axis and
/// north the vertical one, as on a chart; both in m from the mission origin.
pub fn track(
    path: &Path,
    legs: &[Leg],
    truth: &[(f64, f64)],
    start: Option<(f64, f64)>,
    end: Option<(f64, f64)>,
) -> Result<(), ReportError> {
    let err = |e: &dyn std::fmt::Display| draw_err(path, e);
    // Every point drawn: the legs' planned and flown tracks and the true track.
    let points = || {
        legs.iter()
            .flat_map(|l| l.planned.iter().flatten().chain(l.flown.iter().flatten()))
            .chain(truth.iter())
    };
    let (x0, x1) = y_range(points().map(|p| p.0));
    let (y0, y1) = y_range(points().map(|p| p.1));
    // Equal scales on both axes, so tracks keep their shape.
    let span = (x1 - x0).max(y1 - y0);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (x0, x1, y0, y1) = (
        cx - span / 2.0,
        cx + span / 2.0,
        cy - span / 2.0,
        cy + span / 2.0,
    );
    let (xt, xd) = format::ticks(x0, x1, 8);
    let (yt, yd) = format::ticks(y0, y1, 8);
    let root = SVGBackend::new(path, (WIDTH, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(
            "Planned against estimated track, by behaviour (cf. Figs. 12, 17, 20)",
            ("sans-serif", TITLE_FONT),
        )
        .map_err(|e| err(&e))?;
    let (plot, legend_area) = root.split_horizontally(WIDTH - 340);
    let mut chart = ChartBuilder::on(&plot)
        .margin(10)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(ticked(x0, x1, xt), ticked(y0, y1, yt))
        .map_err(|e| err(&e))?;
    let xfmt = |v: &f64| format::fixed(*v, xd);
    let yfmt = |v: &f64| format::fixed(*v, yd);
    chart
        .configure_mesh()
        .x_desc("east (m)")
        .y_desc("north (m)")
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(("sans-serif", FONT))
        .axis_desc_style(("sans-serif", FONT))
        .bold_line_style(RGBColor(228, 228, 228))
        .draw()
        .map_err(|e| err(&e))?;
    let grey = RGBColor(165, 165, 165);
    let mut entries: Vec<Entry> = Vec::new();
    if !truth.is_empty() {
        let pts = decimate_path(truth);
        chart
            .draw_series(LineSeries::new(pts, grey.stroke_width(1)))
            .map_err(|e| err(&e))?;
        entries.push(("true track (simulator)".into(), grey, Line::Solid));
    }
    for (i, leg) in legs.iter().enumerate() {
        let colour = LEG_COLOURS[i % LEG_COLOURS.len()];
        for l in &leg.planned {
            chart
                .draw_series(DashedLineSeries::new(
                    l.to_vec(),
                    8,
                    4,
                    colour.stroke_width(2),
                ))
                .map_err(|e| err(&e))?;
            chart
                .draw_series(l.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(|e| err(&e))?;
        }
        for run in &leg.flown {
            chart
                .draw_series(LineSeries::new(decimate_path(run), colour.stroke_width(2)))
                .map_err(|e| err(&e))?;
        }
        entries.push((short(&leg.name).to_string(), colour, Line::Solid));
    }
    entries.push(("planned (dashed)".into(), LIMIT, Line::Dashed));
    let text = TextStyle::from(("sans-serif", FONT).into_font()).color(&BLACK);
    for (label, p, filled) in [("start", start, false), ("end", end, true)] {
        let Some(p) = p else { continue };
        let style = if filled {
            BLACK.filled()
        } else {
            BLACK.stroke_width(3)
        };
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(p)
                    + Rectangle::new([(-7, -7), (7, 7)], style)
                    + Text::new(label.to_string(), (10, -20), text.clone()),
            ))
            .map_err(|e| err(&e))?;
    }
    legend(&legend_area, &entries).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// One colour per behaviour on the track: the series palette, then more of Okabe–Ito and
/// Tableau's, never grey (the true track) or black (start, end).
const LEG_COLOURS: [RGBColor; 10] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(140, 86, 75),
    RGBColor(148, 103, 189),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A path on the plane thinned to a few thousand points: the samples that are the extremes of
/// north or of east in their bucket of the sample order, so no excursion is cut off.
fn decimate_path(p: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if p.len() <= 2 * BUCKETS {
        return p.to_vec();
    }
    let mut keep: Vec<usize> = Vec::new();
    for coord in [0, 1] {
        let idx: Vec<(f64, f64)> = p
            .iter()
            .enumerate()
            .map(|(i, q)| (i as f64, if coord == 0 { q.0 } else { q.1 }))
            .collect();
        keep.extend(
            decimate::min_max(&idx, BUCKETS / 2)
                .into_iter()
                .map(|(i, _)| i as usize),
        );
    }
    keep.sort_unstable();
    keep.dedup();
    keep.into_iter().map(|i| p[i]).collect()
}
