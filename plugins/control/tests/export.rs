//! The regulators through this crate's exported root module, in process.

use seahelm_plugin_api::abi_stable::std_types::{RResult, RStr};
use seahelm_plugin_api::*;

fn new(id: &str, params: &str) -> RResult<RegulatorBox, PluginError> {
    let m = seahelm_control::__seahelm_export::module();
    m.new_regulator()(RStr::from(id), RStr::from(params), HostServices::SILENT)
}

#[test]
fn catalogue_lists_both_regulators() {
    let m = seahelm_control::__seahelm_export::module();
    let cat = m.catalogue()().unwrap();
    let got: Vec<_> = cat.iter().map(|i| (i.id.as_str(), i.role)).collect();
    assert_eq!(
        got,
        [
            (
                "seahelm.regulator.velocity_pid",
                PluginRole::RegulatorVelocity
            ),
            (
                "seahelm.regulator.orientation_pid",
                PluginRole::RegulatorOrientation
            ),
        ]
    );
    let s: serde_json::Value = serde_json::from_str(cat[1].params_schema.as_str()).unwrap();
    assert_eq!(s["properties"]["decoupled"]["default"], false);
    assert_eq!(s["properties"]["kp"]["maxItems"], 9);
}

#[test]
fn steps_through_the_boundary() {
    // Surge demand 1.5 m/s at rest, K_p = diag(40, 0, 0): X = 60 N; sway and heave inactive.
    let mut r = new("seahelm.regulator.velocity_pid", r#"{"kp": [40, 0, 0]}"#).unwrap();
    let mut input = RegulatorInput {
        nav: NavState::AT_ORIGIN,
        setpoints: Setpoints::INACTIVE,
        dt_s: 0.1,
    };
    input.setpoints.linear[0] = Setpoint::active(1.5);
    let mut out = [f64::NAN; 3];
    r.step(&input, &mut out).unwrap();
    assert_eq!(out, [60.0, 0.0, 0.0]);

    let mut r = new(
        "seahelm.regulator.orientation_pid",
        r#"{"decoupled": true}"#,
    )
    .unwrap();
    input.setpoints.angular[2] = Setpoint::active(0.1);
    r.step(&input, &mut out).unwrap();
    // Default K_p = 100 N·m/rad: N = 10 N·m.
    assert!(
        (out[2] - 10.0).abs() < 1e-12 && out[0] == 0.0 && out[1] == 0.0,
        "{out:?}"
    );

    // A 4-element gain array is refused at construction, naming the parameter.
    match new(
        "seahelm.regulator.orientation_pid",
        r#"{"kp": [1, 2, 3, 4]}"#,
    ) {
        RResult::RErr(e) => assert!(e.message.contains("`kp`"), "{}", e.message),
        RResult::ROk(_) => panic!("4 gains accepted"),
    }
}

#[test]
fn a_negative_diagonal_gain_is_refused_naming_the_parameter_but_coupling_may_be_negative() {
    for id in [
        "seahelm.regulator.velocity_pid",
        "seahelm.regulator.orientation_pid",
    ] {
        let e = match new(id, r#"{"ki": [0, -4.8, 0]}"#) {
            RResult::RErr(e) => e.to_string(),
            RResult::ROk(_) => panic!("{id}: a negative ki was accepted"),
        };
        assert!(
            e.contains("`ki`") && e.contains("diagonal entry 1 is -4.8"),
            "{id}: {e}"
        );
        // Full matrix, positive diagonal, negative coupling: accepted.
        assert!(new(id, r#"{"kp": [10, -2, 0, 0, 10, 0, 0, 0, 10]}"#).is_ok());
    }
}
