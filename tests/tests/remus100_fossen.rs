//! `vehicles/remus100.yaml` flown open loop by `seahelm replay` against Fossen's REMUS 100
//! model (MSS `remus100.m`, revision 2024-06-23), written out independently in
//! `tools/remus100_reference/remus100_fossen.py`, which also wrote the commands and the
//! reference trajectories this test reads (numpy is not needed here). The manoeuvres, all at
//! 1300 rpm from rest at 20 m: fins at zero for 120 s (steady speed, trim), a 10° rudder step
//! for 200 s (turning diameter), a 5° stern-plane step for 120 s (dive rate). Each figure is
//! computed the same way from both trajectories and must agree within 10 %; the trim must
//! stay within 1° of level after the first 20 s, as Fossen's does.

mod common;

use common::{root, seahelm, stderr};
use std::path::PathBuf;

type Rows = Vec<Vec<f64>>;

fn read(path: &PathBuf) -> Rows {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect()
}

fn data(name: &str) -> PathBuf {
    root().join("tools/remus100_reference/data").join(name)
}

/// The reference's trajectory and Seahelm's, replayed from the same commands.
fn both(manoeuvre: &str) -> (Rows, Rows) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("seahelm.csv");
    let o = seahelm(&[
        "replay",
        &root().join("vehicles/remus100.yaml").display().to_string(),
        "--commands",
        &data(&format!("{manoeuvre}_commands.csv"))
            .display()
            .to_string(),
        "--out",
        &out.display().to_string(),
        "--dt",
        "0.5",
        "--initial",
        "depth_m=20",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    (read(&data(&format!("{manoeuvre}_fossen.csv"))), read(&out))
}

fn after(r: &Rows, t: f64) -> impl Iterator<Item = &Vec<f64>> {
    r.iter().filter(move |row| row[0] >= t)
}

/// Mean surge speed over the last 20 s of the straight run, m/s.
fn steady_speed(r: &Rows) -> f64 {
    let u: Vec<f64> = after(r, 100.0).map(|row| row[7]).collect();
    u.iter().sum::<f64>() / u.len() as f64
}

/// Largest |pitch| after the start-up transient (t ≥ 20 s), degrees.
fn max_pitch_deg(r: &Rows) -> f64 {
    after(r, 20.0)
        .map(|row| row[5].abs())
        .fold(0.0, f64::max)
        .to_degrees()
}

/// Diameter of the circle fitted (least squares, Kåsa) to the track from t = 100 s, m:
/// x² + y² + D·x + E·y + F = 0, r² = (D² + E²)/4 − F.
fn turning_diameter(r: &Rows) -> f64 {
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for row in after(r, 100.0) {
        let x = [row[1], row[2], 1.0];
        let rhs = -(row[1] * row[1] + row[2] * row[2]);
        for ((ai, bi), xi) in a.iter_mut().zip(b.iter_mut()).zip(x) {
            for (aij, xj) in ai.iter_mut().zip(x) {
                *aij += xi * xj;
            }
            *bi += xi * rhs;
        }
    }
    let s = solve3(a, b);
    2.0 * ((s[0] * s[0] + s[1] * s[1]) / 4.0 - s[2]).sqrt()
}

/// Cramer's rule on the 3 × 3 normal equations.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut m = a;
        for (row, bi) in m.iter_mut().zip(b) {
            row[k] = bi;
        }
        *o = det(m) / d;
    }
    out
}

/// Mean depth rate from t = 60 s to the end of the dive, m/s (down positive).
fn dive_rate(r: &Rows) -> f64 {
    let first = after(r, 60.0).next().expect("rows after 60 s");
    let last = r.last().expect("rows");
    (last[3] - first[3]) / (last[0] - first[0])
}

fn within_10_percent(what: &str, fossen: f64, seahelm: f64) {
    let err = (seahelm - fossen) / fossen;
    eprintln!(
        "{what}: Fossen {fossen:.4}, Seahelm {seahelm:.4} ({:+.1} %)",
        100.0 * err
    );
    assert!(
        err.abs() <= 0.10,
        "{what}: Seahelm {seahelm:.4} is {:+.1} % from Fossen's {fossen:.4}",
        100.0 * err
    );
}

#[test]
fn steady_speed_at_1300_rpm_and_neutral_trim_match_fossen() {
    let (fossen, ours) = both("straight");
    within_10_percent(
        "steady speed, m/s",
        steady_speed(&fossen),
        steady_speed(&ours),
    );
    assert!(max_pitch_deg(&fossen) < 1.0, "the reference is level");
    let p = max_pitch_deg(&ours);
    eprintln!(
        "max |pitch| after 20 s: Fossen {:.3}°, Seahelm {p:.3}°",
        max_pitch_deg(&fossen)
    );
    assert!(p < 1.0, "Seahelm's REMUS pitches {p:.2}° with fins at zero");
}

#[test]
fn turning_diameter_for_a_10_degree_rudder_step_matches_fossen() {
    let (fossen, ours) = both("turn");
    within_10_percent(
        "turning diameter, m",
        turning_diameter(&fossen),
        turning_diameter(&ours),
    );
    // positive rudder turns to starboard in both: yaw rate > 0 at the end
    assert!(fossen.last().unwrap()[12] > 0.0 && ours.last().unwrap()[12] > 0.0);
}

#[test]
fn dive_rate_for_a_5_degree_stern_plane_step_matches_fossen() {
    let (fossen, ours) = both("dive");
    within_10_percent("dive rate, m/s", dive_rate(&fossen), dive_rate(&ours));
    // positive stern planes pitch the nose down in both
    assert!(fossen.last().unwrap()[5] < 0.0 && ours.last().unwrap()[5] < 0.0);
}

#[test]
fn the_circle_fit_recovers_a_known_circle() {
    // 40 points of a circle of radius 25 m about (3, −7): the figure's own check.
    let r: Rows = (0..40)
        .map(|k| {
            let a = k as f64 * 0.2;
            let mut row = vec![
                100.0 + k as f64,
                3.0 + 25.0 * a.cos(),
                -7.0 + 25.0 * a.sin(),
            ];
            row.resize(13, 0.0);
            row
        })
        .collect();
    assert!((turning_diameter(&r) - 50.0).abs() < 1e-9);
}
