//! Open-loop physics, boundaries, current, determinism, sensors and faults.

use super::*;
use approx::assert_relative_eq;
use seahelm_vehicle::Vehicle;
use std::path::Path;

pub(crate) fn vehicle(name: &str) -> Vehicle {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../vehicles")
        .join(name);
    match Vehicle::load(&p) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    }
}

/// The vehicle made exactly neutrally buoyant (W = B) and trimmed level (CG under the CB, so
/// ALR's 3 mm longitudinal trim offset does not pitch it at rest); with `no_righting` also
/// CB = CG, so that g(η) = 0.
pub(crate) fn neutral(name: &str, no_righting: bool) -> Vehicle {
    let mut spec = vehicle(name).spec;
    spec.mass.mass_kg = spec.water_density_kgpm3 * spec.dimensions.displacement_m3;
    spec.mass.cg_m[0] = spec.mass.cb_m[0];
    if no_righting {
        spec.mass.cg_m = spec.mass.cb_m;
    }
    Vehicle::from_spec(spec, name).unwrap()
}

fn sim(v: &Vehicle) -> Simulator {
    Simulator::new(v, Environment::still_water(), vec![], 1).unwrap()
}

fn run(s: &mut Simulator, cmd: &[f64], seconds: f64) {
    run_dt(s, cmd, seconds, DEFAULT_DT_S)
}

/// Long open-loop runs use a coarser step to keep debug-build tests quick; RK4 at 0.05 s is
/// well inside the stability limit of these vehicles' fastest modes (roll, ≈ 3 s period).
fn run_dt(s: &mut Simulator, cmd: &[f64], seconds: f64, dt: f64) {
    let steps = (seconds / dt).round() as usize;
    for _ in 0..steps {
        s.step(cmd, dt);
    }
}

#[test]
fn steady_speed_is_where_propeller_thrust_equals_drag() {
    for (name, cmd) in [
        ("alr.yaml", vec![30.0, 0.0, 0.0]),
        ("autosub5.yaml", vec![35.0, 35.0, 0.0, 0.0, 0.0, 0.0]),
    ] {
        let v = neutral(name, false);
        let mut s = sim(&v);
        s.set_state([0.0, 0.0, 100.0, 0.0, 0.0, 0.0], [0.0; 6]);
        run_dt(&mut s, &cmd, 200.0, 0.05);
        let t = s.truth();
        // X_u·u + X_uu·u² = Σ k·n² (closed form in Vehicle::steady_surge_speed)
        let expected = v.steady_surge_speed(&cmd);
        let props = if name == "alr.yaml" { 1 } else { 2 };
        let thrust: f64 = t.effector_forces_n[..props].iter().sum();
        let (a, b) = (v.spec.damping.quadratic[0], v.spec.damping.linear[0]);
        let u = t.velocity_body_mps[0];
        assert_relative_eq!(u, expected, max_relative = 1e-3);
        assert_relative_eq!(thrust, b * u + a * u * u, max_relative = 2e-3);
        assert!(
            t.velocity_body_mps[1].abs() < 1e-6 && t.euler_rad[2].abs() < 1e-6,
            "{name} flies straight"
        );
    }
    // ALR at 30 rad/s: 90 N = 13.3 u + 65.21 u² → u = (−13.3 + 153.79)/130.42 = 1.0772 m/s
    let v = vehicle("alr.yaml");
    assert_relative_eq!(v.steady_surge_speed(&[30.0]), 1.0772, epsilon = 1e-4);
}

