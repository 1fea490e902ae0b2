//! The plant flown by hand-written controllers (sim::harness, not the GNC plugins): evidence
//! that the physics can meet the figures tests/tests/closed_loop.rs holds the plugins to.

use super::harness::{Ah1Autopilot, AlrAutopilot, Autosub5Autopilot};
use super::tests::vehicle;
use super::*;

#[test]
fn alr_dives_from_the_surface_to_500_m_and_holds_within_2_m() {
    let v = vehicle("alr.yaml");
    let mut s = Simulator::new(&v, Environment::still_water(), vec![], 1).unwrap();
    let ap = AlrAutopilot {
        propeller_rad_s: 30.0,
        depth_m: 500.0,
        heading_rad: 0.5,
    };
    let dt = 0.02;
    let mut reached = None;
    let mut worst_hold: f64 = 0.0;
    let mut worst_heading: f64 = 0.0;
    for k in 0..(2400.0 / dt) as usize {
        let t = s.truth();
        s.step(&ap.commands(&t), dt);
        let t = s.truth();
        let err = t.position_ned_m[2] - 500.0;
        if reached.is_none() && err.abs() < 2.0 {
            reached = Some(s.time());
        }
        if k as f64 * dt > 1800.0 {
            worst_hold = worst_hold.max(err.abs());
            worst_heading =
                worst_heading.max(seahelm_gnc::angle::wrap_pi(t.euler_rad[2] - 0.5).abs());
        }
    }
    let reached = reached.expect("reaches 500 m");
    assert!(reached < 1800.0, "reached at {reached} s");
    assert!(
        worst_hold < 2.0,
        "depth error {worst_hold} m over the last 600 s"
    );
    assert!(
        worst_heading < 1f64.to_radians(),
        "heading error {}°",
        worst_heading.to_degrees()
    );
}

#[test]
fn ah1_holds_2_m_and_heading_while_strafing_at_0_3_m_s() {
    let v = vehicle("ah1.yaml");
    let mut s = Simulator::new(&v, Environment::still_water(), vec![], 1).unwrap();
    let heading = 30f64.to_radians();
    s.set_state([0.0, 0.0, 2.0, 0.0, 0.0, heading], [0.0; 6]);
    let ap = Ah1Autopilot {
        depth_m: 2.0,
        heading_rad: heading,
        velocity_mps: [0.0, 0.3],
    };
    let dt = 0.01;
    let (mut worst_depth, mut worst_heading, mut sway): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 0..(120.0 / dt) as usize {
        let t = s.truth();
        let cmd = ap.commands(&s, &t);
        s.step(&cmd, dt);
        let t = s.truth();
        if k as f64 * dt > 30.0 {
            worst_depth = worst_depth.max((t.position_ned_m[2] - 2.0).abs());
            worst_heading =
                worst_heading.max(seahelm_gnc::angle::wrap_pi(t.euler_rad[2] - heading).abs());
            sway = t.velocity_body_mps[1];
        }
    }
    assert!(worst_depth < 0.2, "depth error {worst_depth} m");
    assert!(
        worst_heading < 2f64.to_radians(),
        "heading error {}°",
        worst_heading.to_degrees()
    );
    assert!((sway - 0.3).abs() < 0.05, "strafing at {sway} m/s");
}

#[test]
fn autosub5_at_1_1_m_s_holds_50_m_altitude_over_a_sloping_seabed() {
    let v = vehicle("autosub5.yaml");
    // seabed deepening 2 % towards the north, the direction of travel
    let env = Environment {
        seabed: Seabed::Sloping {
            depth_m: 200.0,
            slope_north: 0.02,
            slope_east: 0.0,
        },
        ..Environment::still_water()
    };
    let mut s = Simulator::new(&v, env, vec![], 1).unwrap();
    // 1.1 m/s: X_u·u + X_uu·u² = 26.7·1.1 + 81.51·1.21 = 128 N, 64 N per propeller
    let n = (64.0f64 / 0.05).sqrt();
    assert!((v.steady_surge_speed(&[n, n]) - 1.1).abs() < 0.01);
    s.set_state(
        [0.0, 0.0, 150.0, 0.0, 0.0, 0.0],
        [1.1, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    s.set_actuator_positions(&[n, n]);
    let ap = Autosub5Autopilot {
        propeller_rad_s: n,
        altitude_m: 50.0,
        heading_rad: 0.0,
    };
    let dt = 0.02;
    let mut worst: f64 = 0.0;
    for k in 0..(1500.0 / dt) as usize {
        let t = s.truth();
        s.step(&ap.commands(&t), dt);
        if k as f64 * dt > 300.0 {
            worst = worst.max((s.truth().altitude_m - 50.0).abs());
        }
    }
    let t = s.truth();
    assert!(
        t.position_ned_m[0] > 1300.0,
        "travelled {} m north",
        t.position_ned_m[0]
    );
    println!("Autosub5 hand autopilot: worst altitude error {worst:.2} m over 1200 s");
    assert!(worst < 5.0, "altitude error {worst} m");
}
