//! The thrust configuration matrix (TCM), paper (17)–(18), built from effector geometry by a
//! pure function. Vehicle geometry is data (the vehicle files); each vehicle's matrix is tested
//! against a literal on the loaded file (vehicle-model/tests/paper_vehicles.rs).
//!
//! Frame: body {b}, SNAME (x forward, y starboard, z down), positions relative to the centre
//! of gravity in m, forces in N, moments in N·m.

use crate::MAX_EFFECTORS;
use nalgebra::{SMatrix, Vector3, Vector6};
use seahelm_plugin_api::EffectorGeometry;

/// A TCM with room for [`MAX_EFFECTORS`] columns; unused or unavailable columns are zero.
/// Fixed size so that the tick path never allocates.
pub type Tcm = SMatrix<f64, 6, MAX_EFFECTORS>;

/// More effectors than [`MAX_EFFECTORS`] were given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TooManyEffectors(pub usize);

impl std::fmt::Display for TooManyEffectors {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} effectors given, at most {MAX_EFFECTORS} are supported",
            self.0
        )
    }
}

impl std::error::Error for TooManyEffectors {}

/// The TCM column of one effector, (17):
///
/// ```text
/// t_i = [ f̄_i ; r_i × f̄_i ]      (force per unit f_i, N/N; moment per unit f_i, N·m/N = m)
/// ```
///
/// with r_i the effector position relative to the CG and f̄_i its unit positive force
/// direction, both in {b}. The direction is used as given: the vehicle loader checks that it
/// is a unit vector.
pub fn tcm_column(g: &EffectorGeometry) -> [f64; 6] {
    let r = Vector3::from(g.position_m);
    let f = Vector3::from(g.direction);
    let m = r.cross(&f);
    [f[0], f[1], f[2], m[0], m[1], m[2]]
}

/// The columns of (18) for every effector, in order, zero beyond `geometry.len()`, in the
/// layout of `AllocationProblem::tcm_columns`.
pub fn tcm_columns(
    geometry: &[EffectorGeometry],
) -> Result<[[f64; 6]; MAX_EFFECTORS], TooManyEffectors> {
    if geometry.len() > MAX_EFFECTORS {
        return Err(TooManyEffectors(geometry.len()));
    }
    let mut cols = [[0.0; 6]; MAX_EFFECTORS];
    for (c, g) in cols.iter_mut().zip(geometry) {
        *c = tcm_column(g);
    }
    Ok(cols)
}

/// T of (18) built from the *available* effectors only (Sec. 4.5: the column of an actuator
/// with ε_i = 0 is left out). Leaving a column out is represented, at fixed size, by a zero
/// column: T·f is then the same for any f_i of that effector, and the allocation gives it 0.
/// Columns at or beyond `n` are zero too.
pub fn tcm_matrix(
    columns: &[[f64; 6]; MAX_EFFECTORS],
    available: &[bool; MAX_EFFECTORS],
    n: usize,
) -> Tcm {
    let mut t = Tcm::zeros();
    for i in 0..n.min(MAX_EFFECTORS) {
        if available[i] {
            t.set_column(i, &Vector6::from(columns[i]));
        }
    }
    t
}

/// The wrench τ = T·f of (18), [X, Y, Z, K, M, N], for effector forces f (N).
pub fn wrench(t: &Tcm, forces: &[f64; MAX_EFFECTORS]) -> [f64; 6] {
    let f = SMatrix::<f64, MAX_EFFECTORS, 1>::from(*forces);
    let tau = t * f;
    [tau[0], tau[1], tau[2], tau[3], tau[4], tau[5]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn g(position_m: [f64; 3], direction: [f64; 3]) -> EffectorGeometry {
        EffectorGeometry {
            position_m,
            direction,
            input_min: 0.0,
            input_max: 1.0,
        }
    }

    #[test]
    fn eq17_column_on_worked_numbers() {
        // r = [1, 2, 3], f̄ = [0, 0.6, 0.8]:
        // r × f̄ = [2·0.8 − 3·0.6, 3·0 − 1·0.8, 1·0.6 − 2·0] = [−0.2, −0.8, 0.6].
        let c = tcm_column(&g([1.0, 2.0, 3.0], [0.0, 0.6, 0.8]));
        let e = [0.0, 0.6, 0.8, -0.2, -0.8, 0.6];
        for k in 0..6 {
            assert_relative_eq!(c[k], e[k], epsilon = 1e-15);
        }
    }

    #[test]
    fn eq18_only_available_columns_and_the_wrench() {
        // A thruster at [−2, 0, 0] along +x and a fin at [−1, 0, 0] along +z (t = [0, 0, 1,
        // 0, 1, 0]), the fin unavailable: f = [10, 99] gives τ = [10, 0, 0, 0, 0, 0]; the
        // fin's 99 N produces nothing. Columns past the two effectors are zero.
        let cols = tcm_columns(&[
            g([-2.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
            g([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ])
        .unwrap();
        assert_eq!(cols[1], [0.0, 0.0, 1.0, 0.0, 1.0, 0.0]);
        assert!(cols[2..].iter().all(|c| *c == [0.0; 6]));
        let mut avail = [false; MAX_EFFECTORS];
        avail[0] = true;
        let mut f = [0.0; MAX_EFFECTORS];
        f[..2].copy_from_slice(&[10.0, 99.0]);
        assert_eq!(
            wrench(&tcm_matrix(&cols, &avail, 2), &f),
            [10.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
        // Both available: τ = [10, 0, 99, 0, 99, 0].
        let both = tcm_matrix(&cols, &[true; MAX_EFFECTORS], 2);
        assert_eq!(wrench(&both, &f), [10.0, 0.0, 99.0, 0.0, 99.0, 0.0]);
    }

    #[test]
    fn too_many_effectors_is_an_error() {
        let many = vec![g([0.0; 3], [1.0, 0.0, 0.0]); MAX_EFFECTORS + 1];
        assert_eq!(tcm_columns(&many), Err(TooManyEffectors(17)));
    }
}
