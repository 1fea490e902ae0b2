//! `seahelm.allocation.wls`: weighted least-squares control allocation with box constraints,
//! solved by Härkegård's active-set method (O. Härkegård, "Efficient active set algorithms
//! for solving constrained least squares problems in aircraft control allocation", IEEE CDC
//! 2002).
//!
//! # What it solves
//!
//! In force space, over the effectors that are available now (paper Sec. 4.5):
//!
//! ```text
//! minimise   (f − f_d)ᵀ W (f − f_d) + γ ‖Q E (T f − τ_d)‖²     subject to  f_lo ≤ f ≤ f_hi
//! ```
//!
//! - f: force of each available effector, N, along its direction f̄_i, so that T f is the
//!   wrench (18) in {b} (SNAME: x forward, y starboard, z down; [X, Y, Z] N, [K, M, N] N·m);
//! - T: the available columns t_i = [f̄_i; r_i × f̄_i] of (17);
//! - W = diag(`weights`): the input weight of (20), so that for γ → ∞ and a feasible demand
//!   the solution tends to the weighted pseudo-inverse (20). In Härkegård's notation
//!   W_u = W^½;
//! - Q E: `dof_priority` on the DOFs selected by E_DOF (22), 0 on the others. It replaces the
//!   0/1 selection by weights — the Q of (19). In Härkegård's notation W_v = Q E;
//! - f_d: the preferred force, parameter `preferred_force_n` (default 0);
//! - [f_lo, f_hi]: the force bounds h(u_min), h(u_max) the executive computes each tick from
//!   the effector models (16) at the current flow, intersected with the rate window
//!   [f_prev − ṙ·dt, f_prev + ṙ·dt] when `rate_limit_n_per_s` gives a rate ṙ for that
//!   effector. Control-surface effectiveness scheduled on speed (f = ½ρU²A·C_L·δ) is in those
//!   bounds already: this plugin uses whatever bounds the tick brings and needs no speed.
//!
//! Unlike the pseudo-inverse plus clamp of (20)–(21), a saturated effector's share is
//! redistributed to the others in proportion to the DOF priorities, and a rank-deficient T
//! (a lost actuator, a selected DOF with no effector left) needs no special case: W > 0
//! makes the problem strictly convex.
//!
//! # Per tick
//!
//! Warm-started from the previous tick's solution and working set (which bounds were
//! active); at most `max_iterations` least-squares sub-problems. The method is primal: every
//! iterate is feasible and the cost never increases, so when the limit is hit the current
//! iterate — the best feasible one — is returned. If anything came out non-finite, the
//! regularised weighted pseudo-inverse (the unconstrained minimiser) clamped to the bounds is
//! returned instead; if even that fails, zero clamped to the bounds. No heap allocation:
//! everything is in stack arrays of `MAX_EFFECTORS`.
//!
//! `reset` forgets the previous solution: the next solve starts cold and, having no previous
//! force, applies no rate window. A problem the executive should never send (non-finite
//! demand, bounds with min > max, weights ≤ 0, n > `MAX_EFFECTORS`) is an `InvalidInput`
//! error naming the field, so that the executive's fallback allocator takes over.

// Index loops mirror the matrix notation (H_ab, t_di) of the formulas in the docs.
#![allow(clippy::needless_range_loop)]

pub mod active_set;

use active_set::{Bound, BoxQp, Outcome, N};
use seahelm_plugin_api::*;

/// Settings of [`WlsAllocation`], as validated from its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WlsSettings {
    /// γ, dimensionless: weight of the wrench error against the effector effort.
    pub gamma: f64,
    /// Iteration limit of the active-set method per solve.
    pub max_iterations: u32,
    /// Rate limit of each effector, N/s, by effector index; `f64::INFINITY` for none.
    pub rate_limit_n_per_s: [f64; N],
    /// Control period used with the rate limits, s.
    pub dt_s: f64,
    /// Preferred force f_d of each effector, N, by effector index.
    pub preferred_force_n: [f64; N],
}

impl Default for WlsSettings {
    fn default() -> WlsSettings {
        WlsSettings {
            gamma: 1e6,
            max_iterations: 20,
            rate_limit_n_per_s: [f64::INFINITY; N],
            dt_s: 0.1,
            preferred_force_n: [0.0; N],
        }
    }
}

/// The WLS allocator and its warm-start state.
#[derive(Debug, Clone)]
pub struct WlsAllocation {
    settings: WlsSettings,
    /// Previous solution by effector index (0 for unavailable ones).
    prev_force: [f64; N],
    /// Previous working set by effector index.
    prev_ws: [Bound; N],
    /// False until the first solve, and after `reset`.
    have_prev: bool,
    last: Outcome,
}

impl WlsAllocation {
    pub fn with_settings(settings: WlsSettings) -> WlsAllocation {
        WlsAllocation {
            settings,
            prev_force: [0.0; N],
            prev_ws: [Bound::Free; N],
            have_prev: false,
            last: Outcome {
                iterations: 0,
                converged: true,
            },
        }
    }

