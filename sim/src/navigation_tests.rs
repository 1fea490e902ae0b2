use crate::harness::AlrAutopilot;
use crate::sensors::{AhrsReading, DepthReading, DvlReading, PositionFix};
use crate::tests::vehicle;
use crate::{Environment, Fault, FaultKind, Seabed, SensorId, Simulator};
use abi_stable::std_types::ROption;
use approx::assert_relative_eq;
use seahelm_common::events::{Event, TimedEvent};
use seahelm_common::geodesy::GeoPoint;
use seahelm_common::readings::SensorReadings;
use seahelm_navigation::*;

const ORIGIN: GeoPoint = GeoPoint {
    lat_deg: 50.5,
    lon_deg: -4.0,
};

fn env(seabed_m: f64) -> Environment {
    Environment {
        origin: ORIGIN,
        seabed: Seabed::Flat(seabed_m),
        ..Environment::still_water()
    }
}

fn ahrs(t: f64, psi: f64) -> AhrsReading {
    AhrsReading {
        time_s: t,
        euler_rad: [0.0, 0.0, psi],
        rates_radps: [0.0; 3],
    }
}

/// Readings with an AHRS sample, a locked DVL reporting body velocity `v`, and a depth.
fn dr_readings(t: f64, psi: f64, v: [f64; 3]) -> SensorReadings {
    SensorReadings {
        time_s: t,
        ahrs: Some(ahrs(t, psi)),
        depth: Some(DepthReading {
            time_s: t,
            depth_m: 30.0,
        }),
        dvl: Some(DvlReading {
            time_s: t,
            bottom_lock: true,
            velocity_body_mps: v,
            altitude_m: 20.0,
        }),
        ..SensorReadings::EMPTY
    }
}

#[test]
fn dead_reckoning_integrates_equation_4_on_worked_numbers() {
    let v = vehicle("alr.yaml");
    let mut nav = Navigator::new(&v, ORIGIN);
    // heading 30°, 1 m/s forward and 0.2 m/s to starboard, for 10 s in 0.5 s ticks:
    // ṗ = R(ψ)·v = [cos30·1 − sin30·0.2, sin30·1 + cos30·0.2] = [0.766025, 0.673205]
    let psi = 30f64.to_radians();
    let s0 = nav.update(&dr_readings(0.0, psi, [1.0, 0.2, 0.0]), 0.0);
    assert_eq!(s0.source, NavSource::DeadReckoningDvl);
    let mut s = s0;
    for k in 1..=20 {
        let t = k as f64 * 0.5;
        s = nav.update(&dr_readings(t, psi, [1.0, 0.2, 0.0]), t);
    }
    assert_relative_eq!(s.position_ned_m[0], 7.660254, epsilon = 1e-6);
    assert_relative_eq!(s.position_ned_m[1], 6.732051, epsilon = 1e-6);
    assert_eq!(s.position_ned_m[2], 30.0, "depth from the depth sensor");
    assert_eq!(s.altitude_m, ROption::RSome(20.0));
    assert_eq!(s.velocity_body_mps, [1.0, 0.2, 0.0]);
    // lat/lon agree with the tangent plane
    let back = nav
        .plane()
        .to_ned(s.lat_deg, s.lon_deg, s.position_ned_m[2]);
    assert_relative_eq!(back[0], s.position_ned_m[0], epsilon = 1e-3);
}

