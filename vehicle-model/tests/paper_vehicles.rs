//! The paper's three vehicles as the vehicle files give them: the literal thrust
//! configuration matrices (17)–(18), the DOF reduction (22)–(23) and the weighted
//! pseudo-inverse (20) on them. The geometry exists only in `vehicles/*.yaml`.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

use approx::assert_relative_eq;
use nalgebra::{DMatrix, Vector6};
use proptest::prelude::*;
use seahelm_gnc::dof::{lost_dofs, reduce, ALL_DOFS, SURGE_PITCH_YAW};
use seahelm_gnc::pinv::{weighted_pseudo_inverse, AllocationMatrix, WeightedPinv};
use seahelm_gnc::tcm::{tcm_matrix, wrench, Tcm};
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::Vehicle;
use std::path::Path;

fn load(name: &str) -> Vehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../vehicles/{name}.yaml"));
    Vehicle::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// T of (18) with the effectors flagged in `available`.
fn tcm(v: &Vehicle, available: &[bool; MAX_EFFECTORS]) -> Tcm {
    tcm_matrix(&v.tcm_columns(), available, v.effectors.len())
}

fn all(v: &Vehicle) -> Tcm {
    tcm(v, &[true; MAX_EFFECTORS])
}

fn assert_columns(v: &Vehicle, expected: &[[f64; 6]]) {
    let cols = v.tcm_columns();
    assert_eq!(v.effectors.len(), expected.len());
    for (i, e) in expected.iter().enumerate() {
        for k in 0..6 {
            assert!(
                (cols[i][k] - e[k]).abs() < 1e-12,
                "{}: column {i} ({}), row {k}: {} ≠ {}",
                v.spec.name,
                v.effectors[i].name,
                cols[i][k],
                e[k]
            );
        }
    }
    assert!(cols[expected.len()..].iter().all(|c| *c == [0.0; 6]));
}

fn wpi(
    t: &Tcm,
    available: &[bool; MAX_EFFECTORS],
    selected: &[bool; 6],
    w: &[f64],
) -> WeightedPinv {
    let mut weights = [1.0; MAX_EFFECTORS];
    weights[..w.len()].copy_from_slice(w);
    weighted_pseudo_inverse(t, available, selected, &weights).expect("finite TCM")
}

