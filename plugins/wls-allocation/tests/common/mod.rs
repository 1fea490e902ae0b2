//! Shared test material: the two vehicle geometries, seeded random problems, and two
//! references computed independently of the plugin: the paper's pseudo-inverse plus clamp
//! (20)–(21), and the WLS problem handed to an interior-point QP solver (Clarabel).
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use seahelm_plugin_api::{AllocationProblem, MAX_EFFECTORS};

/// TCM column t_i = [f̄_i; r_i × f̄_i] of (17), body frame {b}.
pub fn column(r: [f64; 3], f: [f64; 3]) -> [f64; 6] {
    [
        f[0],
        f[1],
        f[2],
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0],
    ]
}

fn problem(cols: &[[f64; 6]], lo: &[f64], hi: &[f64], dofs: [bool; 6]) -> AllocationProblem {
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

/// Autosub5: two propellers at [−2.75, ±0.25, 0] pushing forward, four X planes at
/// x = −2.6 m on a 0.6 m radius at a = −45°, 45°, 135°, 225° with f̄ = [0, −sin a, cos a];
/// E_DOF = {X, M, N} (23). Propellers −20…120 N, planes ±30 N (lift at cruise speed).
pub fn autosub5() -> AllocationProblem {
    let mut cols = vec![
        column([-2.75, -0.25, 0.0], [1.0, 0.0, 0.0]),
        column([-2.75, 0.25, 0.0], [1.0, 0.0, 0.0]),
    ];
    for a_deg in [-45.0_f64, 45.0, 135.0, 225.0] {
        let a = a_deg.to_radians();
        cols.push(column(
            [-2.6, 0.6 * a.cos(), 0.6 * a.sin()],
            [0.0, -a.sin(), a.cos()],
        ));
    }
    let lo = [-20.0, -20.0, -30.0, -30.0, -30.0, -30.0];
    let hi = [120.0, 120.0, 30.0, 30.0, 30.0, 30.0];
    problem(&cols, &lo, &hi, [true, false, false, false, true, true])
}

/// AH-1: three vertical thrusters (f̄ = [0, 0, 1]) at [0.6, 0, 0], [−0.5, ∓0.3, 0], one
/// lateral (f̄ = [0, 1, 0]) at [0.7, 0, 0], two forward (f̄ = [1, 0, 0]) at [−0.6, ∓0.3, 0];
/// all six DOFs selected. Every thruster ±40 N.
pub fn ah1() -> AllocationProblem {
    let cols = [
        column([0.6, 0.0, 0.0], [0.0, 0.0, 1.0]),
        column([-0.5, -0.3, 0.0], [0.0, 0.0, 1.0]),
        column([-0.5, 0.3, 0.0], [0.0, 0.0, 1.0]),
        column([0.7, 0.0, 0.0], [0.0, 1.0, 0.0]),
        column([-0.6, -0.3, 0.0], [1.0, 0.0, 0.0]),
        column([-0.6, 0.3, 0.0], [1.0, 0.0, 0.0]),
    ];
    problem(&cols, &[-40.0; 6], &[40.0; 6], [true; 6])
}

/// xorshift64*: a seeded generator, so every random test is reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A random problem with `n` effectors: columns in [−1, 1]⁶, bounds around 0 of 5–50 N
/// each side, weights 0.5–2, priorities 0.2–5, a random DOF selection (at least one), one
/// effector in four unavailable, and a demand that saturates some of the time.
pub fn random_problem(rng: &mut Rng, n: usize) -> AllocationProblem {
    let mut p = AllocationProblem::EMPTY;
    p.n = n as u32;
    for i in 0..n {
        for d in 0..6 {
            p.tcm_columns[i][d] = rng.uniform(-1.0, 1.0);
        }
        p.available[i] = rng.next_f64() > 0.25;
        p.force_min_n[i] = -rng.uniform(5.0, 50.0);
        p.force_max_n[i] = rng.uniform(5.0, 50.0);
        p.weights[i] = rng.uniform(0.5, 2.0);
    }
    for d in 0..6 {
        p.dof_selected[d] = rng.next_f64() > 0.3;
        p.dof_priority[d] = rng.uniform(0.2, 5.0);
        p.demand[d] = rng.uniform(-80.0, 80.0);
    }
    if !p.dof_selected.iter().any(|&s| s) {
        p.dof_selected[0] = true;
    }
    p
}

fn available(p: &AllocationProblem) -> Vec<usize> {
    (0..p.n as usize).filter(|&i| p.available[i]).collect()
}

/// B = E_DOF T over the available columns (rows: selected DOFs), and v = E_DOF τ_d (22).
fn reduced(p: &AllocationProblem) -> (DMatrix<f64>, DVector<f64>, Vec<usize>, Vec<usize>) {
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
/// a Moore–Penrose pseudo-inverse so that rank-deficient cases stay defined.
pub fn pinv_clamp(p: &AllocationProblem) -> [f64; MAX_EFFECTORS] {
    let (b, v, _, cols) = reduced(p);
    let winv = DMatrix::from_diagonal(&DVector::from_fn(cols.len(), |c, _| {
        1.0 / p.weights[cols[c]]
    }));
    let m = &b * &winv * b.transpose();
    let m_inv = m.pseudo_inverse(1e-12).expect("SVD of a small matrix");
    let f = &winv * b.transpose() * m_inv * v;
    let mut out = [0.0; MAX_EFFECTORS];
    for (c, &i) in cols.iter().enumerate() {
        out[i] = f[c].clamp(p.force_min_n[i], p.force_max_n[i]);
    }
    out
}

/// ‖Q E (T f − τ_d)‖: the priority-weighted wrench error.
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
