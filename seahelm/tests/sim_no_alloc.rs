//! The simulator's tick path allocates nothing: `Simulator::step`, `Simulator::sensors` and
//! `Navigator::update`, with the executive's actuator fault detection reading the measured
//! positions (`Fdi::update`, which isolates the dying actuator here), are run under a counting global allocator after warm-up.

use seahelm::chain::{Fdi, FdiConfig};
use seahelm::navigation::Navigator;
use seahelm::sim::{Environment, Fault, FaultKind, Seabed, SensorId, Simulator};
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::MAX_EFFECTORS;
use std::path::Path;

seahelm_testkit::counting_allocator!();

#[test]
fn step_sensors_and_navigation_do_not_allocate() {
    for name in ["alr.yaml", "autosub5.yaml", "ah1.yaml"] {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../vehicles")
            .join(name);
        let v = Vehicle::load(&p).unwrap();
        let env = Environment {
            seabed: Seabed::Flat(100.0),
            ..Environment::still_water()
        };
        // fault paths run too: a sensor NaN window and an actuator dying mid-run
        let faults = vec![
            Fault {
                at_s: 1.0,
                duration_s: Some(1.0),
                kind: FaultKind::SensorNan {
                    sensor: SensorId::Depth,
                },
            },
            Fault {
                at_s: 2.0,
                duration_s: None,
                kind: FaultKind::ActuatorDead {
                    effector: v.effectors[0].name.clone(),
                },
            },
        ];
        let mut s = Simulator::new(&v, env.clone(), faults, 1).unwrap();
        let mut nav = Navigator::new(&v, env.origin);
        let mut fdi = Fdi::new(&v.effectors, FdiConfig::default());
        let mut sent = [0.0; MAX_EFFECTORS];
        s.set_state(
            [0.0, 0.0, 0.1, 0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        let cmd = [20.0, 0.05, 0.05, 10.0, 10.0, 10.0];
        sent[..6].copy_from_slice(&cmd);
        for _ in 0..10 {
            s.step(&cmd, 0.01);
            let r = s.sensors(s.time());
            nav.update(&r, s.time());
        }
        let before = seahelm_testkit::allocations();
        for _ in 0..4000 {
            s.step(&cmd, 0.01);
            let r = s.sensors(s.time());
            let _ = nav.update(&r, s.time());
            let _ = s.truth();
            let _ = fdi.update(s.time(), &r.actuator_positions, &r.actuator_health, 0.01);
            fdi.commanded(&sent);
            let _ = fdi.available();
            let _ = fdi.fixed_inputs();
        }
        // The dead actuator spins down from its 20 rad/s command: a residual of 20 rad/s,
        // over the threshold (5 % of the range) on ALR (±40 rad/s) and Autosub5 (±50 rad/s), under it on
        // AH-1 (±250 rad/s, r̄ = 25 rad/s).
        // Whatever the residual, a vehicle with health monitors has the failure reported.
        let e = &v.effectors[0];
        let detectable =
            cmd[0] > 0.05 * (e.bounds[1] - e.bounds[0]) || v.spec.sensors.actuator_health.is_some();
        assert_eq!(
            !fdi.available()[0],
            detectable,
            "{name}: isolation of the dead actuator"
        );
        let after = seahelm_testkit::allocations();
        assert_eq!(after - before, 0, "{name}: allocations in 4000 ticks");
    }
}
