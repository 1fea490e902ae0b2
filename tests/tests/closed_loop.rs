//! Closed loop through the real `.so` plugins and the simulator, on fixed goals:
//! single-behaviour missions in `tests/scenarios/`, judged on their telemetry.

mod common;

use std::collections::HashMap;
use std::path::Path;

/// The telemetry table of a run: column name → values (NaN where empty), plus the behaviour
/// name of each row.
struct Table {
    cols: HashMap<String, Vec<f64>>,
    behaviour: Vec<String>,
}

impl Table {
    fn col(&self, name: &str) -> &[f64] {
        self.cols
            .get(name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
}

fn fly(mission: &Path, extra: &[&str]) -> (Table, serde_json::Value, tempfile::TempDir) {
    let out = tempfile::tempdir().unwrap();
    let mut args = vec![
        "run",
        mission.to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
        "--telemetry-period",
        "0.5",
    ];
    args.extend_from_slice(extra);
    let o = common::seahelm(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{} did not complete: {}",
        mission.display(),
        common::stderr(&o)
    );
    let mut rd = csv::Reader::from_path(out.path().join("telemetry.csv")).unwrap();
    let headers: Vec<String> = rd.headers().unwrap().iter().map(str::to_string).collect();
    let b = headers.iter().position(|h| h == "helm.behaviour").unwrap();
    let mut cols: HashMap<String, Vec<f64>> =
        headers.iter().map(|h| (h.clone(), Vec::new())).collect();
    let mut behaviour = Vec::new();
    for r in rd.records() {
        let r = r.unwrap();
        for (h, cell) in headers.iter().zip(r.iter()) {
            cols.get_mut(h)
                .unwrap()
                .push(cell.parse().unwrap_or(f64::NAN));
        }
        behaviour.push(r[b].to_string());
    }
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap())
            .unwrap();
    (Table { cols, behaviour }, summary, out)
}

fn scenario(name: &str) -> std::path::PathBuf {
    common::root().join("tests/scenarios").join(name)
}

/// |cross-track| over the steady part of the 2 km track (north 1.2–1.95 km).
fn steady_cross_track(t: &Table) -> Vec<f64> {
    let north = t.col("navigation.north_m");
    let xt = t.col("guidance.cross_track_m");
    north
        .iter()
        .zip(xt)
        .filter(|(n, x)| (1200.0..1950.0).contains(*n) && x.is_finite())
        .map(|(_, x)| x.abs())
        .collect()
}

#[test]
fn the_integral_cross_track_term_removes_the_steady_error_of_a_cross_current() {
    let (on, _, _d1) = fly(&scenario("cross-current.yaml"), &[]);
    let steady_on = steady_cross_track(&on);
    assert!(steady_on.len() > 100);
    let worst_on = steady_on.iter().cloned().fold(0.0, f64::max);
    assert!(
        worst_on < 1.0,
        "with (9) on, steady |cross-track| reaches {worst_on:.2} m"
    );

    // The same track with the term off: plain track following settles off the track, where
    // the look-ahead geometry balances the current (50 m · tan(asin(0.3/1.1)) ≈ 14 m).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scenario("cross-current.yaml")).unwrap();
    let vehicle = common::root().join("vehicles/autosub5.yaml");
    let off = text
        .replace("integral_cross_track: true", "integral_cross_track: false")
        .replace(
            "vehicle: autosub5",
            &format!("vehicle: {}", vehicle.display()),
        );
    let off_path = dir.path().join("cross-current-off.yaml");
    std::fs::write(&off_path, off).unwrap();
    let (off, _, _d2) = fly(&off_path, &[]);
    let steady_off = steady_cross_track(&off);
    let mean_off = steady_off.iter().sum::<f64>() / steady_off.len() as f64;
    assert!(
        mean_off > 8.0,
        "without (9) the steady error is only {mean_off:.2} m"
    );
    assert!(mean_off > 10.0 * worst_on);
}

#[test]
fn alr_dives_from_the_surface_to_500_m_and_holds_it_within_2_m() {
    let (t, s, _d) = fly(&scenario("alr-dive-500.yaml"), &[]);
    let depth = t.col("truth.depth_m");
    assert!(depth[0] < 1.0, "starts at the surface");
    let reached = depth
        .iter()
        .position(|d| (d - 500.0).abs() < 2.0)
        .expect("500 m is reached");
    let worst = depth[reached..]
        .iter()
        .map(|d| (d - 500.0).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 2.0,
        "after reaching 500 m the depth strays {worst:.2} m"
    );
    assert!(s["metrics"]["max_depth_m"].as_f64().unwrap() < 502.0);
}

#[test]
fn ah1_holds_2_m_and_its_heading_while_strafing_at_0_3_m_s() {
    let (t, _, _d) = fly(&scenario("ah1-strafe.yaml"), &[]);
    let rows: Vec<usize> = (0..t.behaviour.len())
        .filter(|&i| t.behaviour[i].ends_with("strafe north"))
        .collect();
    assert!(
        rows.len() > 60,
        "the strafe leg ran for {} records",
        rows.len()
    );
    let steady = &rows[rows.len() / 3..];
    let (depth, heading) = (t.col("truth.depth_m"), t.col("navigation.heading_deg"));
    let (u, v) = (t.col("navigation.u_mps"), t.col("navigation.v_mps"));
    for &i in steady {
        assert!(
            (depth[i] - 2.0).abs() <= 0.2,
            "depth {:.3} m at row {i}",
            depth[i]
        );
        assert!(
            (heading[i] - 60.0).abs() <= 2.0,
            "heading {:.2}° at row {i}",
            heading[i]
        );
    }
    // Moving north while pointing 60° east of north: mostly sway, at about 0.3 m/s.
    let last = *steady.last().unwrap();
    let speed = (u[last].powi(2) + v[last].powi(2)).sqrt();
    assert!((speed - 0.3).abs() < 0.05, "speed {speed:.3} m/s");
    assert!(v[last] < -0.2, "not strafing to port: v = {:.3}", v[last]);
}

#[test]
fn autosub5_holds_50_m_altitude_over_a_sloping_seabed() {
    let (t, _, _d) = fly(&scenario("as5-altitude.yaml"), &[]);
    let north = t.col("truth.north_m");
    let alt = t.col("truth.altitude_m");
    let steady: Vec<f64> = north
        .iter()
        .zip(alt)
        .filter(|(n, _)| (800.0..2900.0).contains(*n))
        .map(|(_, a)| *a)
        .collect();
    assert!(steady.len() > 100);
    for a in &steady {
        assert!((a - 50.0).abs() <= 5.0, "altitude {a:.2} m");
    }
}
