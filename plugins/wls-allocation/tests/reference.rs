//! The WLS allocator against independent references: an interior-point QP solver on random
//! problems, the weighted pseudo-inverse (20) on feasible demands, and the pseudo-inverse plus
//! clamp (20)–(21) under saturation on the AH-1 and Autosub5 geometries.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

mod common;

use common::*;
use seahelm_plugin_api::{AllocationProblem, AllocationResult, Allocator, MAX_EFFECTORS};
use seahelm_wls_allocation::{WlsAllocation, WlsSettings};

fn solve_with(settings: WlsSettings, p: &AllocationProblem) -> AllocationResult {
    let mut a = WlsAllocation::with_settings(settings);
    let mut out = AllocationResult::ZERO;
    a.solve(p, &mut out).expect("valid problem");
    assert!(a.last_outcome().converged, "did not converge on {p:?}");
    out
}

fn solve(p: &AllocationProblem, gamma: f64) -> AllocationResult {
    solve_with(
        WlsSettings {
            gamma,
            max_iterations: 100,
            ..WlsSettings::default()
        },
        p,
    )
}

#[test]
fn matches_an_interior_point_qp_solution_on_random_problems() {
    let mut rng = Rng::new(0x5eed_a110c, 0);
    let mut worst: f64 = 0.0;
    let mut saturated = 0;
    let mut checked = 0;
    for trial in 0..300 {
        let n = 1 + trial % 8;
        let p = random_problem(&mut rng, n);
        if !p.available[..n].iter().any(|&a| a) {
            continue;
        }
        let gamma = [1.0, 1e2, 1e4, 1e6][trial % 4];
        let wls = solve(&p, gamma);
        let qp = qp_reference(&p, gamma);
        for i in 0..n {
            let err = (wls.forces_n[i] - qp[i]).abs();
            worst = worst.max(err);
            assert!(
                err <= 1e-6,
                "trial {trial} (n = {n}, γ = {gamma}), effector {i}: WLS {} N, QP {} N",
                wls.forces_n[i],
                qp[i]
            );
        }
        saturated += wls.saturated as usize;
        checked += 1;
    }
    // The comparison must have exercised the constrained case, not only the interior one.
    assert!(
        saturated > checked / 4 && saturated < checked,
        "{saturated} of {checked}"
    );
    eprintln!("largest |f_WLS − f_QP| over {checked} problems: {worst:.2e} N");
}

#[test]
fn a_feasible_demand_is_reproduced_as_the_weighted_pseudo_inverse_does() {
    let mut rng = Rng::new(42, 0);
    for (name, base) in [("AH-1", ah1()), ("Autosub5", autosub5())] {
        for _ in 0..20 {
            let mut p = base;
            // Unequal weights: Autosub5 is redundant in {X, M, N}, so (20) depends on them,
            // and the match below pins the convention W_u² = W.
            for i in 0..p.n as usize {
                p.weights[i] = rng.range(0.2, 5.0);
            }
            // A demand made from forces well inside the bounds is feasible.
            let mut f = [0.0; MAX_EFFECTORS];
            for i in 0..p.n as usize {
                f[i] = 0.5 * rng.range(p.force_min_n[i], p.force_max_n[i]);
            }
            for d in 0..6 {
                p.demand[d] = (0..p.n as usize).map(|i| p.tcm_columns[i][d] * f[i]).sum();
            }
            let out = solve(&p, 1e8);
            let reference = pinv_clamp(&p);
            for d in (0..6).filter(|&d| p.dof_selected[d]) {
                assert!(
                    (out.achieved[d] - p.demand[d]).abs() < 1e-5,
                    "{name} DOF {d}: achieved {} for {}",
                    out.achieved[d],
                    p.demand[d]
                );
            }
            for i in 0..p.n as usize {
                assert!(
                    (out.forces_n[i] - reference[i]).abs() < 1e-5,
                    "{name} effector {i}: {} vs (20) {}",
                    out.forces_n[i],
                    reference[i]
                );
            }
            assert!(!out.saturated, "{name}: feasible demand flagged saturated");
        }
    }
}

