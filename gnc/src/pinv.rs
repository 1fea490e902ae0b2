//! Weighted pseudo-inverse of the TCM, paper (20), defined also where T·W⁻¹·Tᵀ is singular.

use crate::tcm::Tcm;
use crate::MAX_EFFECTORS;
use nalgebra::{SMatrix, SVD};

/// The allocation matrix P, f = P·τ, [`MAX_EFFECTORS`]×6.
pub type AllocationMatrix = SMatrix<f64, MAX_EFFECTORS, 6>;

/// Singular values below this fraction of the largest are treated as zero.
pub const RELATIVE_SINGULAR_TOLERANCE: f64 = 1e-9;

/// Iteration cap of the SVD (a 6×16 matrix converges in a few dozen).
pub const SVD_MAX_ITERATIONS: usize = 10_000;

/// P with its numerical rank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedPinv {
    pub matrix: AllocationMatrix,
    /// Rank of the reduced, available, weighted TCM: the number of independent wrench
    /// directions the vehicle can still produce.
    pub rank: usize,
}

/// The weighted pseudo-inverse of (20) on the reduced system (22):
///
/// ```text
/// f = W⁻¹·Tᵀ·(T·W⁻¹·Tᵀ)⁻¹·τ          (20), T = E_DOF·T_available, W = diag(w) > 0
/// ```
///
/// computed as f = W^{-½}·(T·W^{-½})⁺·τ with the Moore–Penrose inverse from an SVD. Where
/// T·W⁻¹·Tᵀ is invertible this *is* (20): it minimises fᵀ·W·f subject to T·f = τ. Where it is
/// singular (a selected DOF with no effector left, an actuator lost) (20) is undefined, and
/// this gives instead the least-squares wrench with the least weighted effort — the
/// reachable part of τ is produced exactly, the rest is dropped, and nothing is NaN.
///
/// `t` holds the columns of every effector; `available[i]` false leaves column i out (its row
/// of P is zero, so it receives no force); `selected[j]` false leaves DOF j out of (22) (its
/// column of P is zero, so the demand on it is ignored). A weight that is not finite and
/// positive is treated as an unavailable effector.
///
/// `None` when the (weighted, masked) TCM has a non-finite entry, or the SVD does not converge
/// within [`SVD_MAX_ITERATIONS`] — never a panic or an endless loop.
pub fn weighted_pseudo_inverse(
    t: &Tcm,
    available: &[bool; MAX_EFFECTORS],
    selected: &[bool; 6],
    weights: &[f64; MAX_EFFECTORS],
) -> Option<WeightedPinv> {
    // A = E·T·W^{-½}, with unavailable columns and unselected rows zero.
    let mut inv_sqrt_w = [0.0; MAX_EFFECTORS];
    let mut a = Tcm::zeros();
    for i in 0..MAX_EFFECTORS {
        let w = weights[i];
        if available[i] && w.is_finite() && w > 0.0 {
            inv_sqrt_w[i] = 1.0 / w.sqrt();
            for j in 0..6 {
                if selected[j] {
                    a[(j, i)] = t[(j, i)] * inv_sqrt_w[i];
                }
            }
        }
    }
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let svd = SVD::try_new(a, true, true, f64::EPSILON, SVD_MAX_ITERATIONS)?;
    let smax = svd.singular_values.max();
    let tol = smax * RELATIVE_SINGULAR_TOLERANCE;
    let rank = svd.singular_values.iter().filter(|s| **s > tol).count();
    let mut p = AllocationMatrix::zeros();
    if let (Some(u), Some(v_t)) = (svd.u, svd.v_t) {
        // A⁺ = V·Σ⁺·Uᵀ, keeping only singular values above the tolerance.
        for (k, s) in svd.singular_values.iter().enumerate() {
            if *s > tol && smax > 0.0 {
                p += v_t.row(k).transpose() * (u.column(k).transpose() / *s);
            }
        }
    }
    // P = W^{-½}·A⁺, then exact zeros where the masks say so (SVD noise must not leak a
    // femto-newton into an unavailable effector).
    for i in 0..MAX_EFFECTORS {
        for j in 0..6 {
            p[(i, j)] = if inv_sqrt_w[i] > 0.0 && selected[j] {
                p[(i, j)] * inv_sqrt_w[i]
            } else {
                0.0
            };
        }
    }
    Some(WeightedPinv { matrix: p, rank })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dof::{reduce, ALL_DOFS, SURGE_PITCH_YAW};
    use crate::tcm::{tcm_columns, tcm_matrix, vehicles::*, wrench};
    use approx::assert_relative_eq;
    use nalgebra::{DMatrix, Vector6};
    use proptest::prelude::*;

    fn forces(p: &WeightedPinv, tau: [f64; 6]) -> [f64; MAX_EFFECTORS] {
        let f = p.matrix * Vector6::from(tau);
        let mut out = [0.0; MAX_EFFECTORS];
        out.copy_from_slice(f.as_slice());
        out
    }

    fn wpi(
        t: &Tcm,
        available: &[bool; MAX_EFFECTORS],
        selected: &[bool; 6],
        weights: &[f64; MAX_EFFECTORS],
    ) -> WeightedPinv {
        weighted_pseudo_inverse(t, available, selected, weights).unwrap()
    }

    fn weights(w: &[f64]) -> [f64; MAX_EFFECTORS] {
        let mut out = [1.0; MAX_EFFECTORS];
        out[..w.len()].copy_from_slice(w);
        out
    }

    #[test]
    fn eq20_weights_share_a_redundant_dof() {
        // Two thrusters on X only, T = [1, 1], W = diag(1, 3), τ_X = 100 N:
        // W⁻¹Tᵀ = [1, 1/3], T·W⁻¹·Tᵀ = 4/3 → f = [1, 1/3]·100·3/4 = [75, 25] N.
        let mut t = Tcm::zeros();
        t[(0, 0)] = 1.0;
        t[(0, 1)] = 1.0;
        let p = wpi(
            &t,
            &[true; MAX_EFFECTORS],
            &[true, false, false, false, false, false],
            &weights(&[1.0, 3.0]),
        );
        let f = forces(&p, [100.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_relative_eq!(f[0], 75.0, epsilon = 1e-9);
        assert_relative_eq!(f[1], 25.0, epsilon = 1e-9);
        assert_eq!(p.rank, 1);
    }

    #[test]
    fn eq19_minimum_weighted_effort_among_exact_solutions() {
        // (19) with J(f) = fᵀWf: for the feasible demand above, every exact solution is
        // f = [75 + δ, 25 − δ]; the cost 1·(75 + δ)² + 3·(25 − δ)² = 5625 + 150δ + δ² + 1875
        // − 150δ + 3δ² = 7500 + 4δ² is least at δ = 0, the pseudo-inverse solution: δ = ±1
        // costs 7504.
        let cost = |f0: f64, f1: f64| f0 * f0 + 3.0 * f1 * f1;
        assert_eq!(cost(75.0, 25.0), 7500.0);
        assert_eq!(cost(76.0, 24.0), 7504.0);
        assert_eq!(cost(74.0, 26.0), 7504.0);
        let mut t = Tcm::zeros();
        t[(0, 0)] = 1.0;
        t[(0, 1)] = 1.0;
        let p = wpi(
            &t,
            &[true; MAX_EFFECTORS],
            &[true; 6],
            &weights(&[1.0, 3.0]),
        );
        let f = forces(&p, [100.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_relative_eq!(cost(f[0], f[1]), 7500.0, epsilon = 1e-6);
    }

    #[test]
    fn eq19_least_allocation_error_when_unreachable() {
        // (19)'s first term ‖z‖, z = τ − T·f: on ALR with all six DOFs selected, Y and N are
        // both driven by the rudder alone (Y = f_r, N = −1.7·f_r). τ_Y = 1, τ_N = 1.7 cannot
        // both be met; least squares gives f_r = (1·1 + (−1.7)·1.7)/(1 + 2.89) = −1.89/3.89
        // = −0.4858612 N, and Tᵀz = 0 (the normal equations) holds.
        let t = tcm_matrix(&tcm_columns(&ALR).unwrap(), &[true; MAX_EFFECTORS], 3);
        let p = wpi(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &[1.0; 16]);
        let tau = [0.0, 1.0, 0.0, 0.0, 0.0, 1.7];
        let f = forces(&p, tau);
        assert_relative_eq!(f[1], -1.89 / 3.89, epsilon = 1e-9);
        let got = wrench(&t, &f);
        let z = Vector6::from(tau) - Vector6::from(got);
        let normal = t.transpose() * z;
        assert!(normal.amax() < 1e-9, "Tᵀz = {normal}");
    }

    #[test]
    fn eq20_alr_reduced_square_system() {
        // T_red = [[1, 0, 0], [0, 0, 1.7], [0, −1.7, 0]] (X, M, N rows), τ = [X 50, M 17, N −3.4]:
        // propeller 50 N; sternplane 17/1.7 = 10 N; rudder −3.4/−1.7 = 2 N.
        let t = tcm_matrix(&tcm_columns(&ALR).unwrap(), &[true; MAX_EFFECTORS], 3);
        let p = wpi(&t, &[true; MAX_EFFECTORS], &SURGE_PITCH_YAW, &[1.0; 16]);
        let f = forces(&p, [50.0, 123.0, -45.0, 6.0, 17.0, -3.4]);
        assert_relative_eq!(f[0], 50.0, epsilon = 1e-9);
        assert_relative_eq!(f[1], 2.0, epsilon = 1e-9);
        assert_relative_eq!(f[2], 10.0, epsilon = 1e-9);
        assert!(f[3..].iter().all(|x| *x == 0.0));
        // The unselected Y and Z come out as side effects: Y = f_rudder, Z = f_stern.
        let tau = wrench(&t, &f);
        assert_relative_eq!(tau[1], 2.0, epsilon = 1e-9);
        assert_relative_eq!(tau[2], 10.0, epsilon = 1e-9);
    }

    #[test]
    fn eq20_autosub5_minimum_norm_on_worked_numbers() {
        // Rows X, M, N of the Autosub5 TCM (b = 1.8384776, b² = 3.38):
        //   X = [1, 1, 0, 0, 0, 0], M = b·[0, 0, 1, 1, −1, −1], N = [−¼, ¼, −b, b, b, −b].
        // T·Tᵀ = diag(2, 4b², 2/16 + 4b²) = diag(2, 13.52, 13.645) (the rows are orthogonal).
        // τ = [X 100, M 13.52, N 0]: y = (TTᵀ)⁻¹τ = [50, 1, 0], f = Tᵀy = [50, 50, b, b, −b, −b].
        const B: f64 = 1.838_477_631_085_023_5;
        let t = tcm_matrix(&tcm_columns(&AUTOSUB5).unwrap(), &[true; MAX_EFFECTORS], 6);
        let p = wpi(&t, &[true; MAX_EFFECTORS], &SURGE_PITCH_YAW, &[1.0; 16]);
        let f = forces(&p, [100.0, 0.0, 0.0, 0.0, 13.52, 0.0]);
        let e = [50.0, 50.0, B, B, -B, -B];
        for i in 0..6 {
            assert_relative_eq!(f[i], e[i], epsilon = 1e-9);
        }
        // τ = [0, 0, 13.645] (N): y = [0, 0, 1], f = N row = [−¼, ¼, −b, b, b, −b].
        let f = forces(&p, [0.0, 0.0, 0.0, 0.0, 0.0, 13.645]);
        let e = [-0.25, 0.25, -B, B, B, -B];
        for i in 0..6 {
            assert_relative_eq!(f[i], e[i], epsilon = 1e-9);
        }
    }

    #[test]
    fn eq20_matches_the_closed_form_when_nonsingular() {
        // AH-1, all six DOFs, W = diag(1..6): compare with W⁻¹Tᵀ(TW⁻¹Tᵀ)⁻¹ by dense algebra.
        let t = tcm_matrix(&tcm_columns(&AH1).unwrap(), &[true; MAX_EFFECTORS], 6);
        let w = weights(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let p = wpi(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &w);
        let td = DMatrix::from_fn(6, 6, |r, c| t[(r, c)]);
        let winv = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(6, |i, _| 1.0 / w[i]));
        let closed = &winv * td.transpose() * (&td * &winv * td.transpose()).try_inverse().unwrap();
        for r in 0..6 {
            for c in 0..6 {
                assert_relative_eq!(p.matrix[(r, c)], closed[(r, c)], epsilon = 1e-9);
            }
        }
        assert_eq!(p.rank, 6);
    }

    #[test]
    fn eq20_stays_defined_when_singular() {
        // ALR with the rudder lost: T·W⁻¹·Tᵀ on {X, M, N} has a zero row/column for N. The
        // solution still produces X and M exactly and gives the rudder nothing.
        let mut avail = [true; MAX_EFFECTORS];
        avail[1] = false;
        let t = tcm_matrix(&tcm_columns(&ALR).unwrap(), &avail, 3);
        let p = wpi(&t, &avail, &SURGE_PITCH_YAW, &[1.0; 16]);
        assert!(p.matrix.iter().all(|x| x.is_finite()));
        assert_eq!(p.rank, 2);
        let f = forces(&p, [50.0, 0.0, 0.0, 0.0, 17.0, -3.4]);
        assert_relative_eq!(f[0], 50.0, epsilon = 1e-9);
        assert_eq!(f[1], 0.0);
        assert_relative_eq!(f[2], 10.0, epsilon = 1e-9);
        // No effector at all: P = 0.
        let p = wpi(&Tcm::zeros(), &avail, &ALL_DOFS, &[1.0; 16]);
        assert_eq!(p.matrix, AllocationMatrix::zeros());
        assert_eq!(p.rank, 0);
    }

    #[test]
    fn non_finite_input_is_refused_not_looped_on() {
        let mut t = Tcm::zeros();
        t[(0, 0)] = f64::NAN;
        assert!(
            weighted_pseudo_inverse(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &[1.0; 16]).is_none()
        );
        t[(0, 0)] = f64::INFINITY;
        assert!(
            weighted_pseudo_inverse(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &[1.0; 16]).is_none()
        );
        // The same entry in an unavailable column does not matter.
        let mut avail = [true; MAX_EFFECTORS];
        avail[0] = false;
        assert!(weighted_pseudo_inverse(&t, &avail, &ALL_DOFS, &[1.0; 16]).is_some());
    }

    #[test]
    fn masked_rows_equal_the_compact_reduced_system() {
        // (E·T)⁺·E·τ computed on the compact 3-row system equals the masked form.
        let t = tcm_matrix(&tcm_columns(&AUTOSUB5).unwrap(), &[true; MAX_EFFECTORS], 6);
        let tau = Vector6::new(30.0, 5.0, -7.0, 1.0, 4.0, -2.0);
        let (tr, t_red, m) = reduce(&SURGE_PITCH_YAW, &tau, &t);
        let a = DMatrix::from_fn(m, 6, |r, c| t_red[(r, c)]);
        let compact = a.clone().pseudo_inverse(1e-12).unwrap() * tr.rows(0, m);
        let p = wpi(&t, &[true; MAX_EFFECTORS], &SURGE_PITCH_YAW, &[1.0; 16]);
        let f = p.matrix * tau;
        for i in 0..6 {
            assert_relative_eq!(f[i], compact[i], epsilon = 1e-9);
        }
    }

    proptest! {
        /// For any full-rank AH-1 subset demand, T·P·τ reproduces τ on the selected DOFs
        /// (the vehicle is fully actuated), whatever the weights.
        #[test]
        fn ah1_reproduces_any_demand(
            tau in prop::array::uniform6(-100.0f64..100.0),
            w in prop::array::uniform6(0.1f64..10.0),
        ) {
            let t = tcm_matrix(&tcm_columns(&AH1).unwrap(), &[true; MAX_EFFECTORS], 6);
            let p = wpi(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &weights(&w));
            let f = forces(&p, tau);
            let got = wrench(&t, &f);
            for j in 0..6 {
                prop_assert!((got[j] - tau[j]).abs() < 1e-7 * (1.0 + tau[j].abs()));
            }
        }
    }
}
