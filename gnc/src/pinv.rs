//! Weighted pseudo-inverse of the TCM, paper (20), defined also where T·W⁻¹·Tᵀ is singular.

use crate::tcm::Tcm;
use crate::MAX_EFFECTORS;
use nalgebra::{SMatrix, Vector6, SVD};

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

impl WeightedPinv {
    /// The forces f = P·τ of (20) for a demand τ = [X, Y, Z, K, M, N], N and N·m; zero for
    /// unavailable effectors and beyond the vehicle's.
    pub fn forces(&self, tau: &[f64; 6]) -> [f64; MAX_EFFECTORS] {
        let f = self.matrix * Vector6::from(*tau);
        let mut out = [0.0; MAX_EFFECTORS];
        out.copy_from_slice(f.as_slice());
        out
    }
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
    use crate::dof::ALL_DOFS;
    use approx::assert_relative_eq;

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
        let f = p.forces(&[100.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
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
        let f = p.forces(&[100.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_relative_eq!(cost(f[0], f[1]), 7500.0, epsilon = 1e-6);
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
}
