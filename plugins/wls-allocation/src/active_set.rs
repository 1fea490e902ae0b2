//! Härkegård's active-set method for box-constrained weighted least squares.
//!
//! Problem (O. Härkegård, "Efficient active set algorithms for solving constrained least
//! squares problems in aircraft control allocation", IEEE CDC 2002, the WLS formulation):
//!
//! ```text
//! minimise   ‖W_u (u − u_d)‖² + γ ‖W_v (B u − v)‖²      subject to  u_lo ≤ u ≤ u_hi
//! ```
//!
//! written as one least-squares problem ½‖A u − b‖² with A = [√γ W_v B; W_u] and
//! b = [√γ W_v v; W_u u_d]. This module works on its normal form, the quadratic
//! J(u) = ½ uᵀ H u − cᵀ u with H = AᵀA = γ BᵀW_v²B + W_u² and c = Aᵀb, which is all the
//! iteration needs: the free-variable step solves H_FF p_F = (c − H u)_F, and the Lagrange
//! multiplier of a bound is λ_i = s_i (c − H u)_i with s_i = −1 at the lower bound, +1 at the
//! upper one. Because W_u > 0, H is positive definite and every sub-problem has a unique
//! solution, whatever the rank of B (a lost DOF, a lost actuator).
//!
//! It is a primal method: every iterate is feasible and J never increases, so stopping after
//! the iteration limit still returns the best feasible point found so far.
//!
//! Everything lives in fixed-size stack arrays of [`N`] = `MAX_EFFECTORS`; the cost of an
//! iteration scales with the number of free variables k (a k×k Cholesky), not with N.

// Index loops mirror the matrix notation (H_ij, L_ab) of the method; iterators would hide it.
#![allow(clippy::needless_range_loop)]

use seahelm_plugin_api::MAX_EFFECTORS;

/// Capacity of every array here.
pub const N: usize = MAX_EFFECTORS;

/// Where a variable sits in the working set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Bound {
    /// Strictly inside its bounds (or unconstrained in the current sub-problem).
    #[default]
    Free,
    /// Held at its lower bound.
    Lower,
    /// Held at its upper bound.
    Upper,
}

/// A box-constrained quadratic ½ uᵀ H u − cᵀ u over the first `n` entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxQp {
    pub n: usize,
    /// Symmetric positive definite Hessian H (only the upper-left n×n block is read).
    pub h: [[f64; N]; N],
    /// Linear term c.
    pub c: [f64; N],
    pub lo: [f64; N],
    pub hi: [f64; N],
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// Number of least-squares sub-problems solved (Härkegård's iteration count).
    pub iterations: u32,
    /// True when the KKT conditions hold at the returned point.
    pub converged: bool,
}

impl BoxQp {
    /// An empty problem (n = 0).
    pub const EMPTY: BoxQp = BoxQp {
        n: 0,
        h: [[0.0; N]; N],
        c: [0.0; N],
        lo: [0.0; N],
        hi: [0.0; N],
    };

    /// J(u) = ½ uᵀ H u − cᵀ u.
    pub fn cost(&self, u: &[f64; N]) -> f64 {
        let mut j = 0.0;
        for i in 0..self.n {
            let mut hu = 0.0;
            for (k, uk) in u.iter().enumerate().take(self.n) {
                hu += self.h[i][k] * uk;
            }
            j += 0.5 * u[i] * hu - self.c[i] * u[i];
        }
        j
    }

    /// The residual gradient r = c − H u (minus the gradient of J).
    fn residual(&self, u: &[f64; N], r: &mut [f64; N]) {
        for i in 0..self.n {
            let mut hu = 0.0;
            for (k, uk) in u.iter().enumerate().take(self.n) {
                hu += self.h[i][k] * uk;
            }
            r[i] = self.c[i] - hu;
        }
    }

    fn fixed(&self, i: usize) -> bool {
        self.lo[i] >= self.hi[i]
    }

    /// Makes (u, ws) a consistent feasible starting point: variables in the working set sit
    /// on their bound, free ones are clamped into the box, and a variable whose bounds
    /// coincide is held at them for good.
    pub fn prepare(&self, u: &mut [f64; N], ws: &mut [Bound; N]) {
        for i in 0..self.n {
            if self.fixed(i) {
                ws[i] = Bound::Lower;
            }
            match ws[i] {
                Bound::Lower => u[i] = self.lo[i],
                Bound::Upper => u[i] = self.hi[i],
                Bound::Free => u[i] = u[i].clamp(self.lo[i], self.hi[i]),
            }
            if !u[i].is_finite() {
                u[i] = 0.0_f64.clamp(self.lo[i], self.hi[i]);
            }
        }
        for i in self.n..N {
            u[i] = 0.0;
            ws[i] = Bound::Free;
        }
    }