fn at_speed(name: &str, prop: &[f64]) -> Simulator {
    let v = neutral(name, false);
    let u = v.steady_surge_speed(prop);
    let mut s = sim(&v);
    s.set_state(
        [0.0, 0.0, 100.0, 0.0, 0.0, 0.0],
        [u, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    s.set_actuator_positions(prop);
    s
}

#[test]
fn positive_alr_rudder_turns_the_bow_to_port() {
    // Rudder force +y at x = −1.7 m: N = −1.7·f, so positive rudder yaws negative (to port).
    for (delta, sign) in [(10f64, -1.0), (-10.0, 1.0)] {
        let mut s = at_speed("alr.yaml", &[30.0, 0.0, 0.0]);
        let cmd = [30.0, delta.to_radians(), 0.0];
        run(&mut s, &cmd, 1.0);
        assert!(
            s.truth().effector_wrench[5] * sign > 0.0,
            "moment sign at δ = {delta}°"
        );
        run(&mut s, &cmd, 29.0);
        let t = s.truth();
        assert!(
            t.angular_velocity_body_radps[2] * sign > 0.005,
            "yaw rate {:?}",
            t.angular_velocity_body_radps
        );
        assert!(
            t.euler_rad[2] * sign > 20f64.to_radians(),
            "heading {}",
            t.euler_rad[2].to_degrees()
        );
    }
}

#[test]
fn positive_remus_rudder_turns_to_starboard_as_in_fossen() {
    // REMUS 100 in MSS: N = x_r·Y_r with Y_r = −½ρU²A·CL·δ_r, so δ_r > 0 yaws positive.
    let v = neutral("remus100.yaml", false);
    let u = v.steady_surge_speed(&[120.0]);
    let mut s = sim(&v);
    s.set_state(
        [0.0, 0.0, 20.0, 0.0, 0.0, 0.0],
        [u, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    s.set_actuator_positions(&[120.0]);
    run(&mut s, &[120.0, 10f64.to_radians(), 0.0], 20.0);
    assert!(
        s.truth().euler_rad[2] > 20f64.to_radians(),
        "{}",
        s.truth().euler_rad[2]
    );
}

#[test]
fn positive_sternplanes_pitch_the_nose_up() {
    let mut s = at_speed("alr.yaml", &[30.0, 0.0, 0.0]);
    run(&mut s, &[30.0, 0.0, 5f64.to_radians()], 20.0);
    let t = s.truth();
    assert!(
        t.euler_rad[1] > 2f64.to_radians(),
        "pitch {}",
        t.euler_rad[1].to_degrees()
    );
}

#[test]
fn remus_emergency_pitches_the_nose_up() {
    // Stern planes at −20° (f̄ = −z at the tail: a negative deflection pushes the tail down)
    // and the propeller off, from cruise: the nose comes up.
    let v = vehicle("remus100.yaml");
    let u = v.steady_surge_speed(&[120.0]);
    let mut s = sim(&v);
    s.set_state(
        [0.0, 0.0, 20.0, 0.0, 0.0, 0.0],
        [u, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    s.set_actuator_positions(&[120.0]);
    let cmd: Vec<f64> = v.emergency_commands()[..3]
        .iter()
        .map(|c| c.unwrap_or(0.0))
        .collect();
    run(&mut s, &cmd, 4.0);
    let t = s.truth();
    assert!(
        t.euler_rad[1] > 5f64.to_radians(),
        "pitch {}",
        t.euler_rad[1].to_degrees()
    );
}

#[test]
fn remus_hull_lift_moment_cancels_the_munk_moment_as_fossen_assumes() {
    // u = 2, w = 0.1 m/s: Munk moment (Z_ẇ − X_u̇)·u·w = (29.4376 − 0.8389)·0.2 = 5.7197 N·m
    // nose up; hull lift Z = −k·u·w·u/√(u² + w²), k = ½·1026·0.2128·0.2660 = 29.038,
    // Z = −5.8004 N at x_l = −0.985 m gives M = −x_l·Z = −5.7134 N·m: the two cancel to
    // 0.2 % (x_l = −(Z_ẇ − X_u̇)/k, as MSS drops both). The cross-flow drag of the
    // symmetric strips has no moment from w alone.
    let v = vehicle("remus100.yaml");
    let p = Plant::new(&v).unwrap();
    let nr = Vec6::new(2.0, 0.0, 0.1, 0.0, 0.0, 0.0);
    let munk = -p.coriolis_a(&nr)[4];
    let lift = p.hull_wrench(&nr)[4];
    assert_relative_eq!(munk, 5.7197, epsilon = 1e-3);
    assert_relative_eq!(
        lift,
        -0.985 * 29.038 * 2.0 * 0.1 * 2.0 / 4.01f64.sqrt(),
        epsilon = 2e-3
    );
    assert!((munk + lift).abs() < 0.02 * munk, "{munk} + {lift}");
}

#[test]
fn remus_drag_on_the_thrust_line_leaves_no_pitch_couple() {
    // Drag acts on the hull's axis (2 cm above the CG), as does the propeller: at u = 2 m/s
    // X = 6.1089·4 + 1.5934·e^(−6)·2 = 24.4395 N, and its moment about the CG is
    // M = r_z·X = −0.02·X, the same lever the thrust has, so T = X gives no couple.
    let v = vehicle("remus100.yaml");
    let p = Plant::new(&v).unwrap();
    let d = p.damping(&Vec6::new(2.0, 0.0, 0.0, 0.0, 0.0, 0.0));
    assert_relative_eq!(
        d[0],
        6.1089 * 4.0 + 1.5934 * (-6f64).exp() * 2.0,
        epsilon = 1e-9
    );
    assert_relative_eq!(d[4], -0.02 * d[0], epsilon = 1e-12);
    let thrust_lever = v.effectors[0].tcm_column()[4];
    assert_relative_eq!(thrust_lever, -0.02, epsilon = 1e-12);
}

#[test]
fn cg_below_cb_rights_the_vehicle_in_roll_and_pitch() {
    for name in ["alr.yaml", "autosub5.yaml", "ah1.yaml"] {
        let v = neutral(name, false);
        let mut s = sim(&v);
        let (phi0, theta0) = (25f64.to_radians(), 15f64.to_radians());
        s.set_state([0.0, 0.0, 200.0, phi0, theta0, 0.0], [0.0; 6]);
        // the restoring moment initially opposes the tilt (q̇ < 0, ṗ < 0)
        run(&mut s, &[], 0.5);
        let t = s.truth();
        assert!(
            t.angular_velocity_body_radps[0] < 0.0 && t.angular_velocity_body_radps[1] < 0.0,
            "{name}"
        );
        run_dt(&mut s, &[], 150.0, 0.05);
        let t = s.truth();
        assert!(
            t.euler_rad[0].abs() < 0.5f64.to_radians(),
            "{name} roll {}",
            t.euler_rad[0].to_degrees()
        );
        assert!(
            t.euler_rad[1].abs() < 0.5f64.to_radians(),
            "{name} pitch {}",
            t.euler_rad[1].to_degrees()
        );
    }
}

#[test]
fn cg_above_cb_capsizes() {
    // The same check's converse, so the righting test can fail: invert BG.
    let mut spec = neutral("alr.yaml", false).spec;
    spec.mass.cg_m = [0.0, 0.0, -0.04];
    let v = Vehicle::from_spec(spec, "inverted").unwrap();
    let mut s = sim(&v);
    s.set_state([0.0, 0.0, 200.0, 5f64.to_radians(), 0.0, 0.0], [0.0; 6]);
    run(&mut s, &[], 60.0);
    assert!(s.truth().euler_rad[0].abs() > 90f64.to_radians());
}

mod energy {
    use super::*;
    use proptest::prelude::*;

    /// The vehicle with its hull lift at the CG. A lift centre off the CG adds a moment that
    /// depends on the angle of attack alone (Prestero's M_uwl·u·w, as the Munk moment it
    /// opposes), which is not a dissipative term; every other term is, and that is what
    /// these tests pin.
    fn lift_at_cg(v: Vehicle) -> Vehicle {
        let mut spec = v.spec;
        if let Some(h) = spec.hull.as_mut() {
            h.lift_centre_x_m = 0.0;
        }
        Vehicle::from_spec(spec, "lift at the CG").unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

        /// With g(η) = 0 (W = B, CB = CG), no actuation and no current, dE_k/dt = −νᵀDν ≤ 0:
        /// the kinetic energy never grows, step by step.
        #[test]
        fn kinetic_energy_never_grows_without_actuation_or_current(
            which in 0usize..4,
            u in -2.0f64..2.0, v in -1.0f64..1.0, w in -1.0f64..1.0,
            p in -0.5f64..0.5, q in -0.3f64..0.3, r in -0.3f64..0.3,
            phi in -0.5f64..0.5, theta in -0.5f64..0.5,
        ) {
            let name = ["alr.yaml", "autosub5.yaml", "ah1.yaml", "remus100.yaml"][which];
            let veh = lift_at_cg(neutral(name, true));
            let mut s = sim(&veh);
            s.set_state([0.0, 0.0, 500.0, phi, theta, 0.0], [u, v, w, p, q, r]);
            let mut e = s.truth().kinetic_energy_j;
            for _ in 0..1000 {
                s.step(&[], 0.02);
                let e1 = s.truth().kinetic_energy_j;
                prop_assert!(e1 <= e * (1.0 + 1e-12) + 1e-12, "{name}: {e} → {e1}");
                e = e1;
            }
        }

        /// With weight and buoyancy the kinetic energy may grow at the expense of potential
        /// energy, but the total mechanical energy never grows.
        #[test]
        fn mechanical_energy_never_grows_with_restoring_forces(
            which in 0usize..4,
            u in -2.0f64..2.0, w in -0.5f64..0.5, q in -0.2f64..0.2,
            phi in -0.5f64..0.5, theta in -0.5f64..0.5,
        ) {
            let name = ["alr.yaml", "autosub5.yaml", "ah1.yaml", "remus100.yaml"][which];
            let veh = lift_at_cg(vehicle(name));
            let mut s = sim(&veh);
            s.set_state([0.0, 0.0, 500.0, phi, theta, 0.0], [u, 0.0, w, 0.0, q, 0.0]);
            let mut e = s.mechanical_energy();
            let scale = veh.buoyancy_n() * veh.spec.dimensions.length_m;
            for _ in 0..1000 {
                s.step(&[], 0.02);
                let e1 = s.mechanical_energy();
                prop_assert!(e1 <= e + 1e-9 * scale, "{name}: {e} → {e1}");
                e = e1;
            }
        }
    }
}

#[test]
fn the_sea_surface_bounds_a_buoyant_vehicle() {
    let v = vehicle("alr.yaml");
    let mut s = sim(&v);
    s.set_state([0.0, 0.0, 5.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let mut min_depth = f64::INFINITY;
    for _ in 0..6_000 {
        s.step(&[], 0.05);
        min_depth = min_depth.min(s.truth().position_ned_m[2]);
    }
    assert_eq!(min_depth, 0.0, "reaches the surface and stops there");
    let t = s.truth();
    let r = dynamics::rotation(t.euler_rad[0], t.euler_rad[1], t.euler_rad[2]);
    let vn = r * Vector3::from(t.velocity_body_mps);
    assert!(
        vn[2].abs() < 1e-9,
        "no vertical velocity at the surface: {}",
        vn[2]
    );
}

#[test]
fn the_seabed_bounds_a_heavy_vehicle_and_sets_the_altitude() {
    let mut spec = vehicle("alr.yaml").spec;
    spec.mass.mass_kg += 20.0;
    // Level trim (see `neutral`): it sinks straight down instead of gliding off on its trim.
    spec.mass.cg_m[0] = spec.mass.cb_m[0];
    let v = Vehicle::from_spec(spec, "heavy").unwrap();
    let env = Environment {
        seabed: Seabed::Sloping {
            depth_m: 30.0,
            slope_north: 0.1,
            slope_east: 0.0,
        },
        ..Environment::still_water()
    };
    let mut s = Simulator::new(&v, env, vec![], 1).unwrap();
    s.set_state([-50.0, 0.0, 10.0, 0.0, 0.0, 0.0], [0.0; 6]);
    // seabed at north −50: 30 + 0.1·(−50) = 25 m
    assert_relative_eq!(s.truth().altitude_m, 15.0, epsilon = 1e-12);
    run_dt(&mut s, &[], 300.0, 0.05);
    let t = s.truth();
    assert_relative_eq!(t.position_ned_m[2], 25.0, epsilon = 1e-9);
    assert_eq!(t.altitude_m, 0.0);
}

#[test]
fn a_drifting_vehicle_ends_up_moving_with_the_current() {
    let v = neutral("alr.yaml", false);
    let env = Environment {
        current: Current::Constant {
            north_m_s: 0.0,
            east_m_s: 0.3,
        },
        ..Environment::still_water()
    };
    let mut s = Simulator::new(&v, env, vec![], 1).unwrap();
    s.set_state([0.0, 0.0, 100.0, 0.0, 0.0, 0.0], [0.0; 6]);
    run_dt(&mut s, &[], 600.0, 0.05);
    let t = s.truth();
    // water-relative velocity decays to 0, so over ground it is the current (east, i.e. +y
    // in {b} while heading north)
    assert!(
        t.velocity_water_body_mps.iter().all(|x| x.abs() < 2e-3),
        "{:?}",
        t.velocity_water_body_mps
    );
    assert!((t.velocity_body_mps[1] - 0.3).abs() < 2e-3);
}

#[test]
fn a_depth_profile_current_is_interpolated_linearly() {
    let c = Current::Profile(vec![
        CurrentPoint {
            depth_m: 0.0,
            north_m_s: 0.5,
            east_m_s: 0.0,
        },
        CurrentPoint {
            depth_m: 100.0,
            north_m_s: 0.1,
            east_m_s: 0.2,
        },
    ]);
    let (v, g) = c.at(25.0);
    assert_relative_eq!(v[0], 0.4, epsilon = 1e-12);
    assert_relative_eq!(v[1], 0.05, epsilon = 1e-12);
    assert_relative_eq!(g[0], -0.004, epsilon = 1e-12);
    assert_eq!(c.at(500.0).0, [0.1, 0.2]);
    assert_eq!(c.at(-3.0).0, [0.5, 0.0]);
}

#[test]
fn bathymetry_grid_is_bilinear_and_clamped() {
    let g = Bathymetry::parse_csv("north\\east,0,100,200\n0,50,55,60\n100,52,57,62\n", "g.csv")
        .unwrap();
    // corner values, then the centre of the first cell: (50 + 55 + 52 + 57)/4 = 53.5
    assert_relative_eq!(g.depth_at(0.0, 0.0), 50.0);
    assert_relative_eq!(g.depth_at(100.0, 200.0), 62.0);
    assert_relative_eq!(g.depth_at(50.0, 50.0), 53.5, epsilon = 1e-12);
    // a quarter across in east, three quarters in north: 50 + 0.25·5 + 0.75·2 = 52.75
    assert_relative_eq!(g.depth_at(75.0, 25.0), 52.75, epsilon = 1e-12);
    assert_relative_eq!(g.depth_at(-1e6, 1e6), 60.0);
    let e = Bathymetry::parse_csv("x,0,100\n0,50,x\n1,2,3\n", "g.csv").unwrap_err();
    assert!(
        e.starts_with("g.csv:2: column 3: `x` is not a number"),
        "{e}"
    );
    let e = Bathymetry::parse_csv("x,0,100\n0,50\n", "g.csv").unwrap_err();
    assert!(e.contains("expected 3 cells"), "{e}");
}

#[test]
fn a_gridded_seabed_loads_from_a_scenario_file() {
    let dir = std::env::temp_dir().join(format!("seahelm-bathy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("b.csv"),
        "n\\e,-1000,1000\n-1000,80,80\n1000,120,120\n",
    )
    .unwrap();
    let spec: EnvironmentSpec = serde_saphyr::from_str(
        "origin: { lat_deg: 50.5, lon_deg: -4.0 }\nseabed: { grid: { file: b.csv } }\ncurrent: { constant: { north_m_s: 0.1, east_m_s: 0.0 } }\n",
    )
    .unwrap();
    let env = Environment::from_spec(&spec, &dir).unwrap();
    assert_relative_eq!(env.seabed.depth_at(0.0, 0.0), 100.0, epsilon = 1e-12);
    let bad: EnvironmentSpec = serde_saphyr::from_str(
        "origin: { lat_deg: 50.5, lon_deg: -4.0 }\nseabed: { grid: { file: missing.csv } }\n",
    )
    .unwrap();
    let e = Environment::from_spec(&bad, &dir).unwrap_err();
    assert!(e.message.contains("missing.csv"));
    assert_eq!(e.part, crate::environment::EnvPart::Seabed);
    std::fs::remove_dir_all(&dir).ok();
}

fn random_commands(k: usize) -> [f64; 3] {
    [
        30.0,
        (0.1 * (k as f64 * 0.01).sin()),
        0.05 * (k as f64 * 0.003).cos(),
    ]
}

#[test]
fn runs_are_deterministic_and_seeds_change_only_the_noise() {
    let v = vehicle("alr.yaml");
    let go = |seed: u64| {
        let mut s = Simulator::new(&v, Environment::still_water(), vec![], seed).unwrap();
        let mut log = Vec::new();
        for k in 0..3000 {
            s.step(&random_commands(k), DEFAULT_DT_S);
            let r = s.sensors(s.time());
            log.push((s.truth(), r));
        }
        log
    };
    let (a, b, c) = (go(7), go(7), go(8));
    // Debug formatting compares NaN (no bottom lock) as equal, and prints every bit of f64
    assert_eq!(
        format!("{a:?}"),
        format!("{b:?}"),
        "bit-identical with the same seed"
    );
    assert!(
        a.iter().zip(&c).all(|(x, y)| x.0 == y.0),
        "truth does not depend on the seed"
    );
    assert!(a.iter().zip(&c).any(|(x, y)| x.1 != y.1), "noise does");
}

#[test]
fn dead_and_stuck_actuators_are_detected_and_reduced_ones_are_not() {
    let v = vehicle("alr.yaml");
    let faults = vec![
        Fault {
            at_s: 1.0,
            duration_s: None,
            kind: FaultKind::ActuatorDead {
                effector: "propeller".into(),
            },
        },
        Fault {
            at_s: 1.0,
            duration_s: None,
            kind: FaultKind::ActuatorStuck {
                effector: "rudder".into(),
                value_deg: Some(5.0),
                value_rad_s: None,
            },
        },
        Fault {
            at_s: 1.0,
            duration_s: None,
            kind: FaultKind::ActuatorReduced {
                effector: "sternplanes".into(),
                factor: 0.5,
            },
        },
    ];
    let mut s = Simulator::new(&v, Environment::still_water(), faults, 1).unwrap();
    s.set_state(
        [0.0, 0.0, 50.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    // commanded to where the faults leave them: nothing to see yet
    let quiet = [0.0, 5f64.to_radians(), 0.0];
    run(&mut s, &quiet, 3.0);
    let cmd = [30.0, -10f64.to_radians(), 10f64.to_radians()];
    run(&mut s, &cmd, 5.0);
    let t = s.truth();
    assert_eq!(t.actuator_positions[0], 0.0, "dead propeller spun down");
    assert_relative_eq!(t.actuator_positions[1], 5f64.to_radians());
    assert_relative_eq!(t.actuator_positions[2], 10f64.to_radians(), epsilon = 1e-9);
    // half the lift of a healthy plane at the same speed and deflection (incidence included)
    let mut healthy = Simulator::new(&v, Environment::still_water(), vec![], 1).unwrap();
    healthy.set_state(
        [0.0, 0.0, 50.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    let p = healthy.plant();
    let pos = [0.0, 0.0, 10f64.to_radians()];
    let nr = dynamics::Vec6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut f1 = [0.0; 3];
    let mut f2 = [0.0; 3];
    let inp = |e: &'static [f64; 3]| Inputs {
        positions: &pos,
        effectiveness: e,
        current_ne: [0.0; 2],
        current_gradient: [0.0; 2],
    };
    let _ = p.effector_wrench(&nr, 50.0, &inp(&[1.0; 3]), &mut f1);
    let _ = p.effector_wrench(&nr, 50.0, &inp(&[1.0, 1.0, 0.5]), &mut f2);
    assert_relative_eq!(f2[2], 0.5 * f1[2], max_relative = 1e-12);
    // ½ρU²A·C_Lδ·δ = ½·1025·1·0.36·3·(10°) at depth ≥ D
    assert_relative_eq!(
        f1[2],
        0.5 * 1025.0 * 0.36 * 3.0 * 10f64.to_radians(),
        max_relative = 1e-12
    );
}

#[test]
fn a_current_change_takes_effect_at_its_time() {
    let v = neutral("alr.yaml", false);
    let faults = vec![Fault {
        at_s: 10.0,
        duration_s: None,
        kind: FaultKind::CurrentChange {
            current: Current::Constant {
                north_m_s: 0.5,
                east_m_s: 0.0,
            },
        },
    }];
    let mut s = Simulator::new(&v, Environment::still_water(), faults, 1).unwrap();
    s.set_state([0.0, 0.0, 100.0, 0.0, 0.0, 0.0], [0.0; 6]);
    run(&mut s, &[], 9.99);
    assert!(s.truth().velocity_water_body_mps[0].abs() < 1e-12);
    run(&mut s, &[], 0.02);
    assert!(matches!(s.current(), Current::Constant { north_m_s, .. } if *north_m_s == 0.5));
    assert!(s.truth().velocity_water_body_mps[0] < -0.49);
}

#[test]
fn faults_naming_unknown_effectors_or_sensors_are_rejected() {
    let v = vehicle("alr.yaml");
    let f = |kind| {
        vec![Fault {
            at_s: 0.0,
            duration_s: None,
            kind,
        }]
    };
    let e = Simulator::new(
        &v,
        Environment::still_water(),
        f(FaultKind::ActuatorDead {
            effector: "fin".into(),
        }),
        1,
    )
    .err()
    .unwrap()
    .to_string();
    // The nearest names by edit distance from `fin`: rudder 6, propeller 9, sternplanes 10.
    assert_eq!(
        e,
        "simulation: faults[0]: ALR has no effector named `fin`; did you mean `rudder`, \
         `propeller` or `sternplanes`?"
    );
    let e = Simulator::new(
        &v,
        Environment::still_water(),
        f(FaultKind::SensorNan {
            sensor: SensorId::Ins,
        }),
        1,
    )
    .err()
    .unwrap()
    .to_string();
    assert_eq!(e, "simulation: faults[0]: ALR has no Ins sensor");
    let e = Simulator::new(
        &v,
        Environment::still_water(),
        f(FaultKind::ActuatorStuck {
            effector: "rudder".into(),
            value_deg: None,
            value_rad_s: Some(3.0),
        }),
        1,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.contains("give `value_rad_s` for a thruster or `value_deg`"),
        "{e}"
    );
}

#[test]
fn health_monitors_report_dead_and_jammed_effectors_after_their_delay_and_have_faults() {
    // ALR's monitors report 1 s after a failure (vehicles/alr.yaml). The propeller dies and
    // the rudder jams at 1 s; the sternplanes lose half their force, which no monitor sees.
    let v = vehicle("alr.yaml");
    assert_eq!(
        v.spec.sensors.actuator_health.as_ref().unwrap().delay_s,
        1.0
    );
    let fault = |at_s: f64, duration_s: Option<f64>, kind| Fault {
        at_s,
        duration_s,
        kind,
    };
    let failures = || {
        vec![
            fault(
                1.0,
                None,
                FaultKind::ActuatorDead {
                    effector: "propeller".into(),
                },
            ),
            fault(
                1.0,
                None,
                FaultKind::ActuatorStuck {
                    effector: "rudder".into(),
                    value_deg: None,
                    value_rad_s: None,
                },
            ),
            fault(
                1.0,
                None,
                FaultKind::ActuatorReduced {
                    effector: "sternplanes".into(),
                    factor: 0.5,
                },
            ),
        ]
    };
    use ActuatorHealth::{Failed, Ok as Working, Unreported};
    let reports = |faults: Vec<Fault>, times: &[f64]| -> Vec<[ActuatorHealth; 3]> {
        let mut s = Simulator::new(&v, Environment::still_water(), faults, 1).unwrap();
        let mut out = Vec::new();
        for &t in times {
            while s.time() < t - 1e-9 {
                s.step(&[20.0, 0.0, 0.0], 0.01);
            }
            let r = s.sensors(s.time()).actuator_health;
            out.push([r[0], r[1], r[2]]);
        }
        out
    };
    let times = [0.5, 1.5, 2.0, 3.0, 5.0];
    assert_eq!(
        reports(failures(), &times),
        [
            [Working; 3],
            [Working; 3],
            [Failed, Failed, Working],
            [Failed, Failed, Working],
            [Failed, Failed, Working],
        ]
    );
    // Frozen from 1.5 s to 4 s: the report of 1.5 s (all working) until the fault ends.
    let mut faults = failures();
    faults.push(fault(
        1.5,
        Some(2.5),
        FaultKind::SensorFrozen {
            sensor: SensorId::ActuatorHealth,
        },
    ));
    assert_eq!(
        reports(faults, &times)[1..],
        [
            [Working; 3],
            [Working; 3],
            [Working; 3],
            [Failed, Failed, Working],
        ]
    );
    // Dropped out from 2.5 s on: nothing reported.
    let mut faults = failures();
    faults.push(fault(
        2.5,
        None,
        FaultKind::SensorDropout {
            sensor: SensorId::ActuatorHealth,
        },
    ));
    assert_eq!(
        reports(faults, &times)[3..],
        [[Unreported; 3], [Unreported; 3]]
    );
    // A jump means nothing for a flag; a vehicle without monitors has none to fault.
    let jump = vec![fault(
        1.0,
        None,
        FaultKind::SensorJump {
            sensor: SensorId::ActuatorHealth,
            offset: [1.0, 0.0, 0.0],
        },
    )];
    let e = Simulator::new(&v, Environment::still_water(), jump, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("a jump does not apply to the actuator health monitors"),
        "{e}"
    );
    let remus = vehicle("remus100.yaml");
    let nan = vec![fault(
        1.0,
        None,
        FaultKind::SensorNan {
            sensor: SensorId::ActuatorHealth,
        },
    )];
    let e = Simulator::new(&remus, Environment::still_water(), nan, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("has no actuator health monitors"), "{e}");
    // Without monitors every report is "unreported".
    let mut s = Simulator::new(&remus, Environment::still_water(), vec![], 1).unwrap();
    assert!(s
        .sensors(0.0)
        .actuator_health
        .iter()
        .all(|h| *h == Unreported));
}

#[test]
fn faults_parse_from_yaml() {
    let yaml = "- at_s: 600\n  kind: { actuator_dead: { effector: rudder } }\n- at_s: 700\n  duration_s: 60\n  kind: { sensor_jump: { sensor: gps, offset: [50, 0, 0] } }\n";
    let f: Vec<Fault> = serde_saphyr::from_str(yaml).unwrap();
    assert_eq!(
        f[1].kind,
        FaultKind::SensorJump {
            sensor: SensorId::Gps,
            offset: [50.0, 0.0, 0.0]
        }
    );
    let bad: Result<Vec<Fault>, _> =
        serde_saphyr::from_str("- at_s: 1\n  kind: { actuator_dead: { effector: r, when: 3 } }\n");
    assert!(bad.is_err());
}

#[test]
fn an_environment_spec_parses_and_loads() {
    let yaml = "origin: { lat_deg: 51.0, lon_deg: -10.0 }\ncurrent:\n  profile:\n    - { depth_m: 0, north_m_s: 0.3, east_m_s: 0 }\n    - { depth_m: 200, north_m_s: 0.0, east_m_s: 0.1 }\nseabed: { sloping: { depth_m: 120, slope_north: 0.01, slope_east: 0 } }\n";
    let spec: EnvironmentSpec = serde_saphyr::from_str(yaml).unwrap();
    let env = Environment::from_spec(&spec, Path::new(".")).unwrap();
    assert_relative_eq!(env.seabed.depth_at(1000.0, 0.0), 130.0, epsilon = 1e-12);
    assert_eq!(env.current.at(100.0).0, [0.15, 0.05]);
    let s = Simulator::new(&vehicle("alr.yaml"), env, Vec::new(), 1).unwrap();
    assert_eq!(s.truth().actuator_positions[2], 0.0);
    let bad = "origin: { lat_deg: 51.0, lon_deg: -10.0 }\ncurrent:\n  profile:\n    - { depth_m: 10, north_m_s: 0, east_m_s: 0 }\n    - { depth_m: 5, north_m_s: 0, east_m_s: 0 }\n";
    let spec: EnvironmentSpec = serde_saphyr::from_str(bad).unwrap();
    let e = Environment::from_spec(&spec, Path::new(".")).unwrap_err();
    assert_eq!(
        e.message,
        "current.profile[1]: depths must increase strictly"
    );
    assert_eq!(e.part, crate::environment::EnvPart::Current);
}
