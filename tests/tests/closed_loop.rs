//! Closed loop through the real `.so` plugins and the simulator, on fixed goals:
//! single-behaviour missions in `tests/scenarios/`, judged on their telemetry.

mod common;

use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::Step;
use seahelm::vehicle::Vehicle;
use std::path::Path;

/// One control tick of an in-process flight, for what `telemetry.csv` does not carry: the
/// simulator's true attitude.
struct Attitude {
    t: f64,
    /// The simulator's [north, east], m.
    true_ne_m: [f64; 2],
    /// Node path of the running behaviour ("" when none).
    behaviour: String,
    true_heading_deg: f64,
    nav_heading_deg: f64,
    /// ψ_d, when the horizontal guidance holds one.
    heading_demand_deg: Option<f64>,
}

/// Flies `mission` in process, as `seahelm run` would with the same seed (seed 1, the
/// plugins beside the binary), and keeps every tick's heading, true and estimated.
fn fly_attitude(mission: &Path) -> Vec<Attitude> {
    let m = Mission::load(mission).unwrap_or_else(|e| panic!("{}", e.render()));
    let v = Vehicle::load(m.vehicle_path(&[]).expect("the vehicle")).expect("vehicle");
    let exe = common::seahelm_bin();
    let registry =
        Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).expect("standard plugins");
    let mut flight = seahelm::run::simulated(&m, &v, &registry, 1).expect("flight");
    let mut ticks = Vec::new();
    let mut events = Vec::new();
    while let Step::Flying(r) = flight.step(&mut |e| events.push(e), &mut |_| {}) {
        let psi_d = r.chain.setpoints.angular[2];
        ticks.push(Attitude {
            t: r.t,
            true_ne_m: [r.truth.position_ned_m[0], r.truth.position_ned_m[1]],
            behaviour: r
                .helm
                .active
                .map(|id| flight.helm().node_path(id).to_string())
                .unwrap_or_default(),
            true_heading_deg: r.truth.euler_rad[2].to_degrees(),
            nav_heading_deg: r.nav.euler_rad[2].to_degrees(),
            heading_demand_deg: psi_d.active.then(|| psi_d.value.to_degrees()),
        });
    }
    common::assert_no_timeout_events(&flight, &events, &mission.display().to_string());
    ticks
}

/// a − b wrapped to (−180°, 180°], deg.
fn angle_diff_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

fn fly(mission: &Path, extra: &[&str]) -> (common::Table, serde_json::Value, tempfile::TempDir) {
    let out = tempfile::tempdir().unwrap();
    // Every 0.5 s unless the test asks for another period.
    let mut args: Vec<&str> = Vec::new();
    if !extra.contains(&"--telemetry-period") {
        args.extend(["--telemetry-period", "0.5"]);
    }
    args.extend_from_slice(extra);
    let o = common::run_mission(mission, out.path(), &args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{} did not complete: {}",
        mission.display(),
        common::stderr(&o)
    );
    let table = common::Table::read(&out.path().join("telemetry.csv"));
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap())
            .unwrap();
    common::assert_no_timeouts(&summary, &mission.display().to_string());
    (table, summary, out)
}

fn scenario(name: &str) -> std::path::PathBuf {
    common::root().join("tests/scenarios").join(name)
}

/// Rows of the steady part of the 2 km track (north 1.2–1.95 km by the estimate).
fn steady_rows(t: &common::Table) -> Vec<usize> {
    let north = t.col("navigation.north_m");
    let xt = t.col("guidance.cross_track_m");
    (0..north.len())
        .filter(|&i| (1200.0..1950.0).contains(&north[i]) && xt[i].is_finite())
        .collect()
}

/// The largest |ψ − ψ_d| of the true heading, and the largest |ψ̂ − ψ| of the estimate, over
/// `ticks` (those with a heading demand for the first), deg.
fn heading_errors<'a>(ticks: impl Iterator<Item = &'a Attitude>) -> (f64, f64) {
    let mut n = 0;
    let (mut to_demand, mut to_nav) = (0.0f64, 0.0f64);
    for a in ticks {
        n += 1;
        if let Some(d) = a.heading_demand_deg {
            to_demand = to_demand.max(angle_diff_deg(a.true_heading_deg, d).abs());
        }
        to_nav = to_nav.max(angle_diff_deg(a.nav_heading_deg, a.true_heading_deg).abs());
    }
    assert!(n > 100, "only {n} ticks to judge the heading on");
    (to_demand, to_nav)
}