#[test]
fn a_gps_fix_pulls_the_estimate_as_equation_5_says() {
    let v = vehicle("alr.yaml");
    let alpha = v.spec.navigation.complementary_gain;
    assert_eq!(alpha, 0.9);
    let mut nav = Navigator::new(&v, ORIGIN);
    nav.update(&dr_readings(0.0, 0.0, [0.0; 3]), 0.0);
    nav.set_position([100.0, 0.0, 0.0]);
    let fix_ned = [110.0, 20.0];
    let (lat, lon, _) = nav.plane().to_geodetic([fix_ned[0], fix_ned[1], 0.0]);
    let mut r = dr_readings(1.0, 0.0, [0.0; 3]);
    r.gps = Some(PositionFix {
        time_s: 1.0,
        lat_deg: lat,
        lon_deg: lon,
        depth_m: 0.0,
    });
    let s = nav.update(&r, 1.0);
    // 0.9·(100, 0) + 0.1·(110, 20) = (101, 2)
    assert_relative_eq!(s.position_ned_m[0], 101.0, epsilon = 1e-6);
    assert_relative_eq!(s.position_ned_m[1], 2.0, epsilon = 1e-6);
    match nav.events() {
        [TimedEvent {
            t: 1.0,
            event:
                Event::NavFix {
                    fix: FixKind::Gps,
                    innovation_m,
                },
        }] => {
            assert_relative_eq!(innovation_m[0], 10.0, epsilon = 1e-6);
            assert_relative_eq!(innovation_m[1], 20.0, epsilon = 1e-6);
        }
        e => panic!("{e:?}"),
    }
    // k more fixes leave α^k of the error: after 10 more, 0.9^11 of the initial (10, 20)
    for k in 2..=11 {
        let mut r = dr_readings(k as f64, 0.0, [0.0; 3]);
        r.gps = Some(PositionFix {
            time_s: k as f64,
            lat_deg: lat,
            lon_deg: lon,
            depth_m: 0.0,
        });
        nav.update(&r, k as f64);
    }
    let p = nav.state().position_ned_m;
    assert_relative_eq!(110.0 - p[0], 10.0 * 0.9f64.powi(11), epsilon = 1e-5);
    assert_relative_eq!(20.0 - p[1], 20.0 * 0.9f64.powi(11), epsilon = 1e-5);
    // a NaN fix is rejected
    let mut r = dr_readings(12.0, 0.0, [0.0; 3]);
    r.gps = Some(PositionFix {
        time_s: 12.0,
        lat_deg: f64::NAN,
        lon_deg: lon,
        depth_m: 0.0,
    });
    nav.update(&r, 12.0);
    assert_eq!(nav.state().position_ned_m, p);
    assert!(nav.events().is_empty());
}

#[test]
fn a_fix_after_a_long_leg_is_fused_with_the_weight_of_the_grown_uncertainty() {
    // ALR (drift_rate_dvl_m_s 0.01 by default, GPS σ 2.5 m): 1000 s of DVL dead reckoning
    // grow σ_dr from 0 to 0.01·1000 = 10 m. A fix 10 m north of the estimate then gets
    // α = 2.5² / (10² + 2.5²) = 6.25 / 106.25 = 0.0588 (below the cap 0.9): the estimate moves
    // 0.9412·10 = 9.41 m, and σ_dr² becomes α²·100 + (1 − α)²·6.25 = 5.882 m²
    // (= 100·6.25/106.25, the Kalman posterior), σ_dr = 2.425 m.
    let v = vehicle("alr.yaml");
    assert_eq!(v.spec.navigation.drift_rate_dvl_m_s, 0.01);
    assert_eq!(v.spec.sensors.gps.as_ref().unwrap().noise_std_m, 2.5);
    let mut nav = Navigator::new(&v, ORIGIN);
    nav.update(&dr_readings(0.0, 0.0, [0.0; 3]), 0.0);
    nav.set_position([100.0, 0.0, 0.0]);
    for k in 1..=1000 {
        nav.update(&dr_readings(k as f64, 0.0, [0.0; 3]), k as f64);
    }
    assert_relative_eq!(nav.horizontal_sigma_m(), 10.0, epsilon = 1e-9);
    let (lat, lon, _) = nav.plane().to_geodetic([110.0, 0.0, 0.0]);
    let mut r = dr_readings(1001.0, 0.0, [0.0; 3]);
    r.gps = Some(PositionFix {
        time_s: 1001.0,
        lat_deg: lat,
        lon_deg: lon,
        depth_m: 0.0,
    });
    let s = nav.update(&r, 1001.0);
    // σ_dr grew to 10.01 m in the step before the fix: α = 6.25 / (10.01² + 6.25)
    let var = 10.01f64 * 10.01;
    let alpha = 6.25 / (var + 6.25);
    assert_relative_eq!(alpha, 0.0587, epsilon = 1e-4);
    assert_relative_eq!(
        s.position_ned_m[0],
        100.0 + 10.0 * (1.0 - alpha),
        epsilon = 1e-6
    );
    assert_relative_eq!(s.position_ned_m[1], 0.0, epsilon = 1e-6);
    assert_relative_eq!(
        nav.horizontal_sigma_m(),
        (var * 6.25 / (var + 6.25)).sqrt(),
        epsilon = 1e-9
    );
    assert_relative_eq!(nav.horizontal_sigma_m(), 2.425, epsilon = 1e-3);
}

fn switches(nav: &Navigator) -> Vec<(NavSource, NavSource)> {
    nav.events()
        .iter()
        .filter_map(|e| match e {
            TimedEvent {
                event: Event::NavSourceChanged { from, to },
                ..
            } => Some((*from, *to)),
            _ => None,
        })
        .collect()
}

