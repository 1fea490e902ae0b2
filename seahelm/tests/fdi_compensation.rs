//! The stuck-actuator compensation of gnc/fdi.rs through the real chain and `.so` plugins,
//! on worked numbers: Autosub5 at 1.1 m/s with plane_a_minus45 (effector 2) stuck at +10°.
//!
//! Worked: h(10°) = ½·1025·1.1²·0.15·3.0·0.174533 = 48.705 N along f̄ = [0, 0.7071, 0.7071]
//! at r = [−2.6, 0.4243, −0.4243] m, so t₂ = [0, 0.7071, 0.7071, 0.6, 1.8385, −1.8385] and
//! τ_f = t₂·48.705 = [0, 34.440, 34.440, 29.223, 89.545, −89.545] (N, N·m; body SNAME, about the CG).

use seahelm::chain::{ChainInput, ChainOutput};
use seahelm::helm::{Helm, HelmInputs};
use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::{build, CONTROL_PERIOD_S};
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::{NavState, MAX_EFFECTORS};
use std::path::Path;

/// One chain tick with effector 2 isolated as stuck at +10°, its force compensated or not.
fn tick(compensate: bool) -> ChainOutput {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let m = Mission::load(&root.join("missions/as5m062.yaml")).expect("mission");
    let v = Vehicle::load(root.join("vehicles/autosub5.yaml")).expect("vehicle");
    let exe = Path::new(env!("CARGO_BIN_EXE_seahelm"));
    let r = Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).expect("plugins");
    assert!(
        r.get("seahelm.allocation.pseudo_inverse").is_some(),
        "build the workspace first (cargo build --workspace)"
    );
    let mut chain = build::chain(&v, &m.plan, &r).expect("chain");
    let mut helm = Helm::new(&m);
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [100.0, 2.0, 30.0];
    nav.velocity_body_mps = [1.1, 0.0, 0.0];
    // heading 3° off the first track (north), pitched 14° down against the dive's −15°
    // demand: modest yaw and pitch moment demands, within the planes' authority
    nav.euler_rad = [0.0, -14f64.to_radians(), 3f64.to_radians()];
    let out = *helm.tick(&HelmInputs::nominal(0.0, nav));
    let mut available = [false; MAX_EFFECTORS];
    available[..6].copy_from_slice(&[true; 6]);
    available[2] = false;
    let mut fixed_inputs = [f64::NAN; MAX_EFFECTORS];
    if compensate {
        fixed_inputs[2] = 10f64.to_radians();
    }
    chain.tick(&ChainInput {
        nav,
        goal: out.goal,
        constraints: out.constraints,
        modes: out.modes.indices(),
        available,
        fixed_inputs,
        dt_s: CONTROL_PERIOD_S,
    })
}

#[test]
fn a_stuck_planes_wrench_is_subtracted_and_the_healthy_planes_cancel_it() {
    let stuck = tick(true);
    let f = stuck.fixed.as_array();
    let expected = [0.0, 34.440, 34.440, 29.223, 89.545, -89.545];
    for (k, (a, b)) in f.iter().zip(expected).enumerate() {
        assert!((a - b).abs() < 0.01, "τ_f[{k}] = {a}, expected {b}");
    }
    // The stuck plane gets no command; the three others and the propellers, allocated on
    // τ_d − τ_f, give the vehicle τ_d on the allocated DOFs X, M, N (23) with the stuck one.
    assert_eq!(stuck.commands[2], 0.0);
    let (d, a) = (stuck.demand.as_array(), stuck.allocated.as_array());
    assert!(d[4].abs() > 10.0 && d[5].abs() > 10.0, "demand {d:?}");
    assert!(!stuck.allocation.saturated, "not a saturated case: {d:?}");
    for k in [0, 4, 5] {
        assert!(
            (a[k] + f[k] - d[k]).abs() < 1e-6 * (1.0 + d[k].abs()),
            "DOF {k}: allocated {} + stuck {} ≠ demand {}",
            a[k],
            f[k],
            d[k]
        );
    }
    // Without compensation (isolated only), the healthy planes produce τ_d alone, and the
    // stuck plane's 90 N·m in M and N comes on top: the vehicle gets τ_d + τ_f.
    let isolated = tick(false);
    assert_eq!(isolated.fixed.as_array(), [0.0; 6]);
    let (d0, a0) = (isolated.demand.as_array(), isolated.allocated.as_array());
    assert_eq!(d0, d, "same regulators, same demand");
    for k in [0, 4, 5] {
        assert!(
            (a0[k] - d0[k]).abs() < 1e-6 * (1.0 + d0[k].abs()),
            "DOF {k}"
        );
    }
}
