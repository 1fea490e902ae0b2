//! DOF selection E_DOF, paper (22)–(23), and the lost-authority check.
//!
//! The wrench order is [X, Y, Z, K, M, N] (forces along x, y, z of {b} in N, then moments
//! about them in N·m).

use crate::tcm::Tcm;
use nalgebra::{Matrix6, Vector6};

/// One degree of freedom of the wrench, by its SNAME name and index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    X = 0,
    Y = 1,
    Z = 2,
    K = 3,
    M = 4,
    N = 5,
}

/// Which DOFs are allocated, indexed [X, Y, Z, K, M, N].
pub type DofSelection = [bool; 6];

/// Every DOF (AH-1).
pub const ALL_DOFS: DofSelection = [true; 6];
/// Surge force and pitch and yaw moments only: ALR, and Autosub5's (23).
pub const SURGE_PITCH_YAW: DofSelection = [true, false, false, false, true, true];

/// The selection of the given DOFs.
pub fn selection(dofs: &[Dof]) -> DofSelection {
    let mut s = [false; 6];
    for d in dofs {
        s[*d as usize] = true;
    }
    s
}

/// E_DOF of (22) as the m×6 matrix whose rows are the selected rows of the 6×6 identity, in
/// order. At fixed size it is returned in the first m rows of a 6×6 matrix (the rest zero),
/// with m.
pub fn selection_matrix(sel: &DofSelection) -> (Matrix6<f64>, usize) {
    let mut e = Matrix6::zeros();
    let mut m = 0;
    for (j, s) in sel.iter().enumerate() {
        if *s {
            e[(m, j)] = 1.0;
            m += 1;
        }
    }
    (e, m)
}

/// The reduced system of (22): τ_red = E_DOF·τ and T_red = E_DOF·T, in their first m rows.
pub fn reduce(sel: &DofSelection, tau: &Vector6<f64>, t: &Tcm) -> (Vector6<f64>, Tcm, usize) {
    let (e, m) = selection_matrix(sel);
    (e * tau, e * t, m)
}

/// Selected DOFs on which no available effector acts: the row of T (built from the available
/// columns only) is zero, so no force vector can produce any wrench there. This is exactly the
/// case where e_j lies in ker(Tᵀ) of Sec. 4.5 (iii) for a single DOF; when it happens
/// T·W⁻¹·Tᵀ of (20) is singular. An entry counts as zero below 1e-9 of the largest entry of T.
pub fn lost_dofs(sel: &DofSelection, t: &Tcm) -> DofSelection {
    let scale = t.amax().max(f64::MIN_POSITIVE);
    let mut lost = [false; 6];
    for j in 0..6 {
        lost[j] = sel[j] && t.row(j).amax() <= 1e-9 * scale;
    }
    lost
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3x6;

    #[test]
    fn eq23_autosub5_selection_matrix_literal() {
        // (23): rows 1, 5 and 6 of the identity (X, M, N).
        let (e, m) = selection_matrix(&selection(&[Dof::X, Dof::M, Dof::N]));
        assert_eq!(m, 3);
        #[rustfmt::skip]
        let expected = Matrix3x6::new(
            1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        );
        assert_eq!(e.fixed_rows::<3>(0), expected);
        assert!(e.fixed_rows::<3>(3).iter().all(|x| *x == 0.0));
        assert_eq!(selection(&[Dof::X, Dof::M, Dof::N]), SURGE_PITCH_YAW);
    }
}
