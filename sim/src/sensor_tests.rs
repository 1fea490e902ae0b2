//! Sensors: rates, latency, DVL range, GPS at the surface, USBL, dropout, and sensor faults.

use super::tests::vehicle;
use super::*;
use seahelm_common::geodesy::TangentPlane;

/// ALR with every noise and bias set to zero, so readings can be compared with the truth.
fn quiet_alr() -> Vehicle {
    let mut s = vehicle("alr.yaml").spec;
    // Level at rest: ALR's 3 mm longitudinal trim offset would pitch it and move the antenna.
    s.mass.cg_m[0] = s.mass.cb_m[0];
    let x = &mut s.sensors;
    x.depth.noise_std_m = 0.0;
    x.ahrs.attitude_noise_std_deg = 0.0;
    x.ahrs.heading_noise_std_deg = 0.0;
    x.ahrs.heading_bias_deg = 0.0;
    x.ahrs.rate_noise_std_deg_s = 0.0;
    if let Some(d) = x.dvl.as_mut() {
        d.velocity_noise_std_m_s = 0.0;
        d.velocity_bias_m_s = [0.0; 3];
        d.altitude_noise_std_m = 0.0;
    }
    if let Some(g) = x.gps.as_mut() {
        g.noise_std_m = 0.0;
    }
    Vehicle::from_spec(s, "quiet").unwrap()
}

fn env(seabed: f64) -> Environment {
    Environment {
        seabed: Seabed::Flat(seabed),
        ..Environment::still_water()
    }
}

/// Steps at 0.01 s for `seconds`, calling `each` with the readings after every step.
fn collect(
    s: &mut Simulator,
    cmd: &[f64],
    seconds: f64,
    mut each: impl FnMut(&Simulator, &SensorReadings),
) {
    for _ in 0..(seconds / 0.01).round() as usize {
        s.step(cmd, 0.01);
        let r = s.sensors(s.time());
        each(s, &r);
    }
}

