//! Time per WLS solve for 3, 6 and 8 effectors, on saturating demands that change a little
//! every tick (the warm-started case the executive runs). Criterion reports its estimate of
//! the mean; the p50/p99 lines come from timing `SAMPLES` single solves with `Instant`, both
//! warm-started and cold (reset before every solve: the worst case, when every active bound
//! has to be found again).
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use seahelm_gnc::tcm::tcm_column;
use seahelm_plugin_api::{AllocationProblem, AllocationResult, Allocator, EffectorGeometry};
use seahelm_testkit::allocation;
use seahelm_vehicle::Vehicle;
use seahelm_wls_allocation::{WlsAllocation, WlsSettings};
use std::hint::black_box;
use std::time::Instant;

const SAMPLES: usize = 100_000;

/// 3: AH-1's vertical thrusters (Z, K, M); 6: all of AH-1 (six DOFs); 8: AH-1 plus two
/// more lateral thrusters aft (six DOFs, redundant). AH-1 is `vehicles/ah1.yaml`. Thrusters
/// ±40 N.
fn problem(n: usize) -> AllocationProblem {
    let ah1 = Vehicle::load(allocation::vehicle_file("ah1")).expect("vehicles/ah1.yaml loads");
    let mut all: Vec<[f64; 6]> = ah1.effectors.iter().map(|e| e.tcm_column()).collect();
    for (position_m, direction) in [
        ([-0.7, 0.0, 0.1], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -0.2], [0.0, 1.0, 0.0]),
    ] {
        all.push(tcm_column(&EffectorGeometry {
            position_m,
            direction,
            input_min: -1.0,
            input_max: 1.0,
        }));
    }
    let dofs = if n == 3 {
        [false, false, true, true, true, false]
    } else {
        [true; 6]
    };
    allocation::problem(&all[..n], &[-40.0; 8], &[40.0; 8], dofs)
}

/// Demand at tick k: about 1.5× capacity, slowly turning.
fn demand(k: usize) -> [f64; 6] {
    let t = k as f64 * 0.01;
    [
        120.0 * t.sin(),
        60.0 * t.cos(),
        180.0 * (0.7 * t).sin(),
        35.0 * (0.3 * t).cos(),
        100.0 * (1.3 * t).cos(),
        80.0 * (0.5 * t).sin(),
    ]
}

fn percentiles(c: &mut Criterion) {
    let mut group = c.benchmark_group("wls_solve");
    for n in [3, 6, 8] {
        let base = problem(n);
        let mut a = WlsAllocation::with_settings(WlsSettings::default());
        let mut out = AllocationResult::ZERO;
        let demands: Vec<[f64; 6]> = (0..SAMPLES).map(demand).collect();
        let mut k = 0;
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let mut p = base;
                p.demand = demands[k % SAMPLES];
                k += 1;
                a.solve(black_box(&p), &mut out).unwrap();
                black_box(&out);
            })
        });

        for cold in [false, true] {
            let mut a = WlsAllocation::with_settings(WlsSettings::default());
            let mut ns = Vec::with_capacity(SAMPLES);
            let mut iterations = 0u64;
            for d in &demands {
                let mut p = base;
                p.demand = *d;
                if cold {
                    a.reset();
                }
                let t0 = Instant::now();
                a.solve(black_box(&p), &mut out).unwrap();
                ns.push(t0.elapsed().as_nanos() as u64);
                iterations += a.last_outcome().iterations as u64;
            }
            ns.sort_unstable();
            let pct = |q: f64| ns[((ns.len() - 1) as f64 * q) as usize];
            println!(
                "wls n={n} {}: p50 {} ns, p99 {} ns, max {} ns over {SAMPLES} solves \
                 ({:.2} iterations per solve)",
                if cold { "cold" } else { "warm" },
                pct(0.5),
                pct(0.99),
                ns[ns.len() - 1],
                iterations as f64 / SAMPLES as f64
            );
        }
    }
    group.finish();
}

criterion_group!(benches, percentiles);
criterion_main!(benches);
