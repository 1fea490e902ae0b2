//! The executive's actuator fault detection on worked numbers, against the simulator's
//! actuators (healthy, dead, stuck, less effective) under measurement noise.

use seahelm_chain::fdi::*;
use seahelm_common::events::Event;
use seahelm_common::readings::ActuatorHealth;
use seahelm_common::rng::Rng;
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_sim::actuators::{Actuator, ActuatorFault};
use seahelm_vehicle::{ActuatorModel, Effector, Vehicle};
use std::path::Path;

const DT: f64 = 0.1;
const UNREPORTED: ActuatorHealth = ActuatorHealth::Unreported;
const NO_REPORTS: [ActuatorHealth; MAX_EFFECTORS] = [UNREPORTED; MAX_EFFECTORS];

/// The detector with a 1 s debounce.
fn one_second() -> FdiConfig {
    FdiConfig {
        debounce_s: 1.0,
        ..FdiConfig::default()
    }
}

fn autosub5() -> Vehicle {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles/autosub5.yaml");
    match Vehicle::load(&p) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    }
}

/// An Autosub5 plane: ±20°, 15 °/s, T = 0.2 s; r̄ = 5 % of 40° = 2°.
fn plane() -> (Effector, Channel) {
    let e = autosub5().effectors[3].clone();
    let c = Channel::new(ActuatorModel::from_effector(&e), &FdiConfig::default());
    (e, c)
}

/// The simulator's actuator over one control period: ten 0.01 s steps, as `Flight` does.
fn plant_period(a: &mut Actuator, cmd: f64) {
    for _ in 0..10 {
        a.step(cmd, DT / 10.0);
    }
}

#[test]
fn the_reference_model_is_the_simulators_actuator_law() {
    // Worked: from 0 towards 10° the lag step (10° − u)(1 − e^(−0.01/0.2)) = 0.488° exceeds
    // the rate cap 15 °/s · 0.01 s = 0.15°, so after 0.1 s the plane is at exactly 1.5°.
    let (e, _) = plane();
    let m = ActuatorModel::from_effector(&e);
    let u = m.advance(0.0, 10f64.to_radians(), DT);
    assert!(
        (u - 1.5f64.to_radians()).abs() < 1e-12,
        "{}",
        u.to_degrees()
    );
    // And bit for bit the simulator's law over a rate-limited, saturating sequence
    // (commands beyond the ±20° bounds included).
    let mut a = Actuator::new(&e);
    let mut r = 0.0;
    for k in 0..300 {
        let cmd = (if (k / 30) % 2 == 0 { 35.0f64 } else { -35.0 }).to_radians();
        plant_period(&mut a, cmd);
        r = m.advance(r, cmd, DT);
        assert_eq!(r, a.position, "tick {k}");
    }
    assert!(
        r.to_degrees() < -19.5,
        "ends near the lower bound: {}",
        r.to_degrees()
    );
}

#[test]
fn a_stuck_plane_is_isolated_after_the_worked_detection_time() {
    // The plane sticks at 0° at t = 0 and is commanded to 10°. The model passes r̄ = 2° at
    // 2/15 s, so the first tick with |r| > r̄ is t = 0.2 s (model at 3.0°); the debounce of
    // 1 s counts that tick and nine more: isolation at t = 1.1 s, not before.
    let (_, mut c) = plane();
    c.update(0.0, 0.0, f64::NAN, DT, &one_second(), UNREPORTED);
    let mut isolated_at = None;
    for k in 1..=30 {
        let t = k as f64 * DT;
        let changed = c.update(t, 0.0, 10f64.to_radians(), DT, &one_second(), UNREPORTED);
        if changed && isolated_at.is_none() {
            isolated_at = Some(t);
        }
    }
    let t = isolated_at.expect("isolated");
    assert!((t - 1.1).abs() < 1e-9, "isolated at {t}");
    assert_eq!(c.isolated_at_s, t);
    // Held at its neutral 0°: no force, so `dead`.
    assert_eq!(c.diagnosis, Diagnosis::Dead);
}

#[test]
fn a_plane_stuck_at_10_deg_under_noise_is_stuck_at_10_deg() {
    // Healthy at 2°, sticks at +10° at t = 60 s while the command stays at 2°; feedback
    // noise σ = 0.1°. The residual is 8° from the first tick: isolated 1 s later, and the
    // running mean of the measured positions is within a few σ/√N of 10°.
    let (e, mut c) = plane();
    let mut a = Actuator::new(&e);
    let mut rng = Rng::new(7, 1);
    let sigma = 0.1f64.to_radians();
    let cmd = 2f64.to_radians();
    let mut first = None;
    let mut cmd_prev = f64::NAN;
    for k in 0..1200 {
        let t = k as f64 * DT;
        if k == 600 {
            a.fault = ActuatorFault::Stuck(10f64.to_radians());
        }
        if c.update(
            t,
            a.position + rng.gauss(sigma),
            cmd_prev,
            DT,
            &one_second(),
            UNREPORTED,
        ) && first.is_none()
        {
            first = Some((t, c.diagnosis));
        }
        plant_period(&mut a, cmd);
        cmd_prev = cmd;
    }
    let (t, d) = first.expect("isolated");
    // the fault acts during the period starting at 60.0 s: first seen at 60.1 s, +0.9 s
    assert!((t - 61.0).abs() < 1e-9, "isolated at {t}");
    let Diagnosis::Stuck(u) = d else {
        panic!("{d:?}")
    };
    assert!((u.to_degrees() - 10.0).abs() < 0.2, "{}", u.to_degrees());
    let Diagnosis::Stuck(u) = c.diagnosis else {
        panic!("{:?}", c.diagnosis)
    };
    // 51 s of samples after isolation: σ/√510 ≈ 0.004°
    assert!((u.to_degrees() - 10.0).abs() < 0.02, "{}", u.to_degrees());
}

