//! The allocation-under-saturation experiment: two vehicle geometries, seeded saturating
//! demands, and the paper's pseudo-inverse plus clamp (20)–(21) computed independently of any
//! plugin. The WLS plugin's reference tests (plugins/wls-allocation/tests/reference.rs) and
//! the comparison in docs/GNC.md (tools/gnc-compare) both run [`saturation_trial`], so the
//! figures in the doc are the ones the test checks.
//!
//! Forces are along each effector's direction f̄_i, N; wrenches are in {b} (SNAME: x forward,
//! y starboard, z down) as [X, Y, Z] N and [K, M, N] N·m.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};
use seahelm_plugin_api::{AllocationProblem, AllocationResult, MAX_EFFECTORS};
use std::path::{Path, PathBuf};

/// An allocation problem over `cols` (all available, unit weights and priorities), force
/// bounds `lo`..`hi` by effector, N, and the DOF selection `dofs`.
pub fn problem(cols: &[[f64; 6]], lo: &[f64], hi: &[f64], dofs: [bool; 6]) -> AllocationProblem {
    let mut p = AllocationProblem::EMPTY;
    p.n = cols.len() as u32;
    for (i, c) in cols.iter().enumerate() {
        p.tcm_columns[i] = *c;
        p.available[i] = true;
        p.force_min_n[i] = lo[i];
        p.force_max_n[i] = hi[i];
    }
    p.dof_selected = dofs;
    p
}

/// The vehicle file `vehicles/<name>.yaml` of the workspace, the one source of a vehicle's
/// geometry: a test loads it (through `seahelm_vehicle::Vehicle::load`) and hands its TCM
/// columns to [`autosub5`], [`ah1`] or [`geometry`].
pub fn vehicle_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../vehicles/{name}.yaml"))
}

/// Autosub5 (`vehicles/autosub5.yaml`, its six TCM columns in file order: port and starboard
/// propellers, then the four X planes); E_DOF = {X, M, N} (23). Propellers −20…120 N, planes
/// ±30 N (lift at cruise speed). The bounds are the experiment's, not the file's.
pub fn autosub5(tcm_columns: &[[f64; 6]]) -> AllocationProblem {
    let lo = [-20.0, -20.0, -30.0, -30.0, -30.0, -30.0];
    let hi = [120.0, 120.0, 30.0, 30.0, 30.0, 30.0];
    problem(
        &tcm_columns[..6],
        &lo,
        &hi,
        [true, false, false, false, true, true],
    )
}

/// AH-1 (`vehicles/ah1.yaml`, its six TCM columns in file order: three vertical thrusters,
/// one lateral, two forward); all six DOFs selected. Every thruster ±40 N.
pub fn ah1(tcm_columns: &[[f64; 6]]) -> AllocationProblem {
    problem(&tcm_columns[..6], &[-40.0; 6], &[40.0; 6], [true; 6])
}

/// A geometry of the saturation experiment by name (`ah1`, `autosub5`), built on the TCM
/// columns of its vehicle file, with its demand amplitude; `None` for another name.
pub fn geometry(name: &str, tcm_columns: &[[f64; 6]]) -> Option<(AllocationProblem, [f64; 6])> {
    match name {
        "ah1" => Some((ah1(tcm_columns), AH1_AMPLITUDE)),
        "autosub5" => Some((autosub5(tcm_columns), AS5_AMPLITUDE)),
        _ => None,
    }
}

/// Names accepted by [`geometry`].
pub const GEOMETRIES: &[&str] = &["ah1", "autosub5"];

/// The workspace's one seeded generator, so every random test is reproducible.
pub use seahelm_common::rng::Rng;

/// Indices of the available effectors.
pub fn available(p: &AllocationProblem) -> Vec<usize> {
    (0..p.n as usize).filter(|&i| p.available[i]).collect()
}

/// B = E_DOF T over the available columns (rows: selected DOFs), and v = E_DOF τ_d (22);
/// also the selected DOF indices and the available effector indices.
pub fn reduced(p: &AllocationProblem) -> (DMatrix<f64>, DVector<f64>, Vec<usize>, Vec<usize>) {
    let cols = available(p);
    let rows: Vec<usize> = (0..6).filter(|&d| p.dof_selected[d]).collect();
    let b = DMatrix::from_fn(rows.len(), cols.len(), |r, c| {
        p.tcm_columns[cols[c]][rows[r]]
    });
    let v = DVector::from_fn(rows.len(), |r, _| p.demand[rows[r]]);
    (b, v, rows, cols)
}

/// The paper's default, in force space: f∞ = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹v (20), then clamped to the
/// bounds (21) (with a monotone h, clamping forces equals clamping commands). The inverse is
/// a Moore–Penrose pseudo-inverse so that rank-deficient cases stay defined; all zero if
/// its SVD does not converge (it does for every problem of at most 8 × 6).
pub fn pinv_clamp(p: &AllocationProblem) -> [f64; MAX_EFFECTORS] {
    let (b, v, _, cols) = reduced(p);
    let winv = DMatrix::from_diagonal(&DVector::from_fn(cols.len(), |c, _| {
        1.0 / p.weights[cols[c]]
    }));
    let m = &b * &winv * b.transpose();
    let mut out = [0.0; MAX_EFFECTORS];
    let Ok(m_inv) = m.pseudo_inverse(1e-12) else {
        return out;
    };
    let f = &winv * b.transpose() * m_inv * v;
    for (c, &i) in cols.iter().enumerate() {
        out[i] = f[c].clamp(p.force_min_n[i], p.force_max_n[i]);
    }
    out
}

