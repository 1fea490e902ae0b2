//! Allocation algorithms (paper Sec. 4.5, (17)–(23)) on the AH-1's geometry: three vertical
//! thrusters f̄ = [0,0,1] at [0.6,0,0], [−0.5,−0.3,0], [−0.5,0.3,0]; one lateral f̄ = [0,1,0]
//! at [0.7,0,0]; two forward f̄ = [1,0,0] at [−0.6,∓0.3,0]; columns [f̄; r×f̄] (17).

use super::super::child::Ctx;
use super::super::report::CheckResult;
use super::super::subject::{ah1_problem, wrench_of, AllocatorSubject, Subject, AH1_BOUND_N};
use seahelm_common::rng::Rng;
use seahelm_plugin_api::*;

const DOF: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];

fn construct(ctx: &Ctx, check: &str) -> Result<AllocatorSubject, CheckResult> {
    AllocatorSubject::construct(ctx.module, ctx.id, "{}")
        .map_err(|e| CheckResult::fail(check, format!("cannot construct with defaults: {e}")))
}

fn forces(rng: &mut Rng, p: &AllocationProblem, lo: f64, hi: f64) -> [f64; MAX_EFFECTORS] {
    let mut f = [0.0; MAX_EFFECTORS];
    for (i, x) in f.iter_mut().enumerate().take(p.n as usize) {
        if p.available[i] {
            let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
            *x = sign * rng.range(lo, hi) * AH1_BOUND_N;
        }
    }
    f
}

/// Allocation tolerance: 1e-4 of the largest demand component (+1e-4 N). Loose enough for a
/// weighted least-squares method that trades a tiny allocation error for effort, tight
/// enough that any real mistake (a wrong column, a sign) shows.
pub const RELATIVE_TOLERANCE: f64 = 1e-4;