#[test]
fn alr_tcm_literal() {
    // Propeller at the stern pushing forward: no moment.
    // Rudder force to starboard 1.7 m aft: r × f̄ = [0, 0, −1.7] (nose turns to port).
    // Sternplane force down 1.7 m aft: r × f̄ = [0, 1.7, 0] (nose up).
    assert_columns(
        &load("alr"),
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
    // M = 2.6·f̄_z, N = −2.6·f̄_y. Propellers (port, then starboard) at y = ∓0.25: N = −y.
    const C: f64 = 0.707_106_781_186_547_5;
    const B: f64 = 1.838_477_631_085_023_5;
    assert_columns(
        &load("autosub5"),
        &[
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.25],
            [1.0, 0.0, 0.0, 0.0, 0.0, -0.25],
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
    let v = load("ah1");
    assert_columns(
        &v,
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
    assert_eq!(all(&v).rank(1e-9), 6);
}

#[test]
fn eq18_alr_only_available_columns_and_the_wrench() {
    // Rudder unavailable: T has the propeller and sternplane columns only.
    // f = [10, 99, 2]: τ = 10·[1,0,0,0,0,0] + 2·[0,0,1,0,1.7,0] = [10, 0, 2, 0, 3.4, 0];
    // the rudder's 99 N produces nothing.
    let mut avail = [false; MAX_EFFECTORS];
    avail[0] = true;
    avail[2] = true;
    let t = tcm(&load("alr"), &avail);
    let mut f = [0.0; MAX_EFFECTORS];
    f[..3].copy_from_slice(&[10.0, 99.0, 2.0]);
    let tau = wrench(&t, &f);
    let e = [10.0, 0.0, 2.0, 0.0, 3.4, 0.0];
    for k in 0..6 {
        assert_relative_eq!(tau[k], e[k], epsilon = 1e-12);
    }
}

#[test]
fn eq22_reduced_alr_system() {
    // τ = [10, 1, 2, 3, 4, 5]: τ_red = [X, M, N] = [10, 4, 5].
    // T_red = rows X, M, N of the ALR TCM:
    //   [[1, 0, 0], [0, 0, 1.7], [0, −1.7, 0]].
    let t = all(&load("alr"));
    let tau = Vector6::new(10.0, 1.0, 2.0, 3.0, 4.0, 5.0);
    let (tr, t_red, m) = reduce(&SURGE_PITCH_YAW, &tau, &t);
    assert_eq!(m, 3);
    assert_eq!(tr.fixed_rows::<3>(0).as_slice(), &[10.0, 4.0, 5.0]);
    #[rustfmt::skip]
    let expected = nalgebra::Matrix3::new(
        1.0, 0.0, 0.0,
        0.0, 0.0, 1.7,
        0.0, -1.7, 0.0,
    );
    assert_relative_eq!(t_red.fixed_view::<3, 3>(0, 0).into_owned(), expected);
    assert!(t_red.fixed_view::<3, 13>(0, 3).iter().all(|x| *x == 0.0));
}

#[test]
fn lost_dof_when_the_alr_rudder_is_unavailable() {
    // Without the rudder, nothing acts on N (nor Y): with E_DOF = {X, M, N}, N is lost.
    let v = load("alr");
    let mut avail = [true; MAX_EFFECTORS];
    avail[1] = false;
    assert_eq!(
        lost_dofs(&SURGE_PITCH_YAW, &tcm(&v, &avail)),
        [false, false, false, false, false, true]
    );
    // Y is also without authority, but it is not selected, so it is not reported.
    let all = all(&v);
    assert_eq!(lost_dofs(&SURGE_PITCH_YAW, &all), [false; 6]);
    // K (roll) has no effector on ALR at all.
    assert_eq!(
        lost_dofs(&ALL_DOFS, &all),
        [false, false, false, true, false, false]
    );
}

#[test]
fn eq19_alr_least_allocation_error_when_unreachable() {
    // (19)'s first term ‖z‖, z = τ − T·f: on ALR with all six DOFs selected, Y and N are
    // both driven by the rudder alone (Y = f_r, N = −1.7·f_r). τ_Y = 1, τ_N = 1.7 cannot
    // both be met; least squares gives f_r = (1·1 + (−1.7)·1.7)/(1 + 2.89) = −1.89/3.89
    // = −0.4858612 N, and Tᵀz = 0 (the normal equations) holds.
    let t = all(&load("alr"));
    let p = wpi(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &[]);
    let tau = [0.0, 1.0, 0.0, 0.0, 0.0, 1.7];
    let f = p.forces(&tau);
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
    let t = all(&load("alr"));
    let p = wpi(&t, &[true; MAX_EFFECTORS], &SURGE_PITCH_YAW, &[]);
    let f = p.forces(&[50.0, 123.0, -45.0, 6.0, 17.0, -3.4]);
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
    // Rows X, M, N of the Autosub5 TCM (b = 1.8384776, b² = 3.38), propellers port first:
    //   X = [1, 1, 0, 0, 0, 0], M = b·[0, 0, 1, 1, −1, −1], N = [¼, −¼, −b, b, b, −b].
    // T·Tᵀ = diag(2, 4b², 2/16 + 4b²) = diag(2, 13.52, 13.645) (the rows are orthogonal).
    // τ = [X 100, M 13.52, N 0]: y = (TTᵀ)⁻¹τ = [50, 1, 0], f = Tᵀy = [50, 50, b, b, −b, −b].
    const B: f64 = 1.838_477_631_085_023_5;
    let t = all(&load("autosub5"));
    let p = wpi(&t, &[true; MAX_EFFECTORS], &SURGE_PITCH_YAW, &[]);
    let f = p.forces(&[100.0, 0.0, 0.0, 0.0, 13.52, 0.0]);
    let e = [50.0, 50.0, B, B, -B, -B];
    for i in 0..6 {
        assert_relative_eq!(f[i], e[i], epsilon = 1e-9);
    }
    // τ = [0, 0, 13.645] (N): y = [0, 0, 1], f = N row = [¼, −¼, −b, b, b, −b].
    let f = p.forces(&[0.0, 0.0, 0.0, 0.0, 0.0, 13.645]);
    let e = [0.25, -0.25, -B, B, B, -B];
    for i in 0..6 {
        assert_relative_eq!(f[i], e[i], epsilon = 1e-9);
    }
}

#[test]
fn eq20_ah1_matches_the_closed_form_when_nonsingular() {
    // AH-1, all six DOFs, W = diag(1..6): compare with W⁻¹Tᵀ(TW⁻¹Tᵀ)⁻¹ by dense algebra.
    let t = all(&load("ah1"));
    let w = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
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
fn eq20_alr_stays_defined_when_singular() {
    // ALR with the rudder lost: T·W⁻¹·Tᵀ on {X, M, N} has a zero row/column for N. The
    // solution still produces X and M exactly and gives the rudder nothing.
    let mut avail = [true; MAX_EFFECTORS];
    avail[1] = false;
    let t = tcm(&load("alr"), &avail);
    let p = wpi(&t, &avail, &SURGE_PITCH_YAW, &[]);
    assert!(p.matrix.iter().all(|x| x.is_finite()));
    assert_eq!(p.rank, 2);
    let f = p.forces(&[50.0, 0.0, 0.0, 0.0, 17.0, -3.4]);
    assert_relative_eq!(f[0], 50.0, epsilon = 1e-9);
    assert_eq!(f[1], 0.0);
    assert_relative_eq!(f[2], 10.0, epsilon = 1e-9);
    // No effector at all: P = 0.
    let p = wpi(&Tcm::zeros(), &avail, &ALL_DOFS, &[]);
    assert_eq!(p.matrix, AllocationMatrix::zeros());
    assert_eq!(p.rank, 0);
}

#[test]
fn autosub5_masked_rows_equal_the_compact_reduced_system() {
    // (E·T)⁺·E·τ computed on the compact 3-row system equals the masked form.
    let t = all(&load("autosub5"));
    let tau = Vector6::new(30.0, 5.0, -7.0, 1.0, 4.0, -2.0);
    let (tr, t_red, m) = reduce(&SURGE_PITCH_YAW, &tau, &t);
    let a = DMatrix::from_fn(m, 6, |r, c| t_red[(r, c)]);
    let compact = a.clone().pseudo_inverse(1e-12).unwrap() * tr.rows(0, m);
    let p = wpi(&t, &[true; MAX_EFFECTORS], &SURGE_PITCH_YAW, &[]);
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
        let t = all(&load("ah1"));
        let p = wpi(&t, &[true; MAX_EFFECTORS], &ALL_DOFS, &w);
        let f = p.forces(&tau);
        let got = wrench(&t, &f);
        for j in 0..6 {
            prop_assert!((got[j] - tau[j]).abs() < 1e-7 * (1.0 + tau[j].abs()));
        }
    }
}