/// ‖Q E (T f − τ_d)‖: the priority-weighted wrench error (Q = `dof_priority`, E = E_DOF).
/// Mixed units: N on force rows, N·m on moment rows, each times its priority.
pub fn weighted_error(p: &AllocationProblem, f: &[f64; MAX_EFFECTORS]) -> f64 {
    let mut s = 0.0;
    for d in (0..6).filter(|&d| p.dof_selected[d]) {
        let mut a = 0.0;
        for i in available(p) {
            a += p.tcm_columns[i][d] * f[i];
        }
        s += (p.dof_priority[d] * (a - p.demand[d])).powi(2);
    }
    s.sqrt()
}

/// fᵀ W f.
pub fn effort(p: &AllocationProblem, f: &[f64; MAX_EFFECTORS]) -> f64 {
    available(p)
        .iter()
        .map(|&i| p.weights[i] * f[i] * f[i])
        .sum()
}

/// Demands uniform in ±`amplitude` per DOF: chosen at about twice what the effectors can
/// give in each DOF, so that most are infeasible in several DOFs at once.
pub fn saturating_demands(amplitude: [f64; 6], count: usize, rng: &mut Rng) -> Vec<[f64; 6]> {
    (0..count)
        .map(|_| amplitude.map(|a| rng.range(-a, a)))
        .collect()
}

/// AH-1 capacities (±40 N each): X 80 N, Y 40 N, Z 120 N, K 24 N·m, M 64 N·m, N 52 N·m.
pub const AH1_AMPLITUDE: [f64; 6] = [160.0, 80.0, 240.0, 50.0, 130.0, 100.0];
/// Autosub5 capacities: X −40…240 N; M and N from the planes, 4 × 30 N × 2.6 m × cos 45°
/// ≈ 220 N·m each, shared.
pub const AS5_AMPLITUDE: [f64; 6] = [400.0, 0.0, 0.0, 0.0, 400.0, 400.0];
/// DOF priorities Q of the experiment: forces matter less than moments (attitude first).
pub const SATURATION_PRIORITY: [f64; 6] = [1.0, 1.0, 1.0, 3.0, 3.0, 3.0];
/// γ of the experiment.
pub const SATURATION_GAMMA: f64 = 1e6;
/// Demands per geometry.
pub const SATURATION_DEMANDS: usize = 200;

/// What [`saturation_trial`] found on one geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturationStats {
    /// Demands tried.
    pub demands: usize,
    /// Demands the solver under test flagged saturated (a bound active).
    pub saturated: usize,
    /// Saturated demands where its error is below 0.99 × pinv+clamp's.
    pub strictly_better: usize,
    /// Mean ‖Q E (T f − τ_d)‖ over the saturated demands: the solver under test.
    pub mean_error: f64,
    /// The same mean for the pseudo-inverse plus clamp (20)–(21), [`pinv_clamp`].
    pub mean_error_pinv_clamp: f64,
    /// Largest e² − (e_pc² + f_pcᵀ W f_pc / γ) over all demands. A WLS minimiser of
    /// fᵀWf + γe² is never worse than the feasible pinv+clamp point, so this is ≤ 0 up to
    /// rounding for WLS.
    pub worst_excess: f64,
}

/// Solves `count` saturating demands on `base` (with [`SATURATION_PRIORITY`]) by `solve` and
/// by [`pinv_clamp`], and compares the priority-weighted errors. `solve` returns `None` when
/// it fails; such a demand counts as tried but is left out of every figure.
pub fn saturation_trial(
    base: &AllocationProblem,
    amplitude: [f64; 6],
    count: usize,
    gamma: f64,
    rng: &mut Rng,
    solve: &mut dyn FnMut(&AllocationProblem) -> Option<AllocationResult>,
) -> SaturationStats {
    let mut base = *base;
    base.dof_priority = SATURATION_PRIORITY;
    let mut s = SaturationStats {
        demands: 0,
        saturated: 0,
        strictly_better: 0,
        mean_error: 0.0,
        mean_error_pinv_clamp: 0.0,
        worst_excess: f64::NEG_INFINITY,
    };
    let (mut sum, mut sum_pc) = (0.0, 0.0);
    for demand in saturating_demands(amplitude, count, rng) {
        s.demands += 1;
        let mut p = base;
        p.demand = demand;
        let Some(out) = solve(&p) else { continue };
        let pc = pinv_clamp(&p);
        let (e, e_pc) = (weighted_error(&p, &out.forces_n), weighted_error(&p, &pc));
        s.worst_excess = s
            .worst_excess
            .max(e * e - (e_pc * e_pc + effort(&p, &pc) / gamma));
        if out.saturated {
            s.saturated += 1;
            if e < 0.99 * e_pc {
                s.strictly_better += 1;
            }
            sum += e;
            sum_pc += e_pc;
        }
    }
    if s.saturated > 0 {
        s.mean_error = sum / s.saturated as f64;
        s.mean_error_pinv_clamp = sum_pc / s.saturated as f64;
    }
    s
}
