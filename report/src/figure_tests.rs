//! The figures and the page checked on their content: the SVG's polylines and texts are read
//! back and measured (pixel jumps, tick labels, font sizes, legend swatches, colours).

use super::*;
use serde_json::json;

/// A run folder in the system's temp dir, removed when dropped.
struct Run(PathBuf);

impl Drop for Run {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

fn run(name: &str, cols: &Columns, summary: &serde_json::Value) -> (Run, Vec<PathBuf>) {
    let dir = std::env::temp_dir().join(format!("seahelm-fig-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let figs = write_figures(&dir, cols, summary).unwrap();
    (Run(dir), figs)
}

fn svg(figs: &[PathBuf], file: &str) -> String {
    let p = figs.iter().find(|p| p.ends_with(file)).unwrap();
    std::fs::read_to_string(p).unwrap()
}

struct Poly {
    stroke: String,
    pts: Vec<(f64, f64)>,
}

fn polylines(text: &str) -> Vec<Poly> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| Poly {
            stroke: n.attribute("stroke").unwrap_or("").to_string(),
            pts: n
                .attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect(),
        })
        .collect()
}

struct Label {
    x: f64,
    y: f64,
    text: String,
    size: f64,
}

fn texts(text: &str) -> Vec<Label> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| Label {
            x: n.attribute("x").unwrap_or("0").parse().unwrap(),
            y: n.attribute("y").unwrap_or("0").parse().unwrap(),
            text: n.text().unwrap_or("").trim().to_string(),
            size: n.attribute("font-size").unwrap_or("0").parse().unwrap(),
        })
        .collect()
}

/// The legend swatch left of the legend text `label`: its pieces (x from, x to) and colour.
fn swatch(text: &str, label: &str) -> (Vec<(f64, f64)>, Vec<String>) {
    let t = texts(text);
    let l = t
        .iter()
        .find(|l| l.text == label)
        .unwrap_or_else(|| panic!("no legend entry {label}"));
    let mut pieces = Vec::new();
    let mut colours = Vec::new();
    for p in polylines(text) {
        if p.pts.len() == 2
            && p.pts.iter().all(|q| (q.1 - l.y).abs() < 0.5)
            && p.pts[0].0 >= l.x - 45.0
            && p.pts[1].0 <= l.x
        {
            pieces.push((p.pts[0].0, p.pts[1].0));
            colours.push(p.stroke);
        }
    }
    pieces.sort_by(|a, b| a.0.total_cmp(&b.0));
    (pieces, colours)
}