    /// Runs at most `max_iterations` iterations of the active-set method from (u, ws), which
    /// must come from [`BoxQp::prepare`]. On return u is feasible; `ws` is the working set at
    /// u, ready to warm-start the next solve.
    pub fn solve(&self, u: &mut [f64; N], ws: &mut [Bound; N], max_iterations: u32) -> Outcome {
        let n = self.n;
        let mut r = [0.0; N];
        let mut p = [0.0; N];
        let scale = self.scale();
        for it in 0..max_iterations {
            // Step for the free variables: H_FF p_F = r_F, the fixed ones stay put.
            self.residual(u, &mut r);
            if !self.free_step(ws, &r, &mut p) {
                return Outcome {
                    iterations: it + 1,
                    converged: false,
                };
            }
            // Largest feasible fraction α of the step, and which bound blocks it.
            let mut alpha = 1.0;
            let mut blocking: Option<(usize, Bound)> = None;
            for i in 0..n {
                if ws[i] != Bound::Free || p[i] == 0.0 {
                    continue;
                }
                let target = u[i] + p[i];
                let (limit, side) = if p[i] < 0.0 {
                    (self.lo[i], Bound::Lower)
                } else {
                    (self.hi[i], Bound::Upper)
                };
                let slack = 1e-12 * (1.0 + limit.abs());
                let past = match side {
                    Bound::Lower => target < limit - slack,
                    _ => target > limit + slack,
                };
                if past {
                    let a = ((limit - u[i]) / p[i]).clamp(0.0, 1.0);
                    if a < alpha {
                        alpha = a;
                        blocking = Some((i, side));
                    }
                }
            }
            for i in 0..n {
                if ws[i] == Bound::Free {
                    u[i] = (u[i] + alpha * p[i]).clamp(self.lo[i], self.hi[i]);
                }
            }
            if let Some((i, side)) = blocking {
                ws[i] = side;
                u[i] = if side == Bound::Lower {
                    self.lo[i]
                } else {
                    self.hi[i]
                };
                continue;
            }
            // Full step taken: u minimises J on the current working set. Check the
            // multipliers of the bounds held; release the most negative one.
            self.residual(u, &mut r);
            let tol = 1e-10 * scale;
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..n {
                if self.fixed(i) {
                    continue;
                }
                let lambda = match ws[i] {
                    Bound::Free => continue,
                    Bound::Lower => -r[i],
                    Bound::Upper => r[i],
                };
                if lambda < -tol && worst.is_none_or(|(_, w)| lambda < w) {
                    worst = Some((i, lambda));
                }
            }
            match worst {
                None => {
                    return Outcome {
                        iterations: it + 1,
                        converged: true,
                    }
                }
                Some((i, _)) => ws[i] = Bound::Free,
            }
        }
        Outcome {
            iterations: max_iterations,
            converged: false,
        }
    }

    /// True when some bound is binding at u: held in `ws` with a multiplier λ > 0, so that
    /// the bound, not the cost, decides that variable.
    pub fn binding(&self, u: &[f64; N], ws: &[Bound; N]) -> bool {
        let mut r = [0.0; N];
        self.residual(u, &mut r);
        let tol = 1e-10 * self.scale();
        (0..self.n).any(|i| match ws[i] {
            Bound::Free => false,
            Bound::Lower => -r[i] > tol,
            Bound::Upper => r[i] > tol,
        })
    }

    /// The unconstrained minimiser H⁻¹c clamped into the box: the regularised weighted
    /// pseudo-inverse followed by the clamp of (21). Zero (clamped) if H cannot be factorised.
    pub fn clamped_unconstrained(&self, u: &mut [f64; N]) {
        let ws = [Bound::Free; N];
        let mut p = [0.0; N];
        // With u = 0 the residual is c itself.
        let ok = self.free_step(&ws, &self.c, &mut p);
        for i in 0..N {
            u[i] = if i < self.n {
                let x = if ok { p[i] } else { 0.0 };
                x.clamp(self.lo[i], self.hi[i])
            } else {
                0.0
            };
        }
    }

    /// Magnitude against which the multiplier tolerance is relative.
    fn scale(&self) -> f64 {
        let mut s = 1.0_f64;
        for i in 0..self.n {
            s = s.max(self.c[i].abs());
            let b = self.lo[i].abs().max(self.hi[i].abs());
            s = s.max(self.h[i][i] * b);
        }
        s
    }

