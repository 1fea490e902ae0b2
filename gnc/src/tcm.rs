//! The thrust configuration matrix (TCM), paper (17)–(18), built from effector geometry by a
//! pure function. Vehicle geometry is data (the vehicle files); each vehicle's matrix is tested
//! against a literal below.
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

/// Geometry of the three vehicles of the paper, as used in the tests of this crate and of the
/// allocation plugin (the vehicle files carry the same numbers).
pub mod vehicles {
    use seahelm_plugin_api::EffectorGeometry;

    const fn g(position_m: [f64; 3], direction: [f64; 3]) -> EffectorGeometry {
        EffectorGeometry {
            position_m,
            direction,
            input_min: -1.0,
            input_max: 1.0,
        }
    }

    /// ALR: propeller, rudder, sternplanes (jointly actuated: one effector).
    pub const ALR: [EffectorGeometry; 3] = [
        g([-1.8, 0.0, 0.0], [1.0, 0.0, 0.0]),
        g([-1.7, 0.0, 0.0], [0.0, 1.0, 0.0]),
        g([-1.7, 0.0, 0.0], [0.0, 0.0, 1.0]),
    ];

    const C45: f64 = std::f64::consts::FRAC_1_SQRT_2;
    const R45: f64 = 0.6 * C45;

    /// Autosub5: starboard and port propellers, then four X planes at x = −2.6 m on a radius
    /// of 0.6 m at a = −45°, 45°, 135°, 225° in the (y, z) plane, r = [−2.6, 0.6·cos a,
    /// 0.6·sin a], lift along the tangent f̄ = [0, −sin a, cos a].
    pub const AUTOSUB5: [EffectorGeometry; 6] = [
        g([-2.75, 0.25, 0.0], [1.0, 0.0, 0.0]),
        g([-2.75, -0.25, 0.0], [1.0, 0.0, 0.0]),
        g([-2.6, R45, -R45], [0.0, C45, C45]),
        g([-2.6, R45, R45], [0.0, -C45, C45]),
        g([-2.6, -R45, R45], [0.0, -C45, -C45]),
        g([-2.6, -R45, -R45], [0.0, C45, -C45]),
    ];

    /// AH-1: three vertical thrusters, one lateral, two forward.
    pub const AH1: [EffectorGeometry; 6] = [
        g([0.6, 0.0, 0.0], [0.0, 0.0, 1.0]),
        g([-0.5, -0.3, 0.0], [0.0, 0.0, 1.0]),
        g([-0.5, 0.3, 0.0], [0.0, 0.0, 1.0]),
        g([0.7, 0.0, 0.0], [0.0, 1.0, 0.0]),
        g([-0.6, -0.3, 0.0], [1.0, 0.0, 0.0]),
        g([-0.6, 0.3, 0.0], [1.0, 0.0, 0.0]),
    ];
}

#[cfg(test)]
mod tests {
    use super::vehicles::*;
    use super::*;
    use approx::assert_relative_eq;

    fn assert_columns(geometry: &[EffectorGeometry], expected: &[[f64; 6]]) {
        let cols = tcm_columns(geometry).unwrap();
        assert_eq!(geometry.len(), expected.len());
        for (i, e) in expected.iter().enumerate() {
            for k in 0..6 {
                assert!(
                    (cols[i][k] - e[k]).abs() < 1e-12,
                    "column {i}, row {k}: {} ≠ {}",
                    cols[i][k],
                    e[k]
                );
            }
        }
        assert!(cols[expected.len()..].iter().all(|c| *c == [0.0; 6]));
    }

    #[test]
    fn eq17_column_on_worked_numbers() {
        // r = [1, 2, 3], f̄ = [0, 0.6, 0.8]:
        // r × f̄ = [2·0.8 − 3·0.6, 3·0 − 1·0.8, 1·0.6 − 2·0] = [−0.2, −0.8, 0.6].
        let c = tcm_column(&EffectorGeometry {
            position_m: [1.0, 2.0, 3.0],
            direction: [0.0, 0.6, 0.8],
            input_min: 0.0,
            input_max: 1.0,
        });
        let e = [0.0, 0.6, 0.8, -0.2, -0.8, 0.6];
        for k in 0..6 {
            assert_relative_eq!(c[k], e[k], epsilon = 1e-15);
        }
    }

