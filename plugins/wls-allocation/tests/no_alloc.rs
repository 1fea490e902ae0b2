//! The tick path allocates no heap memory: a counting global allocator around solves of
//! saturated, unsaturated and rank-deficient problems.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

mod common;

use seahelm_plugin_api::{AllocationResult, Allocator};
use seahelm_wls_allocation::{WlsAllocation, WlsSettings};
seahelm_testkit::counting_allocator!();
use seahelm_testkit::allocations;

#[test]
fn solving_allocates_nothing() {
    let mut problems = vec![common::ah1(), common::autosub5()];
    let mut lost = common::ah1();
    lost.available[3] = false;
    problems.push(lost);
    let demands = [
        [10.0, 5.0, 20.0, 1.0, 2.0, 3.0],
        [300.0, -200.0, 400.0, 80.0, -150.0, 200.0],
    ];
    let mut a = WlsAllocation::with_settings(WlsSettings {
        rate_limit_n_per_s: [100.0; 16],
        ..WlsSettings::default()
    });
    let mut out = AllocationResult::ZERO;
    let before = allocations();
    for p in &problems {
        for d in demands {
            let mut p = *p;
            p.demand = d;
            a.solve(&p, &mut out).unwrap();
        }
    }
    a.reset();
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "{} allocations in 6 solves",
        after - before
    );
    assert!(out.saturated, "the last demand should saturate");
}