    /// Solves H_FF p_F = r_F by Cholesky on the packed free block; p is 0 off F.
    /// Returns false if the block is not numerically positive definite.
    fn free_step(&self, ws: &[Bound; N], r: &[f64; N], p: &mut [f64; N]) -> bool {
        let mut idx = [0usize; N];
        let mut k = 0;
        for i in 0..self.n {
            if ws[i] == Bound::Free {
                idx[k] = i;
                k += 1;
            }
        }
        *p = [0.0; N];
        let mut l = [[0.0; N]; N];
        let mut y = [0.0; N];
        for a in 0..k {
            for b in 0..=a {
                let mut s = self.h[idx[a]][idx[b]];
                for m in 0..b {
                    s -= l[a][m] * l[b][m];
                }
                if a == b {
                    if s.is_nan() || s <= 0.0 || s.is_infinite() {
                        return false;
                    }
                    l[a][a] = s.sqrt();
                } else {
                    l[a][b] = s / l[b][b];
                }
            }
        }
        // Forward L y = r_F, then back Lᵀ x = y.
        for a in 0..k {
            let mut s = r[idx[a]];
            for m in 0..a {
                s -= l[a][m] * y[m];
            }
            y[a] = s / l[a][a];
        }
        for a in (0..k).rev() {
            let mut s = y[a];
            for m in a + 1..k {
                s -= l[m][a] * p[idx[m]];
            }
            p[idx[a]] = s / l[a][a];
        }
        p.iter().all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qp2(h: [[f64; 2]; 2], c: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> BoxQp {
        let mut q = BoxQp::EMPTY;
        q.n = 2;
        for i in 0..2 {
            for j in 0..2 {
                q.h[i][j] = h[i][j];
            }
            q.c[i] = c[i];
            q.lo[i] = lo[i];
            q.hi[i] = hi[i];
        }
        q
    }

    #[test]
    fn interior_minimum_is_h_inverse_c() {
        // H = [[2,1],[1,2]], c = [1,1] → u = H⁻¹c = [1/3, 1/3] (by hand).
        let q = qp2([[2.0, 1.0], [1.0, 2.0]], [1.0, 1.0], [-5.0; 2], [5.0; 2]);
        let (mut u, mut ws) = ([0.0; N], [Bound::Free; N]);
        q.prepare(&mut u, &mut ws);
        let o = q.solve(&mut u, &mut ws, 10);
        assert!(o.converged);
        assert_eq!(o.iterations, 1);
        assert!((u[0] - 1.0 / 3.0).abs() < 1e-14 && (u[1] - 1.0 / 3.0).abs() < 1e-14);
    }

    #[test]
    fn a_bound_becomes_active_and_the_other_variable_adapts() {
        // H = I, c = [3, 0.5], box [−1, 1]²: u = [1, 0.5], u₀ at its upper bound.
        // With coupling H = [[1, .5],[.5, 1]], c = [3, 0]: u₀ = 1 (upper), then
        // u₁ minimises ½u₁² + .5·u₁ → u₁ = −0.5; multiplier of u₀: c₀ − (1 − .25) = 2.25 > 0.
        let q = qp2([[1.0, 0.5], [0.5, 1.0]], [3.0, 0.0], [-1.0; 2], [1.0; 2]);
        let (mut u, mut ws) = ([0.0; N], [Bound::Free; N]);
        q.prepare(&mut u, &mut ws);
        let o = q.solve(&mut u, &mut ws, 10);
        assert!(o.converged);
        assert_eq!(ws[0], Bound::Upper);
        assert_eq!(ws[1], Bound::Free);
        assert!(
            (u[0] - 1.0).abs() < 1e-14 && (u[1] + 0.5).abs() < 1e-14,
            "{u:?}"
        );
        assert!(q.binding(&u, &ws));
    }

    #[test]
    fn a_wrong_warm_start_bound_is_released() {
        // Same problem as the first test, started with u₀ held at its lower bound.
        let q = qp2([[2.0, 1.0], [1.0, 2.0]], [1.0, 1.0], [-5.0; 2], [5.0; 2]);
        let mut u = [0.0; N];
        let mut ws = [Bound::Free; N];
        ws[0] = Bound::Lower;
        q.prepare(&mut u, &mut ws);
        assert_eq!(u[0], -5.0);
        let o = q.solve(&mut u, &mut ws, 10);
        assert!(o.converged);
        assert_eq!(ws[0], Bound::Free);
        assert!((u[0] - 1.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_iteration_limit_returns_a_feasible_point_no_worse_than_the_start() {
        let q = qp2([[1.0, 0.9], [0.9, 1.0]], [10.0, -10.0], [-1.0; 2], [1.0; 2]);
        let (mut u, mut ws) = ([0.0; N], [Bound::Free; N]);
        q.prepare(&mut u, &mut ws);
        let j0 = q.cost(&u);
        let o = q.solve(&mut u, &mut ws, 1);
        assert!(!o.converged);
        assert!(u[..2].iter().all(|x| (-1.0..=1.0).contains(x)));
        assert!(q.cost(&u) < j0);
    }
}
