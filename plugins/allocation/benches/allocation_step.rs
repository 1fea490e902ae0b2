//! One allocation step of the pseudo-inverse allocator for 3, 6 and 8 effectors: the per-tick
//! path (cached pseudo-inverse: product, clamp, achieved wrench) and the path when the
//! configuration changed (SVD recomputed). Direct calls, no `.so` boundary.
//!
//! `cargo bench -p seahelm-allocation -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use seahelm_allocation::PseudoInverse;
use seahelm_gnc::tcm::tcm_columns;
use seahelm_plugin_api::*;
use seahelm_testkit::allocation::vehicle_file;
use seahelm_vehicle::Vehicle;
use std::hint::black_box;

/// An 8-thruster vectored ROV layout: four horizontal thrusters at ±45° on the corners and
/// four vertical ones, all six DOFs (over-actuated).
fn vectored_8() -> Vec<EffectorGeometry> {
    let c = std::f64::consts::FRAC_1_SQRT_2;
    let g = |position_m, direction| EffectorGeometry {
        position_m,
        direction,
        input_min: -1.0,
        input_max: 1.0,
    };
    vec![
        g([0.15, -0.2, 0.0], [c, c, 0.0]),
        g([0.15, 0.2, 0.0], [c, -c, 0.0]),
        g([-0.15, -0.2, 0.0], [c, -c, 0.0]),
        g([-0.15, 0.2, 0.0], [c, c, 0.0]),
        g([0.12, -0.22, 0.0], [0.0, 0.0, 1.0]),
        g([0.12, 0.22, 0.0], [0.0, 0.0, 1.0]),
        g([-0.12, -0.22, 0.0], [0.0, 0.0, 1.0]),
        g([-0.12, 0.22, 0.0], [0.0, 0.0, 1.0]),
    ]
}

/// The effector geometry of `vehicles/<name>.yaml`, in file order.
fn vehicle(name: &str) -> Vec<EffectorGeometry> {
    let v = Vehicle::load(vehicle_file(name)).unwrap_or_else(|e| panic!("{e}"));
    v.effectors.iter().map(|e| e.geometry()).collect()
}

fn problem(geometry: &[EffectorGeometry], sel: [bool; 6]) -> AllocationProblem {
    let mut p = AllocationProblem::EMPTY;
    p.n = geometry.len() as u32;
    p.tcm_columns = tcm_columns(geometry).expect("at most 16 effectors");
    for i in 0..geometry.len() {
        p.available[i] = true;
        p.force_min_n[i] = -40.0;
        p.force_max_n[i] = 40.0;
    }
    p.dof_selected = sel;
    p.demand = [30.0, 5.0, -4.0, 1.0, 3.0, -2.0];
    p
}

fn bench(c: &mut Criterion) {
    let ctx = Context {
        log: Logger::new(HostServices::SILENT, "bench"),
    };
    let cases = [
        (
            "3_alr",
            problem(&vehicle("alr"), [true, false, false, false, true, true]),
        ),
        ("6_ah1", problem(&vehicle("ah1"), [true; 6])),
        ("8_vectored", problem(&vectored_8(), [true; 6])),
    ];
    let mut g = c.benchmark_group("allocation_step");
    for (name, p) in &cases {
        let mut a = PseudoInverse::new(&Params::parse("", &[]).expect("no params"), &ctx)
            .expect("constructs");
        let mut out = AllocationResult::ZERO;
        g.bench_function(format!("cached/{name}"), |b| {
            b.iter(|| {
                a.solve(black_box(p), &mut out).expect("solves");
                black_box(&out);
            })
        });
        let mut q = *p;
        g.bench_function(format!("recompute/{name}"), |b| {
            b.iter(|| {
                q.configuration_epoch = q.configuration_epoch.wrapping_add(1);
                a.solve(black_box(&q), &mut out).expect("solves");
                black_box(&out);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