    /// How the last solve ended (iterations used, converged or not).
    pub fn last_outcome(&self) -> Outcome {
        self.last
    }

    /// The force bounds of the available effectors this tick, by effector index: the
    /// problem's bounds intersected with the rate window around the previous force. An empty
    /// intersection (the bounds moved faster than the rate allows) collapses onto the nearest
    /// physical bound, because the physical bound is the harder limit.
    pub fn bounds(&self, problem: &AllocationProblem) -> ([f64; N], [f64; N]) {
        let mut lo = problem.force_min_n;
        let mut hi = problem.force_max_n;
        if self.have_prev {
            for i in 0..(problem.n as usize).min(N) {
                let step = self.settings.rate_limit_n_per_s[i] * self.settings.dt_s;
                if step.is_finite() {
                    let (fmin, fmax) = (problem.force_min_n[i], problem.force_max_n[i]);
                    lo[i] = (self.prev_force[i] - step).clamp(fmin, fmax);
                    hi[i] = (self.prev_force[i] + step).clamp(fmin, fmax);
                }
            }
        }
        (lo, hi)
    }
}

/// Checks what the executive promises about a problem; the error names the field.
fn validate(p: &AllocationProblem) -> Result<usize, PluginError> {
    let n = p.n as usize;
    if n > N {
        return Err(PluginError::invalid_input(format!(
            "allocation problem: n = {n} exceeds MAX_EFFECTORS = {N}"
        )));
    }
    if let Some(d) = (0..6).find(|&d| !p.demand[d].is_finite()) {
        return Err(PluginError::invalid_input(format!(
            "allocation problem: demand[{d}] = {} is not finite",
            p.demand[d]
        )));
    }
    if let Some(d) = (0..6).find(|&d| !(p.dof_priority[d] >= 0.0 && p.dof_priority[d].is_finite()))
    {
        return Err(PluginError::invalid_input(format!(
            "allocation problem: dof_priority[{d}] = {} must be finite and ≥ 0",
            p.dof_priority[d]
        )));
    }
    for i in (0..n).filter(|&i| p.available[i]) {
        let (lo, hi) = (p.force_min_n[i], p.force_max_n[i]);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(PluginError::invalid_input(format!(
                "allocation problem: effector {i} force bounds [{lo}, {hi}] N are not finite \
                 with min ≤ max"
            )));
        }
        if !(p.weights[i] > 0.0 && p.weights[i].is_finite()) {
            return Err(PluginError::invalid_input(format!(
                "allocation problem: weights[{i}] = {} must be finite and > 0",
                p.weights[i]
            )));
        }
        if p.tcm_columns[i].iter().any(|x| !x.is_finite()) {
            return Err(PluginError::invalid_input(format!(
                "allocation problem: TCM column {i} is not finite"
            )));
        }
    }
    Ok(n)
}

/// The packed problem over the available effectors: `index[j]` is the effector index of
/// packed variable j.
#[derive(Debug, Clone, Copy)]
pub struct Packed {
    pub qp: BoxQp,
    pub index: [usize; N],
}

/// Builds H = γ Bᵀ(QE)²B + W and c = γ Bᵀ(QE)² τ_d + W f_d over the available columns,
/// with bounds `lo`, `hi` (by effector index). See the crate docs for the symbols.
pub fn pack(
    problem: &AllocationProblem,
    gamma: f64,
    preferred: &[f64; N],
    lo: &[f64; N],
    hi: &[f64; N],
) -> Packed {
    let n = (problem.n as usize).min(N);
    let mut qp = BoxQp::EMPTY;
    let mut index = [0usize; N];
    let mut k = 0;
    for i in (0..n).filter(|&i| problem.available[i]) {
        index[k] = i;
        k += 1;
    }
    qp.n = k;
    let mut wv2 = [0.0; 6];
    for d in 0..6 {
        if problem.dof_selected[d] {
            wv2[d] = gamma * problem.dof_priority[d] * problem.dof_priority[d];
        }
    }
    for a in 0..k {
        let ta = &problem.tcm_columns[index[a]];
        for b in 0..=a {
            let tb = &problem.tcm_columns[index[b]];
            let mut s = 0.0;
            for d in 0..6 {
                s += wv2[d] * ta[d] * tb[d];
            }
            qp.h[a][b] = s;
            qp.h[b][a] = s;
        }
        let w = problem.weights[index[a]];
        qp.h[a][a] += w;
        let mut s = 0.0;
        for d in 0..6 {
            s += wv2[d] * ta[d] * problem.demand[d];
        }
        qp.c[a] = s + w * preferred[index[a]];
        qp.lo[a] = lo[index[a]];
        qp.hi[a] = hi[index[a]];
    }
    Packed { qp, index }
}

