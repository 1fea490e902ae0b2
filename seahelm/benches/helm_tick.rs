//! One helm tick: the reference tree shape (N legs, K guard conditions) and the AS5M062 tree.
//! Steady state while a leg runs: time advances one tick per iteration, so every 1000th tick
//! is a leg change; when the mission completes the helm is replaced by a fresh clone (once per
//! N·1000 ticks, which amortises to well under a nanosecond). Events are drained every tick,
//! as the executive does.

use criterion::{criterion_group, criterion_main, Criterion};
use seahelm::helm::{reference, Helm, HelmInputs};
use seahelm::mission::Mission;
use seahelm_plugin_api::NavState;
use std::hint::black_box;
use std::path::Path;

fn inputs(t: f64, n: f64, e: f64, d: f64) -> HelmInputs<'static> {
    let mut nav = NavState {
        position_ned_m: [n, e, d],
        ..NavState::AT_ORIGIN
    };
    nav.altitude_m = abi_stable::std_types::ROption::RSome(50.0);
    let mut inp = HelmInputs::nominal(t, nav);
    inp.gps_fix_age_s = 10.0;
    inp
}

fn run(c: &mut Criterion, name: &str, template: Helm, pos: [f64; 3]) {
    let mut helm = template.clone();
    let mut t = 0.0;
    c.bench_function(name, |b| {
        b.iter(|| {
            let inp = inputs(t, pos[0], pos[1], pos[2]);
            let out = helm.tick(black_box(&inp));
            let done = out.outcome.is_some();
            black_box(out.goal.target_depth_m);
            for e in helm.drain_events() {
                black_box(e);
            }
            for r in helm.drain_behaviour_log() {
                black_box(r);
            }
            t += reference::DT_S;
            if done {
                helm = template.clone();
                t = 0.0;
            }
        })
    });
}

fn reference_tree(c: &mut Criterion) {
    for (n, k) in [(10, 5), (100, 20)] {
        let src = reference::mission_yaml(n, k);
        let m = Mission::from_str(&src, Path::new("reference.yaml"))
            .expect("the reference mission parses");
        run(
            c,
            &format!("helm_tick/reference N={n} K={k}"),
            Helm::new(&m),
            [0.0, 0.0, 20.0],
        );
    }
}

fn as5m062(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions/as5m062.yaml");
    let m = Mission::load(&path).expect("as5m062 parses");
    // On the first track, 300 m short of its end: a track running with six health checks.
    run(c, "helm_tick/AS5M062", Helm::new(&m), [0.0, 0.0, 30.0]);
}

criterion_group!(benches, reference_tree, as5m062);
criterion_main!(benches);
