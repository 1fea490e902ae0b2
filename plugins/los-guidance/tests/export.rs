//! Both modes through the exported module, in process: catalogue, parameters, a step and a
//! reset through the ABI object.

use seahelm_los_guidance::__seahelm_export;
use seahelm_plugin_api::abi_stable::std_types::{RResult, RStr};
use seahelm_plugin_api::*;

fn new(id: &str, params: &str) -> RResult<GuidanceBox, PluginError> {
    __seahelm_export::module().new_guidance()(
        RStr::from(id),
        RStr::from(params),
        HostServices::SILENT,
    )
}

#[test]
fn the_catalogue_lists_both_horizontal_modes_with_their_parameters() {
    let cat = __seahelm_export::module().catalogue()().unwrap();
    let ids: Vec<_> = cat.iter().map(|i| i.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "seahelm.guidance.integral_los",
            "seahelm.guidance.adaptive_los"
        ]
    );
    for info in cat.iter() {
        assert_eq!(info.role, PluginRole::GuidanceHorizontal);
        let s: serde_json::Value = serde_json::from_str(info.params_schema.as_str()).unwrap();
        assert_eq!(s["properties"]["look_ahead_m"]["default"], 50.0);
        assert_eq!(s["properties"]["max_heading_rate_degps"]["x-unit"], "deg/s");
    }
    let s: serde_json::Value = serde_json::from_str(cat[0].params_schema.as_str()).unwrap();
    assert_eq!(s["properties"]["sigma_mps"]["x-unit"], "m/s");
    let s: serde_json::Value = serde_json::from_str(cat[1].params_schema.as_str()).unwrap();
    assert_eq!(s["properties"]["beta_max_deg"]["default"], 30.0);
}

#[test]
fn parameters_are_validated_by_name() {
    match new("seahelm.guidance.integral_los", r#"{"look_ahead_m": 0}"#) {
        RResult::RErr(e) => {
            assert_eq!(e.kind, ErrorKind::InvalidParameter);
            assert!(e.message.contains("look_ahead_m"), "{}", e.message);
        }
        RResult::ROk(_) => panic!("a zero look-ahead was accepted"),
    }
    assert!(new("seahelm.guidance.adaptive_los", r#"{"sigma_mps": 1}"#).is_err());
}

#[test]
fn steps_and_resets_through_the_abi() {
    let mut g = new(
        "seahelm.guidance.adaptive_los",
        r#"{"look_ahead_m": 20, "max_heading_rate_degps": 3600}"#,
    )
    .unwrap();
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [10.0, -20.0, 5.0];
    let input = GuidanceInput {
        nav,
        goal: Goal {
            start_ne_m: [0.0, 0.0],
            destination_ne_m: [100.0, 0.0],
            cruise_speed_mps: 2.0,
            ..Goal::IDLE
        },
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    };
    let mut out = PlaneOutput::INACTIVE;
    g.step(&input, &mut out).unwrap();
    // 20 m to port of a northbound track, Δ = 20 m: ψ_d = atan(20/20) = 45° to starboard.
    assert!((out.setpoints.angular[2].value - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    assert_eq!(out.setpoints.linear[0], Setpoint::active(2.0));
    g.reset().unwrap();
}