/// Selected DOFs on which no available effector acts (their row of E·T is zero, relative to
/// the largest entry of T).
pub fn lost_dofs(problem: &AllocationProblem) -> [bool; 6] {
    let n = (problem.n as usize).min(N);
    let avail = || (0..n).filter(|&i| problem.available[i]);
    let biggest = avail()
        .flat_map(|i| problem.tcm_columns[i])
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let tiny = 1e-9 * biggest.max(1.0);
    let mut lost = [false; 6];
    for (d, l) in lost.iter_mut().enumerate() {
        *l = problem.dof_selected[d] && avail().all(|i| problem.tcm_columns[i][d].abs() <= tiny);
    }
    lost
}

impl Plugin for WlsAllocation {
    const ID: &'static str = "seahelm.allocation.wls";
    const ROLE: PluginRole = PluginRole::Allocation;
    const VERSION: &'static str = "0.1.0";
    const DESCRIPTION: &'static str =
        "Weighted least-squares allocation with force and rate bounds, active-set (Härkegård)";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::number(
            "gamma",
            "1",
            1e6,
            1e-6,
            1e12,
            "γ: weight of the priority-weighted wrench error against effector effort",
        ),
        ParamSpec {
            name: "max_iterations",
            unit: "1",
            description: "iteration limit of the active-set method per solve",
            ty: ParamType::Integer {
                default: 20,
                min: 1,
                max: 1000,
            },
        },
        ParamSpec {
            name: "rate_limit_n_per_s",
            unit: "N/s",
            description: "rate limit of each effector by index, folded into the force bounds; \
                          effectors past the end of the list are not rate limited",
            ty: ParamType::Numbers {
                default: 0.0,
                default_len: 0,
                min_len: 0,
                max_len: MAX_EFFECTORS,
                min: 1e-6,
                max: 1e12,
            },
        },
        ParamSpec::number(
            "dt_s",
            "s",
            0.1,
            1e-4,
            10.0,
            "control period over which the rate limits apply",
        ),
        ParamSpec {
            name: "preferred_force_n",
            unit: "N",
            description: "preferred force f_d of each effector by index (0 past the end)",
            ty: ParamType::Numbers {
                default: 0.0,
                default_len: 0,
                min_len: 0,
                max_len: MAX_EFFECTORS,
                min: -1e9,
                max: 1e9,
            },
        },
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        let mut s = WlsSettings {
            gamma: params.f64("gamma")?,
            // Range-checked to [1, 1000] by the spec above.
            max_iterations: params.i64("max_iterations")?.clamp(1, 1000) as u32,
            dt_s: params.f64("dt_s")?,
            ..WlsSettings::default()
        };
        for (i, r) in params
            .numbers("rate_limit_n_per_s")?
            .into_iter()
            .enumerate()
        {
            s.rate_limit_n_per_s[i] = r;
        }
        for (i, f) in params.numbers("preferred_force_n")?.into_iter().enumerate() {
            s.preferred_force_n[i] = f;
        }
        Ok(WlsAllocation::with_settings(s))
    }
}

impl Allocator for WlsAllocation {
    fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> Result<(), PluginError> {
        let n = validate(problem)?;
        let (lo, hi) = self.bounds(problem);
        let packed = pack(
            problem,
            self.settings.gamma,
            &self.settings.preferred_force_n,
            &lo,
            &hi,
        );
        let qp = &packed.qp;
        let mut u = [0.0; N];
        let mut ws = [Bound::Free; N];
        for j in 0..qp.n {
            let i = packed.index[j];
            if self.have_prev {
                u[j] = self.prev_force[i];
                ws[j] = self.prev_ws[i];
            } else {
                u[j] = self.settings.preferred_force_n[i];
            }
        }
        qp.prepare(&mut u, &mut ws);
        self.last = qp.solve(&mut u, &mut ws, self.settings.max_iterations);
        if u[..qp.n].iter().any(|x| !x.is_finite()) {
            qp.clamped_unconstrained(&mut u);
            ws = [Bound::Free; N];
            self.last.converged = false;
        }

        *out = AllocationResult::ZERO;
        self.prev_force = [0.0; N];
        self.prev_ws = [Bound::Free; N];
        for j in 0..qp.n {
            let i = packed.index[j];
            out.forces_n[i] = u[j];
            self.prev_force[i] = u[j];
            self.prev_ws[i] = ws[j];
        }
        self.have_prev = true;
        for i in 0..n {
            for d in 0..6 {
                out.achieved[d] += problem.tcm_columns[i][d] * out.forces_n[i];
            }
        }
        out.dof_lost = lost_dofs(problem);
        out.saturated = qp.binding(&u, &ws);
        Ok(())
    }

    fn reset(&mut self) {
        self.have_prev = false;
        self.prev_force = [0.0; N];
        self.prev_ws = [Bound::Free; N];
    }
}

export_plugins! {
    allocation: WlsAllocation,
}
