//! Fault containment: a plugin that panics on every call is reported with its id, and the
//! executive keeps running (the panic rule of docs/PLUGIN_API.md).

mod common;

use seahelm::host::{FaultCause, Registry, SearchPath};
use seahelm_plugin_api::{ErrorKind, NavState, RegulatorInput, Setpoint, Setpoints};
use serde_json::json;

fn input(time_s: f64, surge_demand: f64, surge: f64) -> RegulatorInput {
    let mut setpoints = Setpoints::INACTIVE;
    setpoints.linear[0] = Setpoint::active(surge_demand);
    let mut nav = NavState::AT_ORIGIN;
    nav.time_s = time_s;
    nav.velocity_body_mps[0] = surge;
    RegulatorInput {
        nav,
        setpoints,
        dt_s: 0.1,
    }
}

fn registry() -> (tempfile::TempDir, Registry) {
    let dir = common::folder_with(&[
        &common::fixture("panicking-plugin"),
        &common::fixture("pd-plugin"),
    ]);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();
    (dir, reg)
}

#[test]
fn a_panicking_plugin_comes_back_as_a_fault_naming_it_and_the_host_carries_on() {
    let (_dir, reg) = registry();
    let mut bad = reg
        .new_regulator("fixture.regulator.panicking", &json!({}))
        .unwrap();
    let mut tau = [0.0; 3];

    let fault = bad.step(&input(12.5, 1.0, 0.0), &mut tau).unwrap_err();
    assert_eq!(&*fault.plugin_id, "fixture.regulator.panicking");
    assert_eq!(fault.call, "step");
    assert!(fault.is_panic(), "{fault}");
    let text = fault.to_string();
    assert!(
        text.contains("fixture.regulator.panicking") && text.contains("t = 12.5 s"),
        "the report names the plugin and carries the panic message: {text}"
    );

    // Poisoned: later calls fail without running the plugin's code again.
    let again = bad.step(&input(12.6, 1.0, 0.0), &mut tau).unwrap_err();
    match &again.cause {
        FaultCause::Panicked(message) => {
            assert!(message.contains("earlier panic"), "{message}");
        }
        other => panic!("expected a panic, got {other:?}"),
    }
    assert!(bad.reset().unwrap_err().is_panic());

    // The executive is still here and other plugins work: PD with k_p = 50, e = 0.5 m/s
    // on the first step (no derivative yet) gives τ_x = 25 N.
    let mut good = reg
        .new_regulator("fixture.regulator.pd", &json!({}))
        .unwrap();
    good.step(&input(12.7, 1.5, 1.0), &mut tau).unwrap();
    assert_eq!(tau, [25.0, 0.0, 0.0]);
}

#[test]
fn a_panic_in_reset_is_contained_too() {
    let (_dir, reg) = registry();
    let mut bad = reg
        .new_regulator("fixture.regulator.panicking", &json!(null))
        .unwrap();
    let fault = bad.reset().unwrap_err();
    assert!(
        fault.is_panic() && fault.to_string().contains("reset"),
        "{fault}"
    );
}

#[test]
fn an_error_value_from_the_plugin_is_a_fault_not_a_panic() {
    let (_dir, reg) = registry();
    let mut pd = reg
        .new_regulator("fixture.regulator.pd", &json!({}))
        .unwrap();
    let mut bad_dt = input(0.0, 1.0, 0.0);
    bad_dt.dt_s = 0.0;
    let fault = pd.step(&bad_dt, &mut [0.0; 3]).unwrap_err();
    assert!(!fault.is_panic());
    assert!(
        matches!(&fault.cause, FaultCause::Error(e) if e.kind == ErrorKind::InvalidInput),
        "{fault}"
    );
}

#[test]
fn a_non_finite_output_is_a_fault() {
    let (_dir, reg) = registry();
    let mut pd = reg
        .new_regulator("fixture.regulator.pd", &json!({}))
        .unwrap();
    // A NaN measurement propagates through k_p·e; the clamp keeps NaN, so the output is NaN.
    let fault = pd
        .step(&input(0.0, 1.0, f64::NAN), &mut [0.0; 3])
        .unwrap_err();
    assert_eq!(
        fault.cause,
        FaultCause::NonFinite("output component 0"),
        "{fault}"
    );
    assert!(fault.to_string().contains("fixture.regulator.pd"));
}

#[test]
fn pd_steps_match_the_law_worked_by_hand() {
    let (_dir, reg) = registry();
    let mut pd = reg
        .new_regulator(
            "fixture.regulator.pd",
            &json!({"kp": 50, "kd": 5, "max_force_n": 20}),
        )
        .unwrap();
    let mut tau = [0.0; 3];
    // e = 1.5 − 1.0 = 0.5 → 50·0.5 = 25 N, saturated at 20 N.
    pd.step(&input(0.0, 1.5, 1.0), &mut tau).unwrap();
    assert_eq!(tau[0], 20.0);
    // e = 1.5 − 1.2 = 0.3, ė = (0.3 − 0.5)/0.1 = −2 → 50·0.3 + 5·(−2) = 5 N.
    pd.step(&input(0.1, 1.5, 1.2), &mut tau).unwrap();
    assert!((tau[0] - 5.0).abs() < 1e-12, "{tau:?}");
}
