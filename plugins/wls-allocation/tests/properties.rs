//! Properties that hold for every problem: the bounds (with the rate window folded in) are
//! respected, unavailable effectors get exactly zero, and every output is finite.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

mod common;

use proptest::prelude::*;
use seahelm_plugin_api::{AllocationProblem, AllocationResult, Allocator, MAX_EFFECTORS};
use seahelm_wls_allocation::{WlsAllocation, WlsSettings};

fn problems() -> impl Strategy<Value = AllocationProblem> {
    (
        1usize..=MAX_EFFECTORS,
        prop::collection::vec(-2.0f64..2.0, 6 * MAX_EFFECTORS),
        prop::collection::vec((-100.0f64..100.0, 0.0f64..100.0), MAX_EFFECTORS),
        prop::collection::vec(any::<bool>(), MAX_EFFECTORS),
        prop::collection::vec(0.01f64..100.0, MAX_EFFECTORS),
        (
            prop::array::uniform6(any::<bool>()),
            prop::array::uniform6(0.0f64..10.0),
        ),
        prop::array::uniform6(-1e4f64..1e4),
    )
        .prop_map(|(n, cols, bounds, avail, weights, (sel, prio), demand)| {
            let mut p = AllocationProblem::EMPTY;
            p.n = n as u32;
            for i in 0..MAX_EFFECTORS {
                p.tcm_columns[i].copy_from_slice(&cols[6 * i..6 * i + 6]);
                // A width of 0 (lo = hi) is allowed: a control surface at zero speed.
                let (lo, width) = bounds[i];
                p.force_min_n[i] = lo;
                p.force_max_n[i] = lo + if width < 5.0 { 0.0 } else { width };
                p.available[i] = avail[i];
                p.weights[i] = weights[i];
            }
            p.dof_selected = sel;
            p.dof_priority = prio;
            p.demand = demand;
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn forces_stay_in_bounds_and_unavailable_effectors_are_zero(
        p in problems(),
        iterations in 1u32..30,
        gamma in prop::sample::select(vec![1e-3, 1.0, 1e3, 1e6, 1e9]),
    ) {
        let mut a = WlsAllocation::with_settings(WlsSettings {
            gamma,
            max_iterations: iterations,
            ..WlsSettings::default()
        });
        let mut out = AllocationResult::ZERO;
        a.solve(&p, &mut out).unwrap();
        for i in 0..MAX_EFFECTORS {
            let f = out.forces_n[i];
            prop_assert!(f.is_finite());
            if i < p.n as usize && p.available[i] {
                prop_assert!(p.force_min_n[i] <= f && f <= p.force_max_n[i],
                    "effector {} force {} outside [{}, {}]", i, f, p.force_min_n[i], p.force_max_n[i]);
            } else {
                prop_assert_eq!(f, 0.0);
            }
        }
        prop_assert!(out.achieved.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn rate_limits_bound_the_change_per_tick(
        p in problems(),
        second in prop::array::uniform6(-1e4f64..1e4),
        rate in 1.0f64..500.0,
    ) {
        let dt = 0.05;
        let mut a = WlsAllocation::with_settings(WlsSettings {
            rate_limit_n_per_s: [rate; MAX_EFFECTORS],
            dt_s: dt,
            ..WlsSettings::default()
        });
        let mut first = AllocationResult::ZERO;
        a.solve(&p, &mut first).unwrap();
        let mut q = p;
        q.demand = second;
        let mut out = AllocationResult::ZERO;
        a.solve(&q, &mut out).unwrap();
        for i in 0..p.n as usize {
            if p.available[i] {
                let (f0, f1) = (first.forces_n[i], out.forces_n[i]);
                prop_assert!((f1 - f0).abs() <= rate * dt * (1.0 + 1e-12),
                    "effector {}: {} → {} faster than {} N/s", i, f0, f1, rate);
                prop_assert!(p.force_min_n[i] <= f1 && f1 <= p.force_max_n[i]);
            }
        }
    }
}

#[test]
fn a_rate_window_outside_moved_bounds_collapses_onto_the_nearest_bound() {
    // The executive narrowed a plane's bounds (the vehicle slowed down) faster than the
    // rate allows: the physical bound wins.
    let mut p = common::autosub5();
    p.demand = [0.0, 0.0, 0.0, 0.0, 400.0, 0.0];
    let mut b = WlsAllocation::with_settings(WlsSettings {
        rate_limit_n_per_s: [10.0; MAX_EFFECTORS],
        dt_s: 0.1,
        ..WlsSettings::default()
    });
    let mut out = AllocationResult::ZERO;
    // First tick: no previous force, so no rate window; the planes saturate at ±30 N.
    b.solve(&p, &mut out).unwrap();
    let before = out.forces_n;
    assert!(before[2..6].iter().all(|f| f.abs() > 29.0), "{before:?}");
    let mut slow = p;
    for i in 2..6 {
        slow.force_min_n[i] = -5.0;
        slow.force_max_n[i] = 5.0;
    }
    // Now the window f_prev ± 1 N lies outside the new bounds ±5 N.
    b.solve(&slow, &mut out).unwrap();
    for i in 2..6 {
        assert_eq!(
            out.forces_n[i].abs(),
            5.0,
            "plane {i}: {} (was {})",
            out.forces_n[i],
            before[i]
        );
        assert_eq!(out.forces_n[i].signum(), before[i].signum());
    }
}