#[test]
fn no_false_alarm_under_noise_rate_limiting_and_saturation() {
    // One hour of a healthy plane and a healthy propeller slewing at their rate limits
    // between commands beyond their bounds (so parked on them), with feedback noise 3×
    // the vehicles' (0.3°, 0.6 rad/s): never isolated, and the residual is the noise alone,
    // under 6σ (1.8° and 3.6 rad/s, below the thresholds r̄ = 2° and 5 rad/s).
    let v = autosub5();
    for (i, sigma) in [(3usize, 0.3f64.to_radians()), (0, 0.6)] {
        let e = &v.effectors[i];
        let mut c = Channel::new(ActuatorModel::from_effector(e), &FdiConfig::default());
        let mut a = Actuator::new(e);
        let mut rng = Rng::new(11, i as u64);
        let mut cmd_prev = f64::NAN;
        let mut worst: f64 = 0.0;
        for k in 0..36_000 {
            let t = k as f64 * DT;
            assert!(!c.update(
                t,
                a.position + rng.gauss(sigma),
                cmd_prev,
                DT,
                &one_second(),
                UNREPORTED
            ));
            worst = worst.max(c.residual.abs());
            // period 7.3 s square wave to 1.5× the bounds, plus a slow sine inside them
            let amp = if (k / 73) % 2 == 0 { 1.5 } else { -1.5 };
            let cmd = if k < 18_000 {
                amp * e.bounds[1]
            } else {
                0.5 * e.bounds[1] * (t * 0.7).sin()
            };
            plant_period(&mut a, cmd);
            cmd_prev = cmd;
        }
        assert!(!c.isolated(), "{}", e.name);
        assert!(
            worst < 6.0 * sigma && worst < c.threshold,
            "{}: worst residual {worst} vs threshold {}",
            e.name,
            c.threshold
        );
    }
}

#[test]
fn a_single_spike_over_the_threshold_does_not_isolate() {
    let (_, mut c) = plane();
    c.update(0.0, 0.0, f64::NAN, DT, &one_second(), UNREPORTED);
    for k in 1..100 {
        // every 5th sample 3° off (> r̄ = 2°): the debounce never completes
        let m = if k % 5 == 0 { 3f64.to_radians() } else { 0.0 };
        assert!(!c.update(k as f64 * DT, m, 0.0, DT, &one_second(), UNREPORTED));
    }
    assert!(!c.isolated());
}

#[test]
fn a_dead_propeller_is_unresponsive_while_spinning_down_then_dead() {
    // Autosub5 propeller at 30 rad/s dies at t = 10 s: it spins down at 10 rad/s² (3 s),
    // the model stays at 30 rad/s. r̄ = 5 rad/s is passed within 0.5 s; isolated while
    // still moving (unresponsive), then dead once it has held still near 0 for 1 s.
    let v = autosub5();
    let e = &v.effectors[0];
    let mut c = Channel::new(ActuatorModel::from_effector(e), &FdiConfig::default());
    let mut a = Actuator::new(e);
    a.position = 30.0;
    let mut seen = Vec::new();
    let mut cmd_prev = f64::NAN;
    for k in 0..200 {
        let t = k as f64 * DT;
        if k == 100 {
            a.fault = ActuatorFault::Dead;
        }
        if c.update(t, a.position, cmd_prev, DT, &one_second(), UNREPORTED) {
            seen.push((t, c.diagnosis));
        }
        plant_period(&mut a, 30.0);
        cmd_prev = 30.0;
    }
    assert_eq!(seen.len(), 2, "{seen:?}");
    assert_eq!(seen[0].1, Diagnosis::Unresponsive);
    assert!(seen[0].0 > 10.5 && seen[0].0 < 11.8, "{seen:?}");
    assert_eq!(seen[1].1, Diagnosis::Dead);
    assert!(seen[1].0 > 13.0 && seen[1].0 < 16.0, "{seen:?}");
}