#[test]
fn an_unavailable_effector_gets_zero_and_its_only_dof_is_reported_lost() {
    // AH-1 without its lateral thruster (index 3): nothing else pushes in Y.
    let mut p = ah1();
    p.available[3] = false;
    p.demand = [30.0, 20.0, -10.0, 2.0, 1.0, 5.0];
    let out = solve(&p, 1e6);
    assert_eq!(out.forces_n[3], 0.0);
    assert_eq!(out.dof_lost, [false, true, false, false, false, false]);
    // Sway is not produced at all; yaw comes from the forward pair alone: with r × f̄ =
    // [0, 0, −r_y] for f̄ = [1, 0, 0], N = 0.3 f₄ − 0.3 f₅.
    assert!(out.achieved[1].abs() < 1e-12);
    assert!((0.3 * (out.forces_n[4] - out.forces_n[5]) - out.achieved[5]).abs() < 1e-12);
    assert!((out.achieved[5] - 5.0).abs() < 1e-4, "{:?}", out.achieved);
}

#[test]
fn a_lost_plane_is_covered_by_the_other_three() {
    // Autosub5 without the plane at a = −45° (index 2). The others give
    // M = c (f₃ − f₄ − f₅) and N = c (f₃ + f₄ − f₅) with c = 2.6 m × cos 45° = 1.838 m; the
    // propellers add no M and N = 0.25 (f₀ − f₁). M = 50 N·m with N = 0 is within reach
    // (f₄ ≈ −13.6 N, f₃ − f₅ ≈ 13.6 N).
    let mut p = autosub5();
    p.available[2] = false;
    p.demand = [100.0, 0.0, 0.0, 0.0, 50.0, 0.0];
    let out = solve(&p, 1e8);
    let f = out.forces_n;
    assert_eq!(f[2], 0.0);
    assert_eq!(out.dof_lost, [false; 6]);
    assert!(!out.saturated);
    let c = 2.6 * std::f64::consts::FRAC_1_SQRT_2;
    assert!((f[0] + f[1] - 100.0).abs() < 1e-4, "{f:?}");
    assert!((c * (f[3] - f[4] - f[5]) - 50.0).abs() < 1e-4, "{f:?}");
    assert!(
        (c * (f[3] + f[4] - f[5]) + 0.25 * (f[0] - f[1])).abs() < 1e-4,
        "{f:?}"
    );
    for (d, want) in [(0, 100.0), (4, 50.0), (5, 0.0)] {
        assert!((out.achieved[d] - want).abs() < 1e-4, "{:?}", out.achieved);
    }
}

#[test]
fn achieved_is_t_times_f_over_all_six_dofs() {
    // Autosub5 allocates {X, M, N} only, yet the roll moment its planes make is reported.
    let mut p = autosub5();
    p.demand = [60.0, 0.0, 0.0, 0.0, 20.0, -10.0];
    let out = solve(&p, 1e6);
    for d in 0..6 {
        let t: f64 = (0..6).map(|i| p.tcm_columns[i][d] * out.forces_n[i]).sum();
        assert!((out.achieved[d] - t).abs() < 1e-12);
    }
    // Each plane's roll arm is 0.6 m (r × f̄ = [0.6, 2.6 cos a, 2.6 sin a]).
    let k: f64 = 0.6 * out.forces_n[2..6].iter().sum::<f64>();
    assert!((out.achieved[3] - k).abs() < 1e-12);
}