#[test]
fn sensors_sample_at_their_rates() {
    let mut s = Simulator::new(&quiet_alr(), env(150.0), vec![], 1).unwrap();
    s.set_state([0.0, 0.0, 100.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let (mut ahrs, mut depth, mut dvl) = (0, 0, 0);
    collect(&mut s, &[], 10.0, |_, r| {
        ahrs += r.ahrs.is_some() as usize;
        depth += r.depth.is_some() as usize;
        dvl += r.dvl.is_some() as usize;
    });
    // the first call samples every sensor, then 10 Hz AHRS, 1 Hz depth and DVL for 10 s
    assert_eq!((ahrs, depth, dvl), (101, 11, 11));
}

#[test]
fn readings_describe_the_truth_latency_earlier() {
    let mut s = Simulator::new(&quiet_alr(), env(1000.0), vec![], 1).unwrap();
    // sinking at a steady 0.5 m/s (set each step), depth latency 0.1 s
    s.set_state(
        [0.0, 0.0, 100.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
    );
    let mut history = Vec::new();
    let mut checked = 0;
    for _ in 0..300 {
        s.step(&[], 0.01);
        history.push((s.time(), s.truth().position_ned_m[2]));
        let r = s.sensors(s.time());
        let t = s.time();
        // before t = latency there is no older truth: the oldest sample is used
        if let Some(d) = r.depth.filter(|_| t > 0.5) {
            // the newest physics sample at or before t − latency (one 0.01 s step at most earlier)
            assert!(
                d.time_s <= t - 0.1 + 1e-9 && d.time_s > t - 0.1 - 0.0101,
                "{t}: {}",
                d.time_s
            );
            let (_, truth) = history
                .iter()
                .find(|(ht, _)| *ht == d.time_s)
                .copied()
                .unwrap();
            assert_eq!(d.depth_m, truth);
            checked += 1;
        }
    }
    assert_eq!(checked, 3, "1 Hz: at 1, 2 and 3 s");
}

#[test]
fn dvl_locks_within_its_range_and_not_beyond() {
    for (seabed, lock) in [(250.0, true), (350.0, false)] {
        let mut s = Simulator::new(&quiet_alr(), env(seabed), vec![], 1).unwrap();
        s.set_state(
            [0.0, 0.0, 100.0, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        let mut seen = None;
        collect(&mut s, &[], 1.5, |sim, r| {
            if let Some(d) = r.dvl {
                seen = Some((d, sim.truth()));
            }
        });
        let (d, _) = seen.expect("a DVL sample");
        assert_eq!(
            d.bottom_lock,
            lock,
            "altitude {} with 200 m range",
            seabed - 100.0
        );
        if lock {
            assert!((d.altitude_m - 150.0).abs() < 0.1, "{}", d.altitude_m);
            assert!(d.velocity_body_mps[0] > 0.9);
        } else {
            assert!(d.velocity_body_mps[0].is_nan() && d.altitude_m.is_nan());
        }
    }
}

#[test]
fn gps_fixes_only_at_the_surface_after_acquisition() {
    let v = vehicle("alr.yaml"); // noisy: σ = 2.5 m
    let mut s = Simulator::new(&v, env(1000.0), vec![], 9).unwrap();
    s.set_state([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let plane = TangentPlane::new(s.environment().origin);
    let mut first = None;
    let mut count = 0;
    collect(&mut s, &[], 60.0, |sim, r| {
        if let Some(f) = r.gps {
            first.get_or_insert(sim.time());
            count += 1;
            let p = plane.to_ned(f.lat_deg, f.lon_deg, 0.0);
            let t = sim.truth().position_ned_m;
            assert!(
                ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2)).sqrt() < 15.0,
                "6σ"
            );
        }
    });
    let first = first.expect("a fix at the surface");
    assert!(
        (first - 30.0).abs() < 0.02,
        "acquisition 30 s: first fix at {first}"
    );
    assert_eq!(count, 31, "1 Hz from 30 s to 60 s");
    // submerged: no fix, and the acquisition starts over on resurfacing
    let mut s = Simulator::new(&v, env(1000.0), vec![], 9).unwrap();
    s.set_state([0.0, 0.0, 20.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let mut any = false;
    collect(&mut s, &[], 10.0, |sim, r| {
        any |= r.gps.is_some() && sim.truth().position_ned_m[2] > 0.3
    });
    assert!(!any);
}

#[test]
fn usbl_fixes_arrive_every_period_with_range_dependent_noise() {
    let v = vehicle("autosub5.yaml");
    let mut s = Simulator::new(&v, env(5000.0), vec![], 2).unwrap();
    s.set_state([3000.0, 4000.0, 1000.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let plane = TangentPlane::new(s.environment().origin);
    let mut fixes = Vec::new();
    collect(&mut s, &[], 300.0, |sim, r| {
        if let Some(f) = r.usbl {
            fixes.push((
                sim.time(),
                plane.to_ned(f.lat_deg, f.lon_deg, f.depth_m),
                sim.truth().position_ned_m,
            ));
        }
    });
    // period 60 s: on the first call, then at 60, 120, 180, 240, 300 s
    assert_eq!(
        fixes.len(),
        6,
        "{:?}",
        fixes.iter().map(|f| f.0).collect::<Vec<_>>()
    );
    // σ = 1 m + 0.5 % of the 5.1 km slant range = 26.5 m: within 5σ
    for (_, p, t) in &fixes {
        assert!((p[0] - t[0]).abs() < 133.0 && (p[1] - t[1]).abs() < 133.0);
    }
    assert!(
        fixes.iter().any(|(_, p, t)| (p[0] - t[0]).abs() > 2.0),
        "noise grows with range"
    );
}

#[test]
fn dropout_probability_drops_that_share_of_samples() {
    let mut spec = quiet_alr().spec;
    spec.sensors.ahrs.dropout_probability = 0.3;
    let v = Vehicle::from_spec(spec, "drop").unwrap();
    let mut s = Simulator::new(&v, env(1000.0), vec![], 4).unwrap();
    s.set_state([0.0, 0.0, 50.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let mut n = 0;
    collect(&mut s, &[], 100.0, |_, r| n += r.ahrs.is_some() as usize);
    // 1000 samples, expect 700 kept, σ = √(1000·0.3·0.7) = 14.5: within 4σ
    assert!((n as f64 - 700.0).abs() < 58.0, "{n}");
}

#[test]
fn sensor_faults_freeze_nan_drop_and_jump() {
    let v = quiet_alr();
    let f = |at_s: f64, d: f64, kind| Fault {
        at_s,
        duration_s: Some(d),
        kind,
    };
    let faults = vec![
        f(
            5.0,
            10.0,
            FaultKind::SensorFrozen {
                sensor: SensorId::Depth,
            },
        ),
        f(
            5.0,
            10.0,
            FaultKind::SensorNan {
                sensor: SensorId::Ahrs,
            },
        ),
        f(
            5.0,
            10.0,
            FaultKind::SensorDropout {
                sensor: SensorId::Dvl,
            },
        ),
        f(
            5.0,
            10.0,
            FaultKind::SensorJump {
                sensor: SensorId::Gps,
                offset: [50.0, 0.0, 0.0],
            },
        ),
    ];
    let mut s = Simulator::new(&v, env(100.0), faults, 1).unwrap();
    // descending slowly so that depth changes
    s.set_state([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 6]);
    let plane = TangentPlane::new(s.environment().origin);
    let (mut frozen, mut nan, mut dvl_during, mut dvl_after, mut jumped) =
        (Vec::new(), 0, 0, 0, Vec::new());
    let mut gps_before_after = Vec::new();
    for _ in 0..2000 {
        let t = s.time();
        // hold the vehicle at the surface for the first 14 s (GPS), then put it at 20 m
        if t < 14.0 {
            s.set_state([0.0, 0.0, 0.1 * t, 0.0, 0.0, 0.0], [0.0; 6]);
        } else if t < 14.02 {
            s.set_state([0.0, 0.0, 20.0, 0.0, 0.0, 0.0], [0.0; 6]);
        }
        s.step(&[], 0.01);
        let t = s.time();
        let r = s.sensors(t);
        let during = (5.1..14.9).contains(&t);
        if let Some(d) = r.depth {
            if during {
                frozen.push(d.depth_m);
            }
        }
        if let Some(a) = r.ahrs {
            if during {
                assert!(a.euler_rad.iter().chain(&a.rates_radps).all(|x| x.is_nan()));
                nan += 1;
            } else if t > 15.1 {
                assert!(a.euler_rad.iter().all(|x| x.is_finite()), "recovers");
            }
        }
        if r.dvl.is_some() {
            if during {
                dvl_during += 1;
            } else if t > 15.1 {
                dvl_after += 1;
            }
        }
        if let Some(g) = r.gps {
            let p = plane.to_ned(g.lat_deg, g.lon_deg, 0.0);
            if during {
                jumped.push(p[0]);
            } else {
                gps_before_after.push(p[0]);
            }
        }
    }
    assert!(
        frozen.len() >= 9 && frozen.iter().all(|d| *d == frozen[0]),
        "{frozen:?}"
    );
    assert!(nan >= 90);
    assert_eq!(dvl_during, 0);
    assert!(dvl_after >= 4);
    // GPS acquisition is 30 s, longer than the surface time here: no GPS at all, so jump is
    // tested on its own below
    assert!(jumped.is_empty() && gps_before_after.is_empty());
}

#[test]
fn a_gps_jump_offsets_the_fix_for_its_duration() {
    let v = quiet_alr();
    let faults = vec![Fault {
        at_s: 40.0,
        duration_s: Some(5.0),
        kind: FaultKind::SensorJump {
            sensor: SensorId::Gps,
            offset: [50.0, -20.0, 0.0],
        },
    }];
    let mut s = Simulator::new(&v, env(100.0), faults, 1).unwrap();
    let plane = TangentPlane::new(s.environment().origin);
    let mut fixes = Vec::new();
    collect(&mut s, &[], 50.0, |sim, r| {
        if let Some(g) = r.gps {
            fixes.push((
                sim.time(),
                plane.to_ned(g.lat_deg, g.lon_deg, 0.0),
                sim.truth().position_ned_m,
            ));
        }
    });
    for (t, p, truth) in fixes {
        let (dn, de) = (p[0] - truth[0], p[1] - truth[1]);
        if (40.3..45.0).contains(&t) {
            assert!(
                (dn - 50.0).abs() < 1e-3 && (de + 20.0).abs() < 1e-3,
                "{t}: {dn} {de}"
            );
        } else if !(39.9..45.5).contains(&t) {
            assert!(dn.abs() < 1e-3 && de.abs() < 1e-3, "{t}: {dn} {de}");
        }
    }
}

#[test]
fn a_gps_bias_shifts_every_fix() {
    let mut spec = quiet_alr().spec;
    if let Some(g) = spec.sensors.gps.as_mut() {
        g.bias_m = [3.0, -4.0];
    }
    let v = Vehicle::from_spec(spec, "biased").unwrap();
    let mut s = Simulator::new(&v, env(100.0), vec![], 1).unwrap();
    let plane = TangentPlane::new(s.environment().origin);
    let mut n = 0;
    collect(&mut s, &[], 35.0, |sim, r| {
        if let Some(g) = r.gps {
            let p = plane.to_ned(g.lat_deg, g.lon_deg, 0.0);
            let t = sim.truth().position_ned_m;
            assert!((p[0] - t[0] - 3.0).abs() < 1e-3 && (p[1] - t[1] + 4.0).abs() < 1e-3);
            n += 1;
        }
    });
    assert!(n >= 5);
}
