//! Shared test material: seeded random problems and the WLS problem handed to an
//! interior-point QP solver (Clarabel), computed independently of the plugin. The seeded
//! generator and the paper's pseudo-inverse plus clamp (20)–(21) are the saturation
//! experiment's, in `seahelm_testkit::allocation` (docs/GNC.md reports it); its two vehicles
//! are the vehicle files, loaded here.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]
#![allow(dead_code)]

use nalgebra::DMatrix;
use seahelm_plugin_api::{AllocationProblem, MAX_EFFECTORS};
pub use seahelm_testkit::allocation::*;
use seahelm_vehicle::Vehicle;

/// The TCM columns of `vehicles/<name>.yaml`, in file order.
pub fn vehicle_tcm(name: &str) -> Vec<[f64; 6]> {
    let v = Vehicle::load(vehicle_file(name)).unwrap_or_else(|e| panic!("{e}"));
    v.tcm_columns()[..v.effectors.len()].to_vec()
}

/// The saturation experiment's AH-1 problem on `vehicles/ah1.yaml`.
pub fn ah1() -> AllocationProblem {
    seahelm_testkit::allocation::ah1(&vehicle_tcm("ah1"))
}

/// The saturation experiment's Autosub5 problem on `vehicles/autosub5.yaml`.
pub fn autosub5() -> AllocationProblem {
    seahelm_testkit::allocation::autosub5(&vehicle_tcm("autosub5"))
}

/// A random problem with `n` effectors: columns in [−1, 1]⁶, bounds around 0 of 5–50 N
/// each side, weights 0.5–2, priorities 0.2–5, a random DOF selection (at least one), one
/// effector in four unavailable, and a demand that saturates some of the time.
pub fn random_problem(rng: &mut Rng, n: usize) -> AllocationProblem {
    let mut p = AllocationProblem::EMPTY;
    p.n = n as u32;
    for i in 0..n {
        for d in 0..6 {
            p.tcm_columns[i][d] = rng.range(-1.0, 1.0);
        }
        p.available[i] = rng.uniform() > 0.25;
        p.force_min_n[i] = -rng.range(5.0, 50.0);
        p.force_max_n[i] = rng.range(5.0, 50.0);
        p.weights[i] = rng.range(0.5, 2.0);
    }
    for d in 0..6 {
        p.dof_selected[d] = rng.uniform() > 0.3;
        p.dof_priority[d] = rng.range(0.2, 5.0);
        p.demand[d] = rng.range(-80.0, 80.0);
    }
    if !p.dof_selected.iter().any(|&s| s) {
        p.dof_selected[0] = true;
    }
    p
}

/// The WLS problem solved by Clarabel, formulated differently from the plugin on purpose:
/// variables x = [f; e] with e = Q E (T f − τ_d) as an equality constraint, cost
/// fᵀWf/γ + eᵀe (the plugin's cost divided by γ), and the box as two inequality blocks.
pub fn qp_reference(p: &AllocationProblem, gamma: f64) -> [f64; MAX_EFFECTORS] {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
    };
    let (b, v, rows, cols) = reduced(p);
    let (k, m) = (cols.len(), rows.len());
    let nx = k + m;
    // P = 2·diag(W/γ, I), upper triangle only.
    let mut pd = DMatrix::<f64>::zeros(nx, nx);
    for c in 0..k {
        pd[(c, c)] = 2.0 * p.weights[cols[c]] / gamma;
    }
    for r in 0..m {
        pd[(k + r, k + r)] = 2.0;
    }
    // Rows: m equalities e − Q B f = −Q v; k rows f ≤ hi; k rows −f ≤ −lo.
    let mut a = DMatrix::<f64>::zeros(m + 2 * k, nx);
    let mut rhs = vec![0.0; m + 2 * k];
    for r in 0..m {
        let q = p.dof_priority[rows[r]];
        for c in 0..k {
            a[(r, c)] = -q * b[(r, c)];
        }
        a[(r, k + r)] = 1.0;
        rhs[r] = -q * v[r];
    }
    for c in 0..k {
        a[(m + c, c)] = 1.0;
        rhs[m + c] = p.force_max_n[cols[c]];
        a[(m + k + c, c)] = -1.0;
        rhs[m + k + c] = -p.force_min_n[cols[c]];
    }
    let to_csc = |d: &DMatrix<f64>| {
        let rows: Vec<Vec<f64>> = (0..d.nrows())
            .map(|r| (0..d.ncols()).map(|c| d[(r, c)]).collect())
            .collect();
        CscMatrix::from(&rows)
    };
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(1e-14)
        .tol_gap_rel(1e-14)
        .tol_feas(1e-14)
        .tol_ktratio(1e-12)
        .build()
        .expect("valid Clarabel settings");
    let cones = [ZeroConeT(m), NonnegativeConeT(2 * k)];
    let q = vec![0.0; nx];
    let mut solver = DefaultSolver::new(&to_csc(&pd), &q, &to_csc(&a), &rhs, &cones, settings)
        .expect("well-formed QP");
    solver.solve();
    assert!(
        matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ),
        "Clarabel: {:?}",
        solver.solution.status
    );
    let mut out = [0.0; MAX_EFFECTORS];
    for (c, &i) in cols.iter().enumerate() {
        out[i] = solver.solution.x[c];
    }
    out
}
