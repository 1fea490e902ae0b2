//! Each mission in `missions/` flown by its helm against a toy kinematic vehicle — not the
//! simulator: the vehicle moves straight at the cruise speed towards D, changes depth at
//! 0.5 m/s towards the demand saturated by (6), and obeys the `simulation:` section's seabed
//! and faults. What this pins is the mission files and the helm together: every behaviour
//! completes, the health checks fire where the fault scenarios say, and each mission ends
//! with the outcome it promises. `seahelm run` flies them for real.

use abi_stable::std_types::ROption;
use seahelm::helm::{Helm, HelmInputs, Outcome};
use seahelm::mission::simulation::{FaultKind, SeabedSpec, SensorName};
use seahelm::mission::Mission;
use seahelm_plugin_api::NavState;
use std::path::Path;

const DT: f64 = 1.0;
const DVL_RANGE_M: f64 = 200.0;

fn seabed(m: &Mission, p: [f64; 2]) -> f64 {
    match m
        .spec
        .simulation
        .as_ref()
        .and_then(|s| s.seabed.as_ref())
        .map(|s| &s.value)
    {
        Some(SeabedSpec::Flat(f)) => f.depth.get().unwrap_or(1000.0),
        Some(SeabedSpec::Slope(s)) => {
            let (d0, g, a) = (
                s.depth.get().unwrap_or(100.0),
                s.gradient.get().unwrap_or(0.0),
                s.downhill.get().unwrap_or(0.0),
            );
            d0 + g * (p[0] * a.cos() + p[1] * a.sin())
        }
        _ => 1000.0,
    }
}

struct Run {
    outcome: Option<Outcome>,
    t: f64,
    max_depth: f64,
    behaviours: Vec<String>,
    events: Vec<String>,
}

fn fly(file: &str) -> Run {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(file);
    let m = Mission::load(&path).unwrap_or_else(|e| panic!("{}", e.render()));
    let mut h = Helm::new(&m);
    let sim = m.spec.simulation.clone().unwrap_or_default();
    let t_max = sim
        .max_time
        .as_ref()
        .and_then(|q| q.get())
        .unwrap_or(12.0 * 3600.0);
    let (mut p, mut d) = ([0.0f64, 0.0f64], 0.0f64);
    let mut gps_age = f64::INFINITY;
    let mut run = Run {
        outcome: None,
        t: 0.0,
        max_depth: 0.0,
        behaviours: vec![],
        events: vec![],
    };
    let mut depth_err = ROption::RNone;
    let mut t = 0.0;
    while t <= t_max {
        let mut nav = NavState {
            position_ned_m: [p[0], p[1], d],
            ..NavState::AT_ORIGIN
        };
        let alt = seabed(&m, p) - d;
        nav.altitude_m = if alt < DVL_RANGE_M {
            ROption::RSome(alt)
        } else {
            ROption::RNone
        };
        let mut inp = HelmInputs::nominal(t, nav);
        inp.gps_fix_age_s = gps_age;
        inp.feedback.depth_error_m = depth_err;
        for f in sim.faults.iter().map(|f| &f.value) {
            let at = f.at.get().unwrap_or(f64::INFINITY);
            if t < at {
                continue;
            }
            match &f.fault {
                FaultKind::ActuatorDead(a) => {
                    inp.actuators_available[a.index.value as usize] = false
                }
                FaultKind::SensorDropout(s) if s.sensor == SensorName::Depth => {
                    inp.depth_sensor_valid = false
                }
                FaultKind::SensorNan(s) if s.sensor == SensorName::Depth => {
                    inp.depth_sensor_m = f64::NAN
                }
                FaultKind::PluginFault(_) => inp.plugin_faulted = t < at + DT,
                FaultKind::Leak(_) => inp.leak = true,
                _ => {}
            }
        }
        let out = *h.tick(&inp);
        for e in h.drain_events().collect::<Vec<_>>() {
            run.events.push(format!(
                "{:.0} {} {}",
                e.t,
                e.event.kind(),
                e.event.detail(&h)
            ));
        }
        for r in h.drain_behaviour_log().collect::<Vec<_>>() {
            run.behaviours
                .push(format!("{} {}", h.node_path(r.node), r.status.name()));
        }
        if let Some(o) = out.outcome {
            run.outcome = Some(o);
            run.t = t;
            break;
        }
        // The toy vehicle.
        if out.emergency {
            d = (d - 0.5 * DT).max(0.0);
        } else {
            let g = out.goal;
            let (dn, de) = (g.destination_ne_m[0] - p[0], g.destination_ne_m[1] - p[1]);
            let dist = dn.hypot(de);
            let step = (g.cruise_speed_mps * DT).min(dist);
            if dist > 1e-9 {
                p = [p[0] + dn / dist * step, p[1] + de / dist * step];
            }
            let mut target = g.target_depth_m;
            if out.constraints.min_altitude_m > 0.0 {
                target = target
                    .min(seabed(&m, p) - out.constraints.min_altitude_m)
                    .max(0.0);
            }
            let dz = (target - d).clamp(-0.5 * DT, 0.5 * DT);
            d += dz;
            depth_err = ROption::RSome(target - d);
        }
        gps_age = if d < 0.5 { 0.0 } else { gps_age + DT };
        run.max_depth = run.max_depth.max(d);
        t += DT;
    }
    run
}