/// |cross-track| over the steady part of the 2 km track (north 1.2–1.95 km).
fn steady_cross_track(t: &common::Table) -> Vec<f64> {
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
    // The same stretch judged on the simulator's truth. Measured: true |cross-track| ≤ 1.32 m,
    // estimate ≤ 1.69 m from the truth (the INS's position random walk, 0.02 m/√s, ≈ 1 m
    // after half an hour), true depth ≤ 0.014 m from the 30 m demand.
    let steady: Vec<usize> = steady_rows(&on);
    let true_xt = common::largest_abs(&on.true_cross_track(), steady.iter().copied());
    let nav_err = common::largest_abs(&on.position_error(), steady.iter().copied());
    let depth_err = common::largest_abs(&on.true_depth_error(), steady.iter().copied());
    assert!(true_xt < 2.5, "true steady |cross-track| {true_xt:.2} m");
    assert!(nav_err < 3.0, "estimate {nav_err:.2} m from the truth");
    assert!(
        depth_err < 0.25,
        "true depth {depth_err:.3} m off the demand"
    );
    // Heading (not in telemetry.csv): the same run in process. ψ_d carries the crab angle
    // into the current (≈ −14.7°); before the last look-ahead distance, where (10) makes D
    // itself the target and drops it, the true heading stays within 0.54° of ψ_d and the
    // estimate within 0.16° of the truth (measured).
    let att = fly_attitude(&scenario("cross-current.yaml"));
    let (to_demand, to_nav) = heading_errors(
        att.iter()
            .filter(|a| (1200.0..1940.0).contains(&a.true_ne_m[0])),
    );
    assert!(to_demand < 1.0, "true heading {to_demand:.2}° off ψ_d");
    assert!(to_nav < 0.5, "estimated heading {to_nav:.2}° off the truth");

    // The same track with the term off: plain track following settles off the track, where
    // the look-ahead geometry balances the current (50 m · tan(asin(0.3/1.1)) ≈ 14 m).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scenario("cross-current.yaml")).unwrap();
    let off = common::with_shipped_vehicle(
        &text.replace("integral_cross_track: true", "integral_cross_track: false"),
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

    // The hold, judged on the truth. 300 s after first reaching 500 ± 2 m (the levelling
    // off is over within 100 s), the true depth stays within 1.09 m of the demand (measured):
    // ALR's depth loop is proportional only (`ti_s: 0`), and holding the 39 N of reserve
    // buoyancy takes a −3° pitch demand, which it earns 1.07 m shallow of 500 m.
    let t_reached = t.col("t")[reached];
    let times = t.col("t");
    let held: Vec<usize> = (reached..depth.len())
        .filter(|&i| times[i] >= t_reached + 300.0)
        .collect();
    assert!(held.len() > 1000, "{} records of the hold", held.len());
    let true_depth = common::largest_abs(&t.true_depth_error(), held.iter().copied());
    assert!(
        true_depth <= 1.5,
        "true depth {true_depth:.2} m off the demand"
    );
    // Depth is measured (0.21 m at most between estimate and truth); the horizontal position
    // is dead-reckoned on the propeller model, with no DVL lock under 2500 m of water. The
    // guidance holds the *estimate* on the track (≤ 0.022 m), while the truth drifts off it:
    // ≤ 26.0 m of true cross-track and ≤ 39.7 m between estimate and truth after 5 km
    // (measured; about 0.8 % of the distance run).
    let nav_depth: Vec<f64> = t
        .col("navigation.depth_m")
        .iter()
        .zip(depth)
        .map(|(n, z)| n - z)
        .collect();
    let nav_depth = common::largest_abs(&nav_depth, held.iter().copied());
    let nav_xt = common::largest_abs(t.col("guidance.cross_track_m"), held.iter().copied());
    let true_xt = common::largest_abs(&t.true_cross_track(), held.iter().copied());
    let nav_err = common::largest_abs(&t.position_error(), held.iter().copied());
    assert!(
        nav_depth <= 0.5,
        "estimated depth {nav_depth:.2} m off the truth"
    );
    assert!(nav_xt <= 0.1, "estimated |cross-track| {nav_xt:.3} m");
    assert!(true_xt <= 40.0, "true |cross-track| {true_xt:.1} m");
    assert!(nav_err <= 60.0, "estimate {nav_err:.1} m from the truth");
    // Heading: the compass reads 0.3° biased with 0.5° of noise (vehicles/alr.yaml), so the
    // estimate strays up to 2.5° from the truth, while the true heading, filtered by the
    // slow yaw loop, stays within 0.53° of ψ_d (measured).
    let att = fly_attitude(&scenario("alr-dive-500.yaml"));
    let (to_demand, to_nav) = heading_errors(att.iter().filter(|a| a.t >= t_reached + 300.0));
    assert!(to_demand <= 1.0, "true heading {to_demand:.2}° off ψ_d");
    assert!(
        to_nav <= 3.5,
        "estimated heading {to_nav:.2}° off the truth"
    );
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
    // On the truth (measured): |cross-track| ≤ 0.19 m, estimate ≤ 0.23 m from the truth,
    // heading ≤ 1.17° from the 60° demand (it settles about 1° to starboard, as the
    // estimate does) and the estimate ≤ 0.36° from the truth.
    let true_xt = common::largest_abs(&t.true_cross_track(), steady.iter().copied());
    let nav_err = common::largest_abs(&t.position_error(), steady.iter().copied());
    assert!(true_xt <= 0.5, "true |cross-track| {true_xt:.2} m");
    assert!(nav_err <= 0.5, "estimate {nav_err:.2} m from the truth");
    let t0 = t.col("t")[steady[0]];
    let att = fly_attitude(&scenario("ah1-strafe.yaml"));
    let (to_demand, to_nav) = heading_errors(
        att.iter()
            .filter(|a| a.t >= t0 && a.behaviour.ends_with("strafe north")),
    );
    assert!(to_demand <= 2.0, "true heading {to_demand:.2}° off 60°");
    assert!(
        to_nav <= 0.75,
        "estimated heading {to_nav:.2}° off the truth"
    );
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
    let rows: Vec<usize> = (0..north.len())
        .filter(|&i| (800.0..2900.0).contains(&north[i]))
        .collect();
    // The depth demand of (6) that makes the altitude, and the track, on the truth
    // (measured): true depth ≤ 0.49 m from the demand, |cross-track| ≤ 2.11 m, estimate
    // ≤ 2.56 m from the truth (the INS's random walk), heading ≤ 0.57° from ψ_d, estimated
    // heading ≤ 0.16° from the truth.
    let true_depth = common::largest_abs(&t.true_depth_error(), rows.iter().copied());
    let true_xt = common::largest_abs(&t.true_cross_track(), rows.iter().copied());
    let nav_err = common::largest_abs(&t.position_error(), rows.iter().copied());
    assert!(
        true_depth <= 1.0,
        "true depth {true_depth:.2} m off the demand"
    );
    assert!(true_xt <= 3.5, "true |cross-track| {true_xt:.2} m");
    assert!(nav_err <= 4.0, "estimate {nav_err:.2} m from the truth");
    let att = fly_attitude(&scenario("as5-altitude.yaml"));
    let (to_demand, to_nav) = heading_errors(
        att.iter()
            .filter(|a| (800.0..2900.0).contains(&a.true_ne_m[0])),
    );
    assert!(to_demand <= 1.5, "true heading {to_demand:.2}° off ψ_d");
    assert!(
        to_nav <= 0.5,
        "estimated heading {to_nav:.2}° off the truth"
    );
}

#[test]
fn after_a_leg_times_out_the_next_leg_starts_from_the_vehicle_without_a_cross_track_jump() {
    // The tutorial with its first leg (300 m north) cut by a 2 min timeout counted as success:
    // the vehicle is about 130 m up it. Leg 2 (to 0 N, 300 E) starts where the vehicle is; from
    // the unreached (300, 0) its line would pass about 120 m from the vehicle.
    let text = std::fs::read_to_string(common::root().join("missions/tutorial/three-legs.yaml"))
        .expect("the tutorial");
    let cut = text.replace(
        "          to: {north: 300 m, east: 0 m}\n",
        "          to: {north: 300 m, east: 0 m}\n          timeout: 2 min\n          on_timeout: success\n",
    );
    assert_ne!(
        cut, text,
        "the tutorial's first leg is where this test expects it"
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let mission = dir.path().join("cut.yaml");
    std::fs::write(&mission, cut).expect("write the mission");
    let vehicle = common::root().join("vehicles/autosub5.yaml");
    let out = dir.path().join("run");
    let (m, v, o) = (
        mission.display().to_string(),
        vehicle.display().to_string(),
        out.display().to_string(),
    );
    let run = common::seahelm(&["run", &m, "--vehicle", &v, "--out", &o]);
    assert_eq!(run.status.code(), Some(0), "{}", common::stderr(&run));
    let table = common::Table::read(&out.join("telemetry.csv"));
    let leg2: Vec<usize> = (0..table.behaviour.len())
        .filter(|&i| table.behaviour[i].ends_with("leg 2 south-east"))
        .collect();
    let first = *leg2.first().expect("leg 2 flown");
    let (sn, se) = (
        table.col("goal.start_north_m")[first],
        table.col("goal.start_east_m")[first],
    );
    let (tn, te) = (
        table.col("truth.north_m")[first],
        table.col("truth.east_m")[first],
    );
    assert!(
        (100.0..160.0).contains(&sn) && (sn - tn).hypot(se - te) < 5.0,
        "leg 2 starts at ({sn:.1}, {se:.1}); the vehicle is at ({tn:.1}, {te:.1})"
    );
    // On its line at the start; the 135° turn onto it overshoots by some 20 m (about a
    // turning radius), against the ≈ 120 m the unreached start would open with.
    let xt = table.true_cross_track();
    assert!(
        xt[first].abs() < 5.0,
        "cross-track at leg 2's start: {:.1} m",
        xt[first]
    );
    let from_unreached = ((tn + te) - 300.0).abs() / 2f64.sqrt();
    assert!(from_unreached > 100.0, "{from_unreached:.1} m");
    let worst = common::largest_abs(&xt, leg2.iter().copied().take(60));
    assert!(
        worst < 30.0,
        "|cross-track| over leg 2's first minute: {worst:.1} m (from the unreached start: \
         {from_unreached:.1} m)"
    );
}

/// RMS of the guidance's cross-track error (of the estimate) over the last 2 km of the 5 km
/// transect (north 2.95–4.95 km by the estimate), and the number of rows it is over.
fn last_two_km_rms(t: &common::Table) -> (f64, usize) {
    let north = t.col("navigation.north_m");
    let xt = t.col("guidance.cross_track_m");
    let v: Vec<f64> = north
        .iter()
        .zip(xt)
        .filter(|(n, x)| (2950.0..4950.0).contains(*n) && x.is_finite())
        .map(|(_, x)| *x)
        .collect();
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    (rms, v.len())
}

/// ALR in a 0.4 m/s current at 90° to a 5 km transect at 500 m, with (9) on: within 1 m RMS of
/// the track over its last 2 km, whether it dives on the track from the surface or on a dive
/// leg first (measured: 0.15 m and 0.05 m with the vehicle file's k_ICT = 0.002 1/s; 1.44 m
/// diving on the track with 0.001). With (9) off, plain track following settles where the
/// look-ahead geometry balances the current: 18.7 m (worked below).
#[test]
fn alr_holds_a_cross_current_transect_within_a_metre_diving_on_it_or_not() {
    let on_track = scenario("alr-cross-current.yaml");
    let (t, _, _d) = fly(&on_track, &[]);
    let (rms, n) = last_two_km_rms(&t);
    assert!(n > 500, "only {n} rows over the last 2 km");
    assert!(
        rms < 1.0,
        "diving on the track: {rms:.2} m RMS over the last 2 km"
    );
    // `speed` is the navigation's, over the ground under bottom lock (docs/NAVIGATION.md):
    // u = 1.0 m/s along the body axis, crabbed by ψ with tan ψ = 0.4 cos ψ (ψ = 20.5°), is
    // 1/cos ψ = 1.068 m/s along the track; through the water at 1.0 m/s it would be
    // √(1 − 0.4²) = 0.917 m/s.
    let north = t.col("navigation.north_m");
    let truth = t.col("truth.north_m");
    let time = t.col("t");
    let rows: Vec<usize> = (0..north.len())
        .filter(|&i| (2950.0..4950.0).contains(&north[i]))
        .collect();
    let (a, b) = (rows[0], rows[rows.len() - 1]);
    let along = (truth[b] - truth[a]) / (time[b] - time[a]);
    assert!(
        (1.05..1.085).contains(&along),
        "along-track ground speed {along:.3} m/s"
    );

    let text = common::with_shipped_vehicle(&std::fs::read_to_string(&on_track).unwrap());
    let dir = tempfile::tempdir().unwrap();
    // A dive leg of 1 km first (to 500 m on its own track), then the same transect.
    let dive_first = text.replace(
        "      - track: {name: transect, from: {north: 0 m, east: 0 m}, to: {north: 5000 m, east: 0 m}, timeout: 3 h}\n",
        "      - track: {name: dive, from: {north: -1000 m, east: 0 m}, to: {north: 0 m, east: 0 m}, timeout: 1 h}\n      \
         - track: {name: transect, from: {north: 0 m, east: 0 m}, to: {north: 5000 m, east: 0 m}, timeout: 3 h}\n",
    );
    assert_ne!(dive_first, text);
    let p = dir.path().join("dive-first.yaml");
    std::fs::write(&p, &dive_first).unwrap();
    let (t, _, _d) = fly(&p, &[]);
    let (rms, _) = last_two_km_rms(&t);
    assert!(
        rms < 1.0,
        "after a dive leg: {rms:.2} m RMS over the last 2 km"
    );

    let off = text.replace("integral_cross_track: true", "integral_cross_track: false");
    let p = dir.path().join("off.yaml");
    std::fs::write(&p, &off).unwrap();
    let (t, _, _d) = fly(&p, &[]);
    let (rms, _) = last_two_km_rms(&t);
    // The speed is held over the ground (the DVL's bottom lock) along the body axis: with the
    // heading ψ off the track, U/cos ψ along the track and no sway through the water, the
    // current c is balanced where sin ψ = (c/U)·cos²ψ; the offset is then Δ·tan ψ.
    let (c, u, delta) = (0.4f64, 1.0f64, 50.0f64);
    let mut psi = (c / u).asin();
    for _ in 0..100 {
        psi = ((c / u) * psi.cos().powi(2)).asin();
    }
    let expected = delta * psi.tan();
    assert!((18.0..19.5).contains(&expected), "{expected}");
    assert!(
        (rms - expected).abs() < 0.05 * expected,
        "without (9): {rms:.2} m, the look-ahead geometry gives {expected:.2} m"
    );
}

/// AH-1 holding its position for 270 s in a 0.2 m/s current: within 1 m of the point after
/// the first minute (measured 0.20 m), and without the limit cycle a cruise-speed demand all
/// the way in gave (the horizontal thrusters at their ±250 rad/s limits in 36 % of the samples,
/// 600 full-range reversals of the surge demand, Σ|Δu| of the six thrusters 328,000 rad/s per
/// minute). With the speed demand falling to zero at the point (`helm/src/behaviours/hover.rs`):
/// no sample at a limit, no reversal, Σ|Δu| 115,000 rad/s per minute, all of it the INS noise
/// (0.05 m of position, ±0.015 m/s through the hold and depth loops) times K_p, ±6–11 N of
/// force stepping every tick. With the velocity regulator's 0.5 s error filter
/// (`error_filter_s` in vehicles/ah1.yaml): 14,500 rad/s per minute, asserted below a tenth of
/// the 328,000.
#[test]
fn ah1_holds_its_position_in_a_current_without_a_limit_cycle() {
    let (t, s, _d) = fly(&scenario("ah1-hold.yaml"), &["--telemetry-period", "0.1"]);
    assert_eq!(s["outcome"], "completed", "{s}");
    let time = t.col("t");
    let (n, e) = (t.col("truth.north_m"), t.col("truth.east_m"));
    let (dn, de) = (t.col("goal.dest_north_m"), t.col("goal.dest_east_m"));
    let surge = t.col("guidance.surge_mps");
    let b = s["behaviours"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"].as_str().unwrap().ends_with("/hold"))
        .expect("the hold behaviour");
    let (start, end) = (b["start_s"].as_f64().unwrap(), b["end_s"].as_f64().unwrap());
    let hold: Vec<usize> = (0..time.len())
        .filter(|&i| (start..end).contains(&time[i]))
        .collect();
    assert!(hold.len() > 2600, "{} rows of the hold", hold.len());
    let t0 = time[hold[0]];
    let settled: Vec<usize> = hold
        .iter()
        .copied()
        .filter(|&i| time[i] - t0 >= 60.0)
        .collect();
    let worst = settled
        .iter()
        .map(|&i| (n[i] - dn[i]).hypot(e[i] - de[i]))
        .fold(0.0, f64::max);
    assert!(worst < 1.0, "{worst:.2} m from the point");
    let thrusters = [
        "forward_port",
        "forward_starboard",
        "lateral_bow",
        "vertical_bow",
        "vertical_stern_port",
        "vertical_stern_starboard",
    ];
    let mut at_limit = 0;
    let mut total = 0.0;
    for name in thrusters {
        let c = t.col(&format!("actuators.{name}_command"));
        at_limit += settled.iter().filter(|&&i| c[i].abs() >= 249.0).count();
        total += settled
            .windows(2)
            .map(|w| (c[w[1]] - c[w[0]]).abs())
            .sum::<f64>();
    }
    assert_eq!(at_limit, 0, "thruster samples at their limits");
    let minutes = (time[*settled.last().unwrap()] - time[settled[0]]) / 60.0;
    let per_minute = total / minutes;
    assert!(
        per_minute <= 32_800.0,
        "Σ|Δu| of the six thrusters {per_minute:.0} rad/s per minute (a tenth of 328,000 allowed)"
    );
    let reversals = hold
        .windows(2)
        .filter(|w| (surge[w[0]] > 0.0) != (surge[w[1]] > 0.0))
        .filter(|w| (surge[w[0]] - surge[w[1]]).abs() > 0.2)
        .count();
    assert_eq!(reversals, 0, "full-range reversals of the surge demand");
}

/// `tests/scenarios/alr-surface-fix.yaml`: ALR dead reckons on its model for 3 km in a 0.2 m/s
/// cross current it cannot see, then ends on a `surface`. The GPS gives nothing until the
/// antenna has been clear of the water for its acquisition time (30 s on ALR), so the surface
/// waits for a fix (`await_fix`, 5 min by default) and the navigation fuses it with the weight
/// of the grown dead-reckoning uncertainty (NAVIGATION.md). The surfaced estimate is then the
/// fixes' average: at most σ_gps per axis, so its horizontal error exceeds 3·σ_gps with a
/// probability of at most exp(−3²/2) = 1.1 % (a 2-D Gaussian's radius). Without the wait
/// (`await_fix: 0 s`) the mission ends with the whole drift in the estimate.
#[test]
fn a_mission_ending_on_surface_ends_with_the_estimate_within_the_gps_noise() {
    let mission = scenario("alr-surface-fix.yaml");
    let v = Vehicle::load(common::root().join("vehicles/alr.yaml")).expect("vehicle");
    let sigma_gps = v
        .spec
        .sensors
        .gps
        .as_ref()
        .expect("ALR has a GPS")
        .noise_std_m;
    assert_eq!(sigma_gps, 2.5);

    let (t, summary, _d) = fly(&mission, &["--telemetry-period", "0.1"]);
    let err = t.position_error();
    let time = t.col("t");
    let at_surface = (0..t.behaviour.len())
        .find(|&i| t.behaviour[i].ends_with("surface at end"))
        .expect("the surface ran");
    let drift = err[at_surface];
    assert!(drift > 100.0, "drift on reaching the surface {drift:.1} m");
    let end = *err.last().unwrap();
    assert!(
        end <= 3.0 * sigma_gps,
        "surfaced estimate {end:.2} m off the truth (3σ_gps = {:.1} m)",
        3.0 * sigma_gps
    );
    // it stayed up for the fix: at least the GPS acquisition time with the antenna clear
    let gps = v.spec.sensors.gps.as_ref().unwrap();
    let depth = t.col("truth.depth_m");
    let clear = (at_surface..depth.len())
        .find(|&i| depth[i] <= gps.max_depth_m)
        .expect("the antenna came clear of the water");
    let ends = summary["behaviours"].as_array().unwrap();
    let up = ends.last().unwrap()["end_s"].as_f64().unwrap() - time[clear];
    assert!(
        up >= gps.acquisition_time_s,
        "completed {up:.1} s after the antenna came clear"
    );

    let text = common::with_shipped_vehicle(&std::fs::read_to_string(&mission).unwrap());
    let no_wait = text.replace("timeout: 1 h}", "timeout: 1 h, await_fix: 0 s}");
    assert_ne!(no_wait, text);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("no-wait.yaml");
    std::fs::write(&p, &no_wait).unwrap();
    let (t, _, _d) = fly(&p, &["--telemetry-period", "0.1"]);
    let end = *t.position_error().last().unwrap();
    assert!(
        end > 0.9 * drift,
        "without the wait the estimate keeps the drift: {end:.1} m (drift {drift:.1} m)"
    );
}