fn t_col(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

#[test]
fn heading_wraps_are_broken_not_drawn_across_the_axis() {
    // A southbound leg: heading 180° ± 8°, wrapped into (−180, 180], so it crosses ±180° every
    // half period (about 160 wraps in 2000 samples); the demand is exactly 180° = −180°.
    let n = 2000;
    let t = t_col(n, 1.0);
    let wrap = |d: f64| (d + 180.0).rem_euclid(360.0) - 180.0;
    let heading: Vec<f64> = t
        .iter()
        .map(|&t| wrap(180.0 + 8.0 * (t * 0.5).sin()))
        .collect();
    let wraps = heading
        .windows(2)
        .filter(|w| (w[1] - w[0]).abs() > 180.0)
        .count();
    assert!(wraps > 100, "{wraps}");
    let demand: Vec<f64> = t
        .iter()
        .map(|&t| if (t as i64) % 2 == 0 { 180.0 } else { -180.0 })
        .collect();
    let cols = Columns::from_values(
        vec![
            ("t", t),
            ("navigation.heading_deg", heading),
            ("guidance.heading_deg", demand),
        ],
        vec![],
    );
    let (_run, figs) = run("heading", &cols, &serde_json::Value::Null);
    let text = svg(&figs, "heading.svg");
    let lines = polylines(&text);
    // The plot is about 250 px high: a segment that jumps more than half of it crosses the axis.
    let jumps: usize = lines
        .iter()
        .filter(|p| p.pts.len() > 2)
        .map(|p| {
            p.pts
                .windows(2)
                .filter(|w| (w[1].1 - w[0].1).abs() > 100.0)
                .count()
        })
        .sum();
    assert_eq!(jumps, 0, "segments jumping across the axis");
    // The data is drawn: traces hug both ends of the axis.
    let drawn: usize = lines
        .iter()
        .filter(|p| p.pts.len() > 2)
        .map(|p| p.pts.len())
        .sum();
    assert!(drawn > 1000, "{drawn}");
    // The axis is the compass, −180…180° every 90°.
    let labels: Vec<String> = texts(&text).into_iter().map(|l| l.text).collect();
    for tick in ["-180", "-90", "0", "90", "180"] {
        assert!(labels.iter().any(|l| l == tick), "{tick} in {labels:?}");
    }
}

#[test]
fn actuators_are_panelled_by_kind_in_their_units() {
    // Propellers at 45 rad/s, a fin at ±0.01 rad (0.573°): on one axis the fin is flat.
    let n = 600;
    let t = t_col(n, 1.0);
    let prop: Vec<f64> = t.iter().map(|_| 45.0).collect();
    let fin: Vec<f64> = t.iter().map(|&t| 0.01 * (t / 30.0).sin()).collect();
    let cols = Columns::from_values(
        vec![
            ("t", t),
            ("actuators.propeller_command", prop.clone()),
            ("actuators.propeller_measured", prop),
            ("actuators.rudder_command", fin.clone()),
            ("actuators.rudder_measured", fin),
        ],
        vec![],
    );
    let summary = json!({"plugins": [
        {"role": "effector.propeller", "id": "seahelm.effector.thruster"},
        {"role": "effector.rudder", "id": "seahelm.effector.control_surface"},
    ]});
    let (_run, figs) = run("actuators", &cols, &summary);
    let text = svg(&figs, "actuators.svg");
    let labels: Vec<Label> = texts(&text);
    let find = |s: &str| labels.iter().find(|l| l.text == s).map(|l| l.y);
    let (Some(y_thr), Some(y_fin)) = (
        find("propellers and thrusters (rad/s)"),
        find("planes and rudders (deg)"),
    ) else {
        panic!(
            "no panel per kind: {:?}",
            labels.iter().map(|l| &l.text).collect::<Vec<_>>()
        );
    };
    assert!(y_fin != y_thr);
    // The fin's panel is the control surfaces' (sorted: thrusters first), 300 px below. Its
    // trace spans most of the panel's height: ±0.573° on an axis of its own.
    let fin_panel_top = 40.0 + 300.0;
    let spans: Vec<f64> = polylines(&text)
        .iter()
        .filter(|p| p.pts.len() > 20 && p.pts.iter().all(|q| q.1 > fin_panel_top))
        .map(|p| {
            let ys = p.pts.iter().map(|q| q.1);
            ys.clone().fold(f64::MIN, f64::max) - ys.fold(f64::MAX, f64::min)
        })
        .collect();
    assert!(spans.iter().any(|&s| s > 150.0), "{spans:?}");
    // Its ticks are in degrees: ±0.5°.
    assert!(labels.iter().any(|l| l.text == "0.5"));
    assert!(labels.iter().any(|l| l.text == "-0.5"));
}

fn marker_summary() -> serde_json::Value {
    json!({
        "behaviours": [
            {"name": "tree/m/leg 1", "status": "success", "start_s": 0.0, "end_s": 200.0},
            {"name": "tree/m/leg 2", "status": "failure", "start_s": 200.0, "end_s": 400.0},
        ],
        "events": [
            {"t": 100.0, "kind": "nav_source", "detail": "ins → dead_reckoning_dvl"},
            {"t": 0.5, "kind": "actuator_fault", "detail": "rudder stuck"},
            {"t": 250.0, "kind": "health_tripped", "detail": "depth"},
            {"t": 300.0, "kind": "emergency", "detail": ""},
            {"t": 200.0, "kind": "behaviour_started", "detail": "tree/m/leg 2"},
        ],
    })
}

fn pitch_cols(n: usize) -> Columns {
    let t = t_col(n, 1.0);
    Columns::from_values(
        vec![
            (
                "guidance.pitch_deg",
                t.iter().map(|t| (t / 40.0).sin() * 10.0).collect(),
            ),
            (
                "navigation.pitch_deg",
                t.iter().map(|t| (t / 40.0).sin() * 9.0).collect(),
            ),
            ("goal.pitch_min_deg", vec![-15.0; n]),
            ("goal.pitch_max_deg", vec![15.0; n]),
            ("t", t),
        ],
        vec![],
    )
}

#[test]
fn markers_are_labelled_coloured_by_severity_and_unlike_the_limits() {
    let (_run, figs) = run("markers", &pitch_cols(400), &marker_summary());
    let text = svg(&figs, "pitch.svg");
    let labels: Vec<String> = texts(&text).into_iter().map(|l| l.text).collect();
    for l in [
        "actuator_fault",
        "leg 2",
        "nav_source",
        "health_tripped",
        "emergency",
        "behaviour switch",
        "event",
        "warning",
        "alarm",
    ] {
        assert!(labels.iter().any(|x| x == l), "{l} missing from {labels:?}");
    }
    // Where labels would collide, the alarm's is kept over the behaviour switch's.
    assert!(!labels.iter().any(|x| x == "leg 1"), "{labels:?}");
    // The behaviour_started event is the behaviour marker, not a second one.
    assert!(!labels.iter().any(|x| x == "behaviour_started"));
    // Vertical full-height lines are the markers: one colour per class, none a limit's.
    let markers: Vec<String> = polylines(&text)
        .into_iter()
        .filter(|p| {
            // (not the black y axis)
            p.stroke != "#000000"
                && p.pts.len() == 2
                && p.pts[0].0 == p.pts[1].0
                && (p.pts[0].1 - p.pts[1].1).abs() > 200.0
        })
        .map(|p| p.stroke)
        .collect();
    let mut classes = markers.clone();
    classes.sort();
    classes.dedup();
    assert_eq!(classes.len(), 4, "{classes:?}");
    let (_, limit) = swatch(&text, "pitch max θ_max");
    assert!(
        !classes.contains(&limit[0]),
        "limit {} is a marker colour",
        limit[0]
    );
}

#[test]
fn legend_swatches_keep_the_dash_style_and_colours_are_distinct() {
    let (_run, figs) = run("legend", &pitch_cols(300), &serde_json::Value::Null);
    let text = svg(&figs, "pitch.svg");
    let (dashed, c1) = swatch(&text, "pitch demand");
    let (solid, c2) = swatch(&text, "pitch");
    assert!(
        dashed.len() >= 2 && dashed.windows(2).all(|w| w[1].0 - w[0].1 >= 3.0),
        "{dashed:?}"
    );
    assert!(solid.windows(2).all(|w| w[1].0 == w[0].1), "{solid:?}");
    assert_ne!(c1[0], c2[0]);
    // Two dashed demands on one panel (depth demand and the demand after (6)) differ in colour.
    let n = 300;
    let t = t_col(n, 1.0);
    let cols = Columns::from_values(
        vec![
            ("navigation.depth_m", vec![20.0; n]),
            ("goal.target_depth_m", vec![30.0; n]),
            ("goal.safe_depth_m", vec![25.0; n]),
            ("navigation.altitude_m", vec![30.0; n]),
            ("goal.min_altitude_m", vec![25.0; n]),
            ("t", t),
        ],
        vec![],
    );
    let (_run, figs) = run("legend-depth", &cols, &serde_json::Value::Null);
    let text = svg(&figs, "depth.svg");
    let (p1, a) = swatch(&text, "depth demand d_des");
    let (p2, b) = swatch(&text, "demand after (6)");
    assert!(p1.len() == 3 && p2.len() == 3);
    assert_ne!(a[0], b[0]);
}

#[test]
fn a_constant_series_gets_a_range_and_no_negative_zero() {
    let n = 200;
    let cols = Columns::from_values(
        vec![
            ("guidance.sway_mps", vec![0.0; n]),
            ("navigation.v_mps", vec![-0.0; n]),
            ("t", t_col(n, 1.0)),
        ],
        vec![],
    );
    let (_run, figs) = run("constant", &cols, &serde_json::Value::Null);
    let labels: Vec<String> = figs
        .iter()
        .flat_map(|f| texts(&std::fs::read_to_string(f).unwrap()))
        .map(|l| l.text)
        .collect();
    let negative_zero = |s: &String| {
        s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') && s.len() > 1
    };
    assert!(!labels.iter().any(negative_zero), "{labels:?}");
    let text = svg(&figs, "surge_sway.svg");
    let ticks: Vec<String> = texts(&text).into_iter().map(|l| l.text).collect();
    for tick in ["-1.0", "0.0", "1.0"] {
        assert!(ticks.iter().any(|l| l == tick), "{tick} in {ticks:?}");
    }
}

#[test]
fn every_text_is_at_least_12_px() {
    let (_run, figs) = run("fonts", &pitch_cols(100), &marker_summary());
    for f in &figs {
        for l in texts(&std::fs::read_to_string(f).unwrap()) {
            assert!(
                l.size >= 12.0,
                "{}: {} at {} px",
                f.display(),
                l.text,
                l.size
            );
        }
    }
}

/// Ten hours of a cross-track error, one sample every 10 s.
fn ten_hours() -> Columns {
    let t = t_col(3601, 10.0);
    Columns::from_values(
        vec![
            (
                "guidance.cross_track_m",
                t.iter().map(|t| (t / 900.0).sin()).collect(),
            ),
            ("t", t),
        ],
        vec![],
    )
}

/// A ten-hour real-time flight that started at 21:00 UTC: its hour ticks also read the time of
/// day, through midnight; the same flight simulated as fast as it goes keeps no clock.
#[test]
fn a_long_real_time_flight_labels_its_hours_with_the_utc_time_of_day() {
    let cols = ten_hours();
    let real = serde_json::json!({
        "started_utc": "2026-12-23T21:00:00.000Z",
        "clock_rate": 1.0,
    });
    let (_run, figs) = run("ten-hours-clock", &cols, &real);
    let labels: Vec<String> = texts(&svg(&figs, "cross_track.svg"))
        .into_iter()
        .map(|l| l.text)
        .collect();
    assert!(
        labels
            .iter()
            .any(|l| l == "elapsed time (h:mm), and (UTC time of day)"),
        "{labels:?}"
    );
    for tick in ["0:00 (21:00)", "3:00 (00:00)", "10:00 (07:00)"] {
        assert!(labels.iter().any(|l| l == tick), "{tick} in {labels:?}");
    }
    let fast = serde_json::json!({
        "started_utc": "2026-12-23T21:00:00.000Z",
        "clock_rate": null,
    });
    let (_run, figs) = run("ten-hours-fast", &cols, &fast);
    let labels: Vec<String> = texts(&svg(&figs, "cross_track.svg"))
        .into_iter()
        .map(|l| l.text)
        .collect();
    assert!(labels.iter().any(|l| l == "3:00"), "{labels:?}");
    assert!(
        !labels.iter().any(|l| l.starts_with("3:00 (")),
        "{labels:?}"
    );
}

#[test]
fn a_ten_hour_mission_has_an_elapsed_hh_mm_axis() {
    let cols = ten_hours();
    let (_run, figs) = run("ten-hours", &cols, &serde_json::Value::Null);
    let labels: Vec<String> = texts(&svg(&figs, "cross_track.svg"))
        .into_iter()
        .map(|l| l.text)
        .collect();
    assert!(labels.iter().any(|l| l == "elapsed time (h:mm)"));
    for tick in ["0:00", "1:00", "5:00", "10:00"] {
        assert!(labels.iter().any(|l| l == tick), "{tick} in {labels:?}");
    }
    assert!(
        !labels
            .iter()
            .any(|l| l.parse::<f64>().is_ok_and(|v| v >= 1000.0)),
        "{labels:?}"
    );
}

#[test]
fn a_single_spike_survives_in_the_figure() {
    // 100 000 samples of zero cross-track error and one of 50 m: stride decimation (every 25th)
    // would drop it.
    let n = 100_000;
    let y: Vec<f64> = (0..n)
        .map(|i| if i == 61_237 { 50.0 } else { 0.0 })
        .collect();
    let cols = Columns::from_values(
        vec![("guidance.cross_track_m", y), ("t", t_col(n, 0.1))],
        vec![],
    );
    let (_run, figs) = run("spike", &cols, &serde_json::Value::Null);
    let text = svg(&figs, "cross_track.svg");
    let series = polylines(&text)
        .into_iter()
        .filter(|p| p.pts.len() > 100)
        .collect::<Vec<_>>();
    assert_eq!(series.len(), 1);
    let ys: Vec<f64> = series[0].pts.iter().map(|p| p.1).collect();
    let base = ys[0];
    let top = ys.iter().copied().fold(f64::MAX, f64::min);
    // The spike reaches the top of the data range, about 200 px above the zero line.
    assert!(base - top > 150.0, "spike drawn {} px high", base - top);
    assert!(series[0].pts.len() <= 4002);
}

#[test]
fn depth_shows_the_seabed_and_the_safe_depth_and_its_rate_is_drawn() {
    // Descending at 0.5 m/s over a 100 m seabed with h_des = 30 m: d_safe = 70 m.
    let n = 100;
    let t = t_col(n, 1.0);
    let depth: Vec<f64> = t.iter().map(|t| 0.5 * t).collect();
    let altitude: Vec<f64> = depth.iter().map(|d| 100.0 - d).collect();
    let safe = figures::safe_depth(&depth, &altitude, &vec![30.0; n]);
    assert!(safe.iter().all(|&s| (s - 70.0).abs() < 1e-9));
    assert!(figures::safe_depth(&[10.0], &[15.0], &[30.0])[0] == 0.0);
    assert!(figures::safe_depth(&[10.0], &[f64::NAN], &[30.0])[0].is_nan());
    assert!(figures::safe_depth(&[10.0], &[15.0], &[0.0])[0].is_nan());
    // A 10 s window at 1 Hz: 5 samples either side.
    let rate = figures::rate(&t, &depth, 10.0);
    assert!(rate[..5].iter().chain(&rate[n - 5..]).all(|r| r.is_nan()));
    assert!(rate[5..n - 5].iter().all(|&r| (r - 0.5).abs() < 1e-12));
    // On a sinusoid d = 10 sin(t/60) the windowed difference is 10/60 cos(t/60) to within
    // the window's (5/60)²/6 relative error.
    let sine: Vec<f64> = t.iter().map(|t| 10.0 * (t / 60.0).sin()).collect();
    let r = figures::rate(&t, &sine, 10.0);
    for i in 5..n - 5 {
        let want = 10.0 / 60.0 * (t[i] / 60.0).cos();
        assert!(
            (r[i] - want).abs() < 2e-3 * 10.0 / 60.0 + 1e-12,
            "{i}: {} {want}",
            r[i]
        );
    }
    let cols = Columns::from_values(
        vec![
            ("navigation.depth_m", depth.clone()),
            ("navigation.altitude_m", altitude.clone()),
            ("truth.depth_m", depth),
            ("truth.altitude_m", altitude),
            ("goal.min_altitude_m", vec![30.0; n]),
            ("t", t),
        ],
        vec![],
    );
    let (_run, figs) = run("depth", &cols, &serde_json::Value::Null);
    let labels: Vec<String> = texts(&svg(&figs, "depth.svg"))
        .into_iter()
        .map(|l| l.text)
        .collect();
    for l in [
        "seabed d̂ + ĥ",
        "true seabed",
        "safe depth (6): d̂ + ĥ − h_des",
    ] {
        assert!(labels.iter().any(|x| x == l), "{l}");
    }
    let rate_svg = svg(&figs, "depth_rate.svg");
    assert!(texts(&rate_svg)
        .iter()
        .any(|l| l.text == "depth rate (m/s, + descending)"));
    assert!(polylines(&rate_svg).iter().any(|p| p.pts.len() > 50));
}

#[test]
fn the_track_has_a_colour_per_behaviour_and_start_and_end_markers() {
    let n = 300;
    let t = t_col(n, 1.0);
    let names: Vec<String> = (0..n)
        .map(|i| format!("tree/m/leg {}", i / 100 + 1))
        .collect();
    let north: Vec<f64> = t
        .iter()
        .map(|t| if *t < 100.0 { *t } else { 100.0 })
        .collect();
    let east: Vec<f64> = t
        .iter()
        .map(|t| if *t < 100.0 { 0.0 } else { t - 100.0 })
        .collect();
    let cols = Columns::from_values(
        vec![
            ("navigation.north_m", north.clone()),
            ("navigation.east_m", east.clone()),
            ("truth.north_m", north),
            ("truth.east_m", east),
            ("t", t),
        ],
        vec![("helm.behaviour", names)],
    );
    let (_run, figs) = run("track", &cols, &serde_json::Value::Null);
    let text = svg(&figs, "track.svg");
    let mut colours: Vec<String> = polylines(&text)
        .into_iter()
        .filter(|p| p.pts.len() > 20)
        .map(|p| p.stroke)
        .collect();
    colours.sort();
    colours.dedup();
    // Three legs and the grey true track.
    assert_eq!(colours.len(), 4, "{colours:?}");
    let labels: Vec<String> = texts(&text).into_iter().map(|l| l.text).collect();
    for l in ["start", "end", "leg 1", "leg 2", "leg 3"] {
        assert!(labels.iter().any(|x| x == l), "{l} in {labels:?}");
    }
}

#[test]
fn the_page_inlines_zoomable_figures_with_human_numbers_and_no_network() {
    let summary = json!({
        "mission": "M", "vehicle": "V", "outcome": "completed",
        "sim_time_s": 8781.800000000001, "wall_time_s": 4.178754087,
        "behaviours": [{"name": "leg 1", "status": "success", "start_s": 242.8, "end_s": 1696.3000000000002}],
        "events": [{"t": 1696.3000000000002, "kind": "nav_source", "detail": "x"}],
        "metrics": {"cross_track_rms_m": 8.635871930450858, "distance_m": 9632.693080535646,
                    "steady_pitch_error_ascent_deg": null},
    });
    let (run_dir, figs) = run("page", &pitch_cols(100), &summary);
    let html = html::index(&summary, &figs).unwrap();
    std::fs::write(run_dir.0.join("index.html"), &html).unwrap();
    for good in [
        "1696.3 s", "8.636 m", "9633 m", "2:26:22", "0:28:16", "0:24:14", "0:04:03",
    ] {
        assert!(html.contains(good), "{good} missing");
    }
    for bad in [
        "1696.3000000000002",
        "8781.800000000001",
        "8.635871930450858",
    ] {
        assert!(!html.contains(bad), "{bad} on the page");
    }
    assert_eq!(html.matches("<svg").count(), figs.len());
    assert!(html.contains("<script>") && html.contains("viewBox") && html.contains("wheel"));
    assert!(
        !html.contains("https:") && !html.contains(" src="),
        "nothing is fetched"
    );
    assert!(html::ZOOM_JS.len() < 2000, "{}", html::ZOOM_JS.len());
}