/// Flies the ALR autopilot at `depth` for `seconds`, navigating at 10 Hz, and collects every
/// source switch with its time.
fn fly(
    sim: &mut Simulator,
    nav: &mut Navigator,
    ap: &AlrAutopilot,
    seconds: f64,
    log: &mut Vec<(f64, NavSource, NavSource)>,
) {
    let dt = 0.02;
    let steps = (seconds / dt).round() as usize;
    for k in 0..steps {
        let cmd = ap.commands(&sim.truth());
        sim.step(&cmd, dt);
        if k % 5 == 0 {
            let t = sim.time();
            let r = sim.sensors(t);
            nav.update(&r, t);
            for (from, to) in switches(nav) {
                log.push((t, from, to));
            }
        }
    }
}

#[test]
fn ins_falls_back_to_dvl_then_model_and_returns() {
    use NavSource::*;
    let v = vehicle("autosub5.yaml");
    let faults = vec![
        Fault {
            at_s: 20.0,
            duration_s: Some(40.0),
            kind: FaultKind::SensorNan {
                sensor: SensorId::Ins,
            },
        },
        Fault {
            at_s: 35.0,
            duration_s: Some(15.0),
            kind: FaultKind::SensorDropout {
                sensor: SensorId::Dvl,
            },
        },
    ];
    let mut sim = Simulator::new(&v, env(80.0), faults, 3).unwrap();
    sim.set_state(
        [0.0, 0.0, 40.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    let mut nav = Navigator::new(&v, ORIGIN);
    let mut log = Vec::new();
    // Autosub5 has no hand autopilot: fly straight with trimmed propellers, planes neutral.
    let dt = 0.02;
    for k in 0..(80.0 / dt) as usize {
        sim.step(&[32.0, 32.0], dt);
        if k % 5 == 0 {
            let t = sim.time();
            let r = sim.sensors(t);
            nav.update(&r, t);
            for (from, to) in switches(&nav) {
                log.push((t, from, to));
            }
        }
    }
    let seq: Vec<_> = log.iter().map(|(_, f, t)| (*f, *t)).collect();
    assert_eq!(
        seq,
        vec![
            (Invalid, Ins),
            (Ins, DeadReckoningDvl),
            (DeadReckoningDvl, DeadReckoningModel),
            (DeadReckoningModel, DeadReckoningDvl),
            (DeadReckoningDvl, Ins),
        ]
    );
    // timings: a source goes stale sensor_timeout_s = 2 s after its last good sample (INS at
    // 25 Hz before the NaN at 20 s, DVL at 5 Hz before its dropout at 35 s, both ≤ 0.2 s
    // early, seen at the next 10 Hz navigation tick); DVL back at 50 s, INS back at 60 s
    let at = |i: usize| log[i].0;
    assert!(at(1) > 21.7 && at(1) < 22.2, "{}", at(1));
    assert!(at(2) > 36.7 && at(2) < 37.2, "{}", at(2));
    assert!(at(3) > 49.9 && at(3) < 50.5, "{}", at(3));
    assert!(at(4) > 59.9 && at(4) < 60.3, "{}", at(4));
    // the estimate stayed continuous across the switches: within a few metres of truth
    let err = (0..2)
        .map(|i| (nav.state().position_ned_m[i] - sim.truth().position_ned_m[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(err < 3.0, "{err}");
}

#[test]
fn alr_without_ins_uses_dvl_near_the_bottom_and_the_model_beyond_its_range() {
    use NavSource::*;
    let v = vehicle("alr.yaml");
    // seabed 300 m, DVL range 200 m: lock below ~100 m depth
    let mut sim = Simulator::new(
        &v,
        env(300.0),
        vec![Fault {
            at_s: 400.0,
            duration_s: Some(10.0),
            kind: FaultKind::SensorDropout {
                sensor: SensorId::Ahrs,
            },
        }],
        5,
    )
    .unwrap();
    sim.set_state(
        [0.0, 0.0, 150.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    sim.set_actuator_positions(&[30.0, 0.0, 0.0]);
    let mut nav = Navigator::new(&v, ORIGIN);
    nav.set_position([0.0, 0.0, 150.0]);
    let mut ap = AlrAutopilot {
        propeller_rad_s: 30.0,
        depth_m: 150.0,
        heading_rad: 0.0,
    };
    let mut log = Vec::new();
    fly(&mut sim, &mut nav, &ap, 100.0, &mut log);
    assert_eq!(nav.state().source, DeadReckoningDvl);
    ap.depth_m = 50.0; // altitude 250 m > 200 m range
    fly(&mut sim, &mut nav, &ap, 300.0, &mut log);
    assert_eq!(nav.state().source, DeadReckoningModel);
    fly(&mut sim, &mut nav, &ap, 30.0, &mut log);
    let seq: Vec<_> = log.iter().map(|(_, f, t)| (*f, *t)).collect();
    assert_eq!(
        seq,
        vec![
            (Invalid, DeadReckoningDvl),
            (DeadReckoningDvl, DeadReckoningModel),
            (DeadReckoningModel, Invalid),
            (Invalid, DeadReckoningModel),
        ]
    );
    // the switch to the model happens when the altitude passes 200 m (depth 100 m)
    let (t_model, ..) = log[1];
    let (t_invalid, ..) = log[2];
    assert!(
        t_invalid > 403.0 && t_invalid < 403.3,
        "AHRS stale 3 s after 400 s: {t_invalid}"
    );
    assert!(t_model > 100.0 && t_model < 400.0);
    // while the AHRS was out the estimate was held, not propagated
    assert_eq!(nav.state().source, DeadReckoningModel);
}

#[test]
fn invalid_holds_the_estimate() {
    let v = vehicle("alr.yaml");
    let mut nav = Navigator::new(&v, ORIGIN);
    nav.update(&dr_readings(0.0, 0.0, [1.0, 0.0, 0.0]), 0.0);
    nav.update(&dr_readings(1.0, 0.0, [1.0, 0.0, 0.0]), 1.0);
    let p = nav.state().position_ned_m;
    // only depth from here on: AHRS goes stale after 3 s
    let only_depth = |t: f64| SensorReadings {
        time_s: t,
        depth: Some(DepthReading {
            time_s: t,
            depth_m: 30.0,
        }),
        ..SensorReadings::EMPTY
    };
    nav.update(&only_depth(4.5), 4.5);
    assert_eq!(nav.state().source, NavSource::Invalid);
    assert_eq!(
        switches(&nav),
        vec![(NavSource::DeadReckoningDvl, NavSource::Invalid)]
    );
    let held = nav.state().position_ned_m;
    assert_eq!(p[0], 1.0, "propagated (4) while valid: 1 m/s for 1 s");
    assert_eq!(held, p, "not propagated once invalid");
    nav.update(&only_depth(100.0), 100.0);
    assert_eq!(nav.state().position_ned_m, held);
}

#[test]
fn model_dead_reckoning_uses_the_steady_speed_of_the_measured_propeller() {
    let v = vehicle("alr.yaml");
    let mut nav = Navigator::new(&v, ORIGIN);
    let mut r = SensorReadings {
        ahrs: Some(ahrs(0.0, 0.0)),
        ..SensorReadings::EMPTY
    };
    r.actuator_positions[0] = 30.0;
    let s = nav.update(&r, 0.0);
    assert_eq!(s.source, NavSource::DeadReckoningModel);
    assert_relative_eq!(
        s.velocity_body_mps[0],
        v.steady_surge_speed(&[30.0]),
        epsilon = 1e-12
    );
    r.ahrs = Some(ahrs(10.0, 0.0));
    let s = nav.update(&r, 10.0);
    assert_relative_eq!(s.position_ned_m[0], 10.0 * 1.07724, epsilon = 1e-4);
}

// ALR: m + X_u̇ = 1226 + 100.3 = 1326.3 kg, d_l = 13.3, d_q = 65.21, k_T = 0.1 N·s².
// Steady speeds u = (−d_l + √(d_l² + 4·d_q·k_T·n²))/(2·d_q): 1.077240 m/s at 30 rad/s,
// 1.467739 m/s at 40 rad/s. τ_u at 1.077240 m/s = 1326.3/(13.3 + 2·65.21·1.077240) =
// 8.623893 s; one second later u = 1.077240 + (1.467739 − 1.077240)·(1 − e^(−1/8.623893))
// = 1.077240 + 0.390499·0.109486 = 1.119994 m/s.
#[test]
fn model_dead_reckoning_lags_a_propeller_step_with_the_hull_surge_time_constant() {
    let v = vehicle("alr.yaml");
    assert_relative_eq!(
        v.surge_time_constant_s(1.077_240_15),
        8.623_893,
        epsilon = 1e-5
    );
    let mut nav = Navigator::new(&v, ORIGIN);
    let mut r = SensorReadings {
        ahrs: Some(ahrs(0.0, 0.0)),
        ..SensorReadings::EMPTY
    };
    r.actuator_positions[0] = 30.0;
    let s = nav.update(&r, 0.0);
    assert_relative_eq!(s.velocity_body_mps[0], 1.077_240, epsilon = 1e-6);
    r.actuator_positions[0] = 40.0;
    r.ahrs = Some(ahrs(1.0, 0.0));
    let s = nav.update(&r, 1.0);
    assert_relative_eq!(s.velocity_body_mps[0], 1.119_994, epsilon = 1e-6);
}

#[test]
fn dead_reckoning_drift_over_one_hour_with_dvl() {
    // ALR at 100 m over a 150 m seabed, 1 h straight north with the hand autopilot on truth,
    // navigating from its PNI compass (0.3° heading bias) and DVL (2 mm/s surge bias).
    let v = vehicle("alr.yaml");
    let mut sim = Simulator::new(&v, env(150.0), vec![], 11).unwrap();
    sim.set_state(
        [0.0, 0.0, 100.0, 0.0, 0.0, 0.0],
        [1.077, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    sim.set_actuator_positions(&[30.0, 0.0, 0.0]);
    let mut nav = Navigator::new(&v, ORIGIN);
    nav.set_position([0.0, 0.0, 100.0]);
    let ap = AlrAutopilot {
        propeller_rad_s: 30.0,
        depth_m: 100.0,
        heading_rad: 0.0,
    };
    let mut log = Vec::new();
    fly(&mut sim, &mut nav, &ap, 3600.0, &mut log);
    assert_eq!(nav.state().source, NavSource::DeadReckoningDvl);
    let t = sim.truth();
    let e = nav.state().position_ned_m;
    let distance = t.position_ned_m[0];
    let drift =
        ((e[0] - t.position_ned_m[0]).powi(2) + (e[1] - t.position_ned_m[1]).powi(2)).sqrt();
    // Expected from the biases alone: cross-track d·sin(0.3°), along-track 0.002 m/s·3600 s
    let cross = distance * 0.3f64.to_radians().sin();
    let along = 0.002 * 3600.0;
    let expected = (cross * cross + along * along).sqrt();
    println!(
        "DR drift over 1 h with DVL: {drift:.1} m after {distance:.0} m ({:.2} % of distance travelled; bias budget {expected:.1} m)",
        100.0 * drift / distance
    );
    assert!(
        (drift - expected).abs() < 0.15 * expected,
        "drift {drift} vs {expected}"
    );
    // the compass bias turns the estimate to starboard of the truth: east error positive
    assert!(e[1] - t.position_ned_m[1] > 0.8 * cross);
}

#[test]
fn a_usbl_fix_is_fused_like_gps_and_ignored_under_the_ins() {
    let v = vehicle("autosub5.yaml");
    let mut nav = Navigator::new(&v, ORIGIN);
    nav.update(&dr_readings(0.0, 0.0, [0.0; 3]), 0.0);
    nav.set_position([0.0, 0.0, 30.0]);
    let (lat, lon, _) = nav.plane().to_geodetic([-40.0, 10.0, 0.0]);
    let usbl = PositionFix {
        time_s: 1.0,
        lat_deg: lat,
        lon_deg: lon,
        depth_m: 30.0,
    };
    let mut r = dr_readings(1.0, 0.0, [0.0; 3]);
    r.usbl = Some(usbl);
    let s = nav.update(&r, 1.0);
    // 0.9·(0, 0) + 0.1·(−40, 10) = (−4, 1)
    assert_relative_eq!(s.position_ned_m[0], -4.0, epsilon = 1e-6);
    assert_relative_eq!(s.position_ned_m[1], 1.0, epsilon = 1e-6);
    assert!(matches!(
        nav.events(),
        [TimedEvent {
            event: Event::NavFix {
                fix: FixKind::Usbl,
                ..
            },
            ..
        }]
    ));
    // with a valid INS the INS position is used directly and fixes are not fused on top
    let (ilat, ilon, _) = nav.plane().to_geodetic([7.0, 8.0, 0.0]);
    let mut r = dr_readings(2.0, 0.0, [0.0; 3]);
    r.ins = Some(crate::InsReading {
        time_s: 2.0,
        valid: true,
        lat_deg: ilat,
        lon_deg: ilon,
        depth_m: 31.0,
        euler_rad: [0.0, 0.0, 0.1],
        velocity_body_mps: [1.0, 0.0, 0.0],
        rates_radps: [0.0; 3],
    });
    r.usbl = Some(usbl);
    let s = nav.update(&r, 2.0);
    assert_eq!(s.source, NavSource::Ins);
    assert_relative_eq!(s.position_ned_m[0], 7.0, epsilon = 1e-6);
    assert_relative_eq!(s.position_ned_m[1], 8.0, epsilon = 1e-6);
    assert_eq!(s.position_ned_m[2], 31.0);
    assert_eq!(
        switches(&nav),
        vec![(NavSource::DeadReckoningDvl, NavSource::Ins)]
    );
    assert_eq!(nav.events().len(), 1, "no fix fused under the INS");
}