#[test]
fn reduced_effectiveness_moves_normally_and_is_not_isolated() {
    // A fouled propeller follows its command: its position says nothing of its thrust.
    let (e, mut c) = plane();
    let mut a = Actuator::new(&e);
    a.effectiveness = 0.3;
    let mut cmd_prev = f64::NAN;
    for k in 0..600 {
        assert!(!c.update(
            k as f64 * DT,
            a.position,
            cmd_prev,
            DT,
            &one_second(),
            UNREPORTED
        ));
        let cmd = 0.2 * (k as f64 * 0.05).sin();
        plant_period(&mut a, cmd);
        cmd_prev = cmd;
    }
}

#[test]
fn the_vehicle_level_switches() {
    let v = autosub5();
    let stuck_at = |cfg: FdiConfig| {
        let mut f = Fdi::new(&v.effectors, cfg);
        let mut m = [0.0; MAX_EFFECTORS];
        f.update(0.0, &m, &NO_REPORTS, DT);
        f.commanded(&[0.0; MAX_EFFECTORS]);
        m[2] = 10f64.to_radians();
        let mut changed = 0;
        for k in 1..=20 {
            changed |= f.update(k as f64 * DT, &m, &NO_REPORTS, DT);
        }
        (f, changed)
    };
    let (on, changed) = stuck_at(FdiConfig::default());
    assert_eq!(changed, 1 << 2);
    assert_eq!(
        &on.available()[..7],
        &[true, true, false, true, true, true, false]
    );
    assert!((on.fixed_inputs()[2] - 10f64.to_radians()).abs() < 1e-12);
    assert!(on.fixed_inputs()[3].is_nan());
    let r = on.report();
    assert_eq!(r.len(), 1);
    assert_eq!(
        (r[0].effector.as_str(), r[0].classification, r[0].unit),
        ("plane_a_minus45", "stuck", "deg")
    );
    assert!((r[0].value.unwrap() - 10.0).abs() < 1e-9 && r[0].compensated);
    match on.event(2) {
        Event::ActuatorFault {
            effector: 2,
            isolated_at_s,
            diagnosis: Diagnosis::Stuck(u),
            thruster: false,
            compensated: true,
            ..
        } => {
            // 10° off from t = 0.1 s on, over the threshold for the 1 s debounce at 1.0 s.
            assert!((isolated_at_s - 1.0).abs() < 1e-9, "{isolated_at_s}");
            assert!((u - 10f64.to_radians()).abs() < 1e-12, "{u}");
        }
        e => panic!("{e:?}"),
    }

    let (no_comp, _) = stuck_at(FdiConfig {
        compensate_stuck: false,
        ..FdiConfig::default()
    });
    assert!(!no_comp.available()[2], "still isolated");
    assert!(no_comp.fixed_inputs()[2].is_nan(), "but not compensated");
    assert!(!no_comp.report()[0].compensated);

    let (off, changed) = stuck_at(FdiConfig {
        enabled: false,
        ..FdiConfig::default()
    });
    assert_eq!(changed, 0);
    assert_eq!(&off.available()[..6], &[true; 6]);
    assert!(off.report().is_empty());
}

#[test]
fn a_reported_failure_isolates_on_its_tick_even_with_the_residual_detection_off() {
    let v = autosub5();
    let off = FdiConfig {
        enabled: false,
        ..FdiConfig::default()
    };
    let mut f = Fdi::new(&v.effectors, off);
    let m = [0.0; MAX_EFFECTORS]; // every plane at neutral, as commanded
    f.commanded(&[0.0; MAX_EFFECTORS]);
    let mut reports = [ActuatorHealth::Ok; MAX_EFFECTORS];
    for k in 0..20 {
        assert_eq!(f.update(k as f64 * DT, &m, &reports, DT), 0, "tick {k}");
    }
    // Plane 3 reported failed at 2.0 s: out of the allocation on that tick, dead (still at
    // neutral) once the 1 s window of positions is full, which it already is.
    reports[3] = ActuatorHealth::Failed;
    assert_eq!(f.update(2.0, &m, &reports, DT), 1 << 3);
    assert!(!f.available()[3] && f.available()[2]);
    match f.event(3) {
        Event::ActuatorFault {
            effector: 3,
            isolated_at_s,
            diagnosis: Diagnosis::Dead,
            reported: true,
            ..
        } => assert_eq!(isolated_at_s, 2.0),
        e => panic!("{e:?}"),
    }
    assert_eq!(f.report()[0].found_by, "health_report");
    // Latched: a later "working" report does not bring it back.
    reports[3] = ActuatorHealth::Ok;
    assert_eq!(f.update(2.1, &m, &reports, DT), 0);
    assert!(!f.available()[3]);
    // With no position reading the report alone isolates, as unresponsive until positions
    // come back to classify by.
    let mut g = Fdi::new(&v.effectors, off);
    let mut failed = [ActuatorHealth::Unreported; MAX_EFFECTORS];
    failed[0] = ActuatorHealth::Failed;
    let mut nan = [0.0; MAX_EFFECTORS];
    nan[0] = f64::NAN;
    assert_eq!(g.update(0.0, &nan, &failed, DT), 1);
    assert!(matches!(
        g.event(0),
        Event::ActuatorFault {
            diagnosis: Diagnosis::Unresponsive,
            reported: true,
            ..
        }
    ));
}
