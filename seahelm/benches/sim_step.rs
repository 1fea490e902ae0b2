//! One RK4 physics step (actuators, four plant evaluations, boundaries, latency history) per
//! vehicle, and one step plus a sensor sampling call.

use criterion::{criterion_group, criterion_main, Criterion};
use seahelm::sim::{Environment, Seabed, Simulator, DEFAULT_DT_S};
use seahelm::vehicle::Vehicle;
use std::hint::black_box;
use std::path::Path;

fn load(name: &str) -> Vehicle {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../vehicles")
        .join(name);
    Vehicle::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn bench(c: &mut Criterion) {
    let cases: [(&str, &[f64]); 4] = [
        ("alr", &[30.0, 0.05, -0.03]),
        ("autosub5", &[32.0, 32.0, 0.02, -0.01, 0.03, 0.0]),
        ("ah1", &[50.0, -40.0, 30.0, 20.0, 100.0, 90.0]),
        ("remus100", &[120.0, 0.05, -0.05]),
    ];
    let mut g = c.benchmark_group("rk4_step");
    for (name, cmd) in cases {
        let v = load(&format!("{name}.yaml"));
        let env = Environment {
            seabed: Seabed::Flat(150.0),
            ..Environment::still_water()
        };
        let mut s = Simulator::new(&v, env, vec![], 1).unwrap();
        s.set_state(
            [0.0, 0.0, 50.0, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        g.bench_function(name, |b| b.iter(|| s.step(black_box(cmd), DEFAULT_DT_S)));
        g.bench_function(format!("{name}+sensors"), |b| {
            b.iter(|| {
                s.step(black_box(cmd), DEFAULT_DT_S);
                black_box(s.sensors(s.time()))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