#[test]
fn under_saturation_wls_has_no_more_priority_weighted_error_than_pseudo_inverse_and_clamp() {
    // One generator for both geometries, in this order: docs/GNC.md reports the same trial.
    let mut rng = Rng::new(7, 0);
    for (name, base, amplitude) in [
        ("AH-1", ah1(), AH1_AMPLITUDE),
        ("Autosub5", autosub5(), AS5_AMPLITUDE),
    ] {
        let gamma = SATURATION_GAMMA;
        let s = saturation_trial(
            &base,
            amplitude,
            SATURATION_DEMANDS,
            gamma,
            &mut rng,
            &mut |p| Some(solve(p, gamma)),
        );
        eprintln!(
            "{name}: {} saturated demands; WLS better by >1 % on {}; \
             mean ‖Q(Bf − v)‖ WLS {:.3}, pinv+clamp {:.3}",
            s.saturated, s.strictly_better, s.mean_error, s.mean_error_pinv_clamp
        );
        // WLS minimises fᵀWf + γe², and pseudo-inverse-plus-clamp is feasible, so
        // e_wls² ≤ e_pc² + f_pcᵀ W f_pc / γ: "lower or equal" up to the effort term.
        assert!(s.worst_excess <= 1e-9, "{name}: {s:?}");
        assert_eq!(s.demands, SATURATION_DEMANDS);
        assert!(s.saturated > 150, "{name}: the demands should saturate");
        assert!(
            s.strictly_better > s.saturated / 2,
            "{name}: WLS clearly better on only {} of {}",
            s.strictly_better,
            s.saturated
        );
        assert!(s.mean_error < s.mean_error_pinv_clamp, "{name}: {s:?}");
    }
}

#[test]
fn a_warm_start_converges_in_fewer_iterations_than_a_cold_one() {
    for (name, base, amplitude) in [
        ("AH-1", ah1(), AH1_AMPLITUDE),
        ("Autosub5", autosub5(), AS5_AMPLITUDE),
    ] {
        let settings = WlsSettings {
            max_iterations: 100,
            ..WlsSettings::default()
        };
        let mut warm = WlsAllocation::with_settings(settings);
        let mut cold = WlsAllocation::with_settings(settings);
        let (mut it_warm, mut it_cold) = (0, 0);
        let mut out = AllocationResult::ZERO;
        for k in 0..200 {
            // A slowly turning demand, large enough to keep several bounds active.
            let t = k as f64 * 0.01;
            let wave = [
                t.sin(),
                t.cos(),
                (0.7 * t).sin(),
                1.0,
                (1.3 * t).cos(),
                (0.5 * t).sin(),
            ];
            let mut p = base;
            for d in 0..6 {
                p.demand[d] = 0.6 * amplitude[d] * wave[d];
            }
            warm.solve(&p, &mut out).expect("valid problem");
            let warm_f = out.forces_n;
            assert!(warm.last_outcome().converged);
            it_warm += warm.last_outcome().iterations;
            cold.reset();
            cold.solve(&p, &mut out).expect("valid problem");
            assert!(cold.last_outcome().converged);
            it_cold += cold.last_outcome().iterations;
            // Same optimum either way.
            for i in 0..MAX_EFFECTORS {
                assert!((warm_f[i] - out.forces_n[i]).abs() < 1e-6);
            }
        }
        eprintln!("{name}: iterations over 200 ticks, warm {it_warm}, cold {it_cold}");
        assert!(
            2 * it_warm < it_cold,
            "{name}: warm {it_warm} vs cold {it_cold}"
        );
    }
}

#[test]
fn the_iteration_limit_still_gives_a_feasible_answer() {
    let mut p = ah1();
    p.demand = [200.0, 150.0, -200.0, 30.0, -40.0, 60.0];
    let out = solve_with(
        WlsSettings {
            max_iterations: 100,
            ..WlsSettings::default()
        },
        &p,
    );
    let mut a = WlsAllocation::with_settings(WlsSettings {
        max_iterations: 1,
        ..WlsSettings::default()
    });
    let mut limited = AllocationResult::ZERO;
    a.solve(&p, &mut limited).expect("valid problem");
    assert!(!a.last_outcome().converged);
    for i in 0..6 {
        let f = limited.forces_n[i];
        assert!(f.is_finite() && (p.force_min_n[i]..=p.force_max_n[i]).contains(&f));
    }
    // The truncated answer is worse than the optimum but still moves toward the demand.
    let e0 = weighted_error(&p, &[0.0; MAX_EFFECTORS]);
    let e1 = weighted_error(&p, &limited.forces_n);
    let e_opt = weighted_error(&p, &out.forces_n);
    assert!(
        e_opt <= e1 && e1 < e0,
        "optimum {e_opt}, limited {e1}, zero {e0}"
    );
}