fn expect(file: &str, outcome: Outcome) -> Run {
    let r = fly(file);
    assert_eq!(
        r.outcome,
        Some(outcome),
        "{file}\nbehaviours: {:#?}\nevents: {:#?}",
        r.behaviours,
        r.events
    );
    r
}

#[test]
fn as5m062_completes_every_leg() {
    let r = expect("missions/as5m062.yaml", Outcome::Completed);
    let legs = r
        .behaviours
        .iter()
        .filter(|b| b.contains("/survey/leg ") && b.ends_with("success"))
        .count();
    assert_eq!(legs, 5, "{:#?}", r.behaviours);
    assert!(r
        .behaviours
        .last()
        .is_some_and(|b| b.contains("recovery fix")));
    // At 50 m altitude over an 80–120 m seabed: never deeper than 120 − 50 = 70 m.
    assert!(r.max_depth <= 70.0 + 1e-9, "{}", r.max_depth);
}

#[test]
fn alr4m130_profiles_both_transects_between_500_and_1500_m() {
    let r = expect("missions/alr4m130.yaml", Outcome::Completed);
    assert!((1450.0..=1560.0).contains(&r.max_depth), "{}", r.max_depth);
    let names: Vec<&str> = r.behaviours.iter().map(|s| s.as_str()).collect();
    assert_eq!(
        names,
        vec![
            "tree/ALR4M130/transect 1 (north-east) success",
            "tree/ALR4M130/surface for fix success",
            "tree/ALR4M130/GPS fix success",
            "tree/ALR4M130/transect 2 (north) success",
            "tree/ALR4M130/surface at end success",
        ]
    );
}

#[test]
fn ah1m007_completes_its_six_legs() {
    let r = expect("missions/ah1m007.yaml", Outcome::Completed);
    assert_eq!(
        r.behaviours.iter().filter(|b| b.contains("/leg ")).count(),
        6
    );
}

#[test]
fn fault_scenarios_end_as_expected() {
    let r = expect("missions/faults/as5-plane-loss.yaml", Outcome::Completed);
    assert!(
        r.events
            .iter()
            .any(|e| e.contains("health_tripped lost plane")),
        "{:#?}",
        r.events
    );
    let r = expect("missions/faults/alr-depth-sensor.yaml", Outcome::Emergency);
    // Dropout at 40 min = 2400 s: the last valid reading is at 2399 s, stale 5 s later.
    assert_eq!(r.t, 2404.0);
    let r = expect("missions/faults/ah1-thruster-loss.yaml", Outcome::Aborted);
    assert!(
        r.behaviours
            .iter()
            .any(|b| b == "abort/abort surface success"),
        "{:#?}",
        r.behaviours
    );
    let r = expect("missions/faults/plugin-fault.yaml", Outcome::Completed);
    assert!(
        r.events
            .iter()
            .any(|e| e.starts_with("600 warning plugin fault")),
        "{:#?}",
        r.events
    );
}