    #[test]
    fn alr_tcm_literal() {
        // Propeller at the stern pushing forward: no moment.
        // Rudder force to starboard 1.7 m aft: r × f̄ = [0, 0, −1.7] (nose turns to port).
        // Sternplane force down 1.7 m aft: r × f̄ = [0, 1.7, 0] (nose up).
        assert_columns(
            &ALR,
            &[
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0, 0.0, -1.7],
                [0.0, 0.0, 1.0, 0.0, 1.7, 0.0],
            ],
        );
    }

    #[test]
    fn autosub5_tcm_literal() {
        // c = √2/2 = 0.70710678, b = 2.6·c = 1.83847763; each plane: K = y·f̄_z − z·f̄_y = 0.6,
        // M = 2.6·f̄_z, N = −2.6·f̄_y. Propellers at y = ±0.25: N = −y.
        const C: f64 = 0.707_106_781_186_547_5;
        const B: f64 = 1.838_477_631_085_023_5;
        assert_columns(
            &AUTOSUB5,
            &[
                [1.0, 0.0, 0.0, 0.0, 0.0, -0.25],
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.25],
                [0.0, C, C, 0.6, B, -B],
                [0.0, -C, C, 0.6, B, B],
                [0.0, -C, -C, 0.6, -B, B],
                [0.0, C, -C, 0.6, -B, -B],
            ],
        );
    }

    #[test]
    fn ah1_tcm_literal() {
        // Vertical at [0.6, 0, 0]: r × [0, 0, 1] = [0, −0.6, 0]; at [−0.5, ∓0.3, 0]:
        // [∓0.3, 0.5, 0]. Lateral at [0.7, 0, 0]: r × [0, 1, 0] = [0, 0, 0.7].
        // Forward at [−0.6, ∓0.3, 0]: r × [1, 0, 0] = [0, 0, ±0.3].
        assert_columns(
            &AH1,
            &[
                [0.0, 0.0, 1.0, 0.0, -0.6, 0.0],
                [0.0, 0.0, 1.0, -0.3, 0.5, 0.0],
                [0.0, 0.0, 1.0, 0.3, 0.5, 0.0],
                [0.0, 1.0, 0.0, 0.0, 0.0, 0.7],
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.3],
                [1.0, 0.0, 0.0, 0.0, 0.0, -0.3],
            ],
        );
        // Six independent columns: AH-1 is fully actuated (case (i) of Sec. 4.5).
        let t = tcm_matrix(&tcm_columns(&AH1).unwrap(), &[true; MAX_EFFECTORS], 6);
        assert_eq!(t.rank(1e-9), 6);
    }

    #[test]
    fn eq18_only_available_columns_and_the_wrench() {
        // ALR, rudder unavailable: T has the propeller and sternplane columns only.
        // f = [10, 99, 2]: τ = 10·[1,0,0,0,0,0] + 2·[0,0,1,0,1.7,0] = [10, 0, 2, 0, 3.4, 0];
        // the rudder's 99 N produces nothing.
        let mut avail = [false; MAX_EFFECTORS];
        avail[0] = true;
        avail[2] = true;
        let t = tcm_matrix(&tcm_columns(&ALR).unwrap(), &avail, 3);
        let mut f = [0.0; MAX_EFFECTORS];
        f[..3].copy_from_slice(&[10.0, 99.0, 2.0]);
        let tau = wrench(&t, &f);
        let e = [10.0, 0.0, 2.0, 0.0, 3.4, 0.0];
        for k in 0..6 {
            assert_relative_eq!(tau[k], e[k], epsilon = 1e-12);
        }
    }

    #[test]
    fn too_many_effectors_is_an_error() {
        let g = vec![ALR[0]; MAX_EFFECTORS + 1];
        assert_eq!(tcm_columns(&g), Err(TooManyEffectors(17)));
    }
}