fn tol(tau: &[f64; 6]) -> f64 {
    RELATIVE_TOLERANCE * (1.0 + tau.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
}

/// Selected DOFs where `a` and `b` differ by more than `tol`.
fn mismatch(a: &[f64; 6], b: &[f64; 6], sel: &[bool; 6], tol: f64) -> Option<usize> {
    (0..6).find(|&k| sel[k] && (a[k] - b[k]).abs() > tol)
}

fn solve(a: &mut AllocatorSubject, p: &AllocationProblem) -> Result<AllocationResult, PluginError> {
    let mut r = AllocationResult::ZERO;
    a.call_finite(p, &mut r)?;
    Ok(r)
}

fn within_bounds(p: &AllocationProblem, r: &AllocationResult) -> Option<String> {
    for i in 0..MAX_EFFECTORS {
        let f = r.forces_n[i];
        if i >= p.n as usize {
            if f != 0.0 {
                return Some(format!(
                    "force {i} is {f} N beyond the {} effectors (must be 0)",
                    p.n
                ));
            }
            continue;
        }
        let slack = 1e-9 * AH1_BOUND_N;
        if f < p.force_min_n[i] - slack || f > p.force_max_n[i] + slack {
            return Some(format!(
                "effector {i}: force {f} N outside [{}, {}] N (21)",
                p.force_min_n[i], p.force_max_n[i]
            ));
        }
    }
    None
}

pub fn feasible_reproduced(ctx: &Ctx) -> CheckResult {
    const C: &str = "allocation_feasible_reproduced";
    let mut a = match construct(ctx, C) {
        Ok(a) => a,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let p0 = ah1_problem(AH1_BOUND_N);
    let trials = ctx.sweep / 2 + 1;
    for k in 0..trials {
        let mut p = p0;
        p.demand = wrench_of(&p, &forces(&mut rng, &p, 0.0, 0.5));
        let r = match solve(&mut a, &p) {
            Ok(r) => r,
            Err(e) => return CheckResult::fail(C, format!("trial {k}: {e}")),
        };
        let t = tol(&p.demand);
        if let Some(d) = mismatch(&r.achieved, &p.demand, &p.dof_selected, t) {
            return CheckResult::fail(C, format!("trial {k}: a feasible demand {:?} was achieved as {:?} ({} off by {:.3e}, tolerance {t:.1e})", p.demand, r.achieved, DOF[d], (r.achieved[d] - p.demand[d]).abs()));
        }
        let tf = wrench_of(&p, &r.forces_n);
        if let Some(d) = mismatch(&tf, &r.achieved, &[true; 6], t) {
            return CheckResult::fail(
                C,
                format!(
                    "trial {k}: the reported achieved wrench is not T·f ({}: {} vs {})",
                    DOF[d], r.achieved[d], tf[d]
                ),
            );
        }
        if let Some(why) = within_bounds(&p, &r) {
            return CheckResult::fail(C, format!("trial {k}: {why}"));
        }
    }
    CheckResult::pass(C, format!("{trials} demands T·f with |f| ≤ half the bounds on the AH-1: reproduced within 1e-4 relative, achieved = T·f"))
}

pub fn infeasible_bounded(ctx: &Ctx) -> CheckResult {
    const C: &str = "allocation_infeasible_bounded";
    let mut a = match construct(ctx, C) {
        Ok(a) => a,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let p0 = ah1_problem(AH1_BOUND_N);
    let trials = ctx.sweep / 2 + 1;
    for k in 0..trials {
        let mut p = p0;
        p.demand = wrench_of(&p, &forces(&mut rng, &p, 2.0, 4.0));
        let r = match solve(&mut a, &p) {
            Ok(r) => r,
            Err(e) => return CheckResult::fail(C, format!("trial {k}: {e}")),
        };
        if let Some(why) = within_bounds(&p, &r) {
            return CheckResult::fail(
                C,
                format!("trial {k}: infeasible demand {:?}: {why}", p.demand),
            );
        }
        if !r.saturated {
            return CheckResult::fail(
                C,
                format!(
                    "trial {k}: infeasible demand {:?} not flagged as saturated",
                    p.demand
                ),
            );
        }
    }
    CheckResult::pass(C, format!("{trials} demands needing 2–4× the force bounds: every force within its bounds, each flagged saturated"))
}

pub fn unavailable_zero(ctx: &Ctx) -> CheckResult {
    const C: &str = "allocation_unavailable_zero";
    let mut a = match construct(ctx, C) {
        Ok(a) => a,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let p0 = ah1_problem(AH1_BOUND_N);
    for off in 0..p0.n as usize {
        let mut p = p0;
        p.available[off] = false;
        p.configuration_epoch = 1 + off as u64;
        let mut f = forces(&mut rng, &p, 0.0, 0.5);
        // A demand that also asks for the lost effector's contribution.
        f[off] = 0.3 * AH1_BOUND_N;
        p.demand = {
            let mut all = p;
            all.available = p0.available;
            wrench_of(&all, &f)
        };
        let r = match solve(&mut a, &p) {
            Ok(r) => r,
            Err(e) => return CheckResult::fail(C, format!("effector {off} unavailable: {e}")),
        };
        if r.forces_n[off] != 0.0 {
            return CheckResult::fail(
                C,
                format!(
                    "effector {off} is unavailable but was given {} N",
                    r.forces_n[off]
                ),
            );
        }
        if let Some(why) = within_bounds(&p, &r) {
            return CheckResult::fail(C, format!("effector {off} unavailable: {why}"));
        }
        // The lateral thruster (index 3) is the only one acting on Y.
        if off == 3 && !r.dof_lost[1] {
            return CheckResult::fail(C, "with the lateral thruster (the only effector acting on Y) unavailable, Y is not reported lost");
        }
    }
    CheckResult::pass(C, format!("each of the {} AH-1 effectors in turn unavailable: it got exactly 0 N, the others stayed in bounds, and losing the lateral thruster reports Y lost", p0.n))
}

pub fn dof_selection(ctx: &Ctx) -> CheckResult {
    const C: &str = "allocation_dof_selection";
    let mut a = match construct(ctx, C) {
        Ok(a) => a,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let mut p0 = ah1_problem(AH1_BOUND_N);
    // Roll and pitch left to the vehicle's static stability, as (22) allows.
    p0.dof_selected = [true, true, true, false, false, true];
    p0.configuration_epoch = 7;
    let trials = ctx.sweep / 4 + 1;
    for k in 0..trials {
        let mut clean = p0;
        clean.demand = wrench_of(&clean, &forces(&mut rng, &clean, 0.0, 0.3));
        clean.demand[3] = 0.0;
        clean.demand[4] = 0.0;
        let mut noisy = clean;
        noisy.demand[3] = rng.range(-500.0, 500.0);
        noisy.demand[4] = rng.range(-500.0, 500.0);
        let (rc, rn) = match (solve(&mut a, &clean), solve(&mut a, &noisy)) {
            (Ok(c), Ok(n)) => (c, n),
            (Err(e), _) | (_, Err(e)) => return CheckResult::fail(C, format!("trial {k}: {e}")),
        };
        let t = tol(&clean.demand);
        if let Some(d) = mismatch(&rn.achieved, &clean.demand, &p0.dof_selected, t) {
            return CheckResult::fail(
                C,
                format!(
                    "trial {k}: selected DOF {} not reproduced: {} vs {}",
                    DOF[d], rn.achieved[d], clean.demand[d]
                ),
            );
        }
        if let Some(i) = (0..MAX_EFFECTORS)
            .find(|&i| (rc.forces_n[i] - rn.forces_n[i]).abs() > 1e-9 * AH1_BOUND_N)
        {
            return CheckResult::fail(C, format!("trial {k}: demands on the unselected DOFs K, M changed effector {i}'s force from {} N to {} N (they must be ignored, (22))", rc.forces_n[i], rn.forces_n[i]));
        }
    }
    CheckResult::pass(C, format!("{trials} demands with K, M deselected: selected DOFs reproduced, K and M demands ignored"))
}
