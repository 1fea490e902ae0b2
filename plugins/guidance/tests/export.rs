//! The guidance modes through this crate's exported root module, in process: the catalogue
//! the executive prints, construction with parameter validation, and one step of each mode.

use seahelm_plugin_api::abi_stable::std_types::{RResult, RStr};
use seahelm_plugin_api::*;

const IDS: [(&str, PluginRole); 8] = [
    (
        "seahelm.guidance.roll_passthrough",
        PluginRole::GuidanceFrontal,
    ),
    (
        "seahelm.guidance.frontal_disabled",
        PluginRole::GuidanceFrontal,
    ),
    (
        "seahelm.guidance.flight_depth",
        PluginRole::GuidanceVertical,
    ),
    ("seahelm.guidance.hover_depth", PluginRole::GuidanceVertical),
    (
        "seahelm.guidance.vertical_disabled",
        PluginRole::GuidanceVertical,
    ),
    (
        "seahelm.guidance.track_following",
        PluginRole::GuidanceHorizontal,
    ),
    (
        "seahelm.guidance.track_following_strafe",
        PluginRole::GuidanceHorizontal,
    ),
    (
        "seahelm.guidance.horizontal_disabled",
        PluginRole::GuidanceHorizontal,
    ),
];

fn new(id: &str, params: &str) -> RResult<GuidanceBox, PluginError> {
    let m = seahelm_guidance::__seahelm_export::module();
    m.new_guidance()(RStr::from(id), RStr::from(params), HostServices::SILENT)
}

#[test]
fn catalogue_lists_every_mode_with_its_plane_and_schema() {
    let m = seahelm_guidance::__seahelm_export::module();
    let cat = m.catalogue()().unwrap();
    let got: Vec<_> = cat.iter().map(|i| (i.id.as_str(), i.role)).collect();
    assert_eq!(got, IDS);
    for info in cat.iter() {
        let s: serde_json::Value = serde_json::from_str(info.params_schema.as_str()).unwrap();
        assert_eq!(s["type"], "object", "{}", info.id);
        assert!(!info.description.is_empty());
    }
    let tf = cat.iter().find(|i| i.id.as_str() == IDS[5].0).unwrap();
    let s: serde_json::Value = serde_json::from_str(tf.params_schema.as_str()).unwrap();
    assert_eq!(s["properties"]["look_ahead_m"]["default"], 50.0);
    assert_eq!(s["properties"]["integral_gain_per_s"]["x-unit"], "1/s");
}

#[test]
fn every_mode_constructs_and_steps_through_the_boundary() {
    let mut input = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    };
    input.goal.destination_ne_m = [100.0, 0.0];
    input.goal.target_depth_m = 10.0;
    input.goal.cruise_speed_mps = 1.0;
    for (id, role) in IDS {
        let mut g = new(id, "").unwrap();
        let mut out = PlaneOutput::INACTIVE;
        g.step(&input, &mut out).unwrap();
        g.reset().unwrap();
        // Each plane writes only its own DOFs.
        let sp = out.setpoints;
        match role {
            PluginRole::GuidanceFrontal => {
                assert!(sp.linear.iter().all(|s| !s.active));
                assert!(!sp.angular[1].active && !sp.angular[2].active);
            }
            PluginRole::GuidanceVertical => {
                assert!(!sp.linear[0].active && !sp.linear[1].active);
                assert!(!sp.angular[0].active && !sp.angular[2].active);
            }
            _ => {
                assert!(!sp.linear[2].active);
                assert!(!sp.angular[0].active && !sp.angular[1].active);
            }
        }
    }
    // Flight depth through the boundary: the vehicle at 0 m, target 10 m:
    // d̄ = +10 m, y = 0.1·(10 + 0.1·10/135) ≈ 1.0 rad → nose down, clamped to the default −30°.
    let mut g = new("seahelm.guidance.flight_depth", "").unwrap();
    let mut out = PlaneOutput::INACTIVE;
    g.step(&input, &mut out).unwrap();
    assert_eq!(
        out.setpoints.angular[1].value,
        Constraints::DEFAULT.pitch_min_rad
    );
}

#[test]
fn bad_parameters_name_the_parameter() {
    let e = match new(
        "seahelm.guidance.track_following",
        r#"{"look_ahead_m": -1}"#,
    ) {
        RResult::RErr(e) => e,
        RResult::ROk(_) => panic!("negative look-ahead accepted"),
    };
    assert_eq!(e.kind, ErrorKind::InvalidParameter);
    assert!(e.message.contains("look_ahead_m"), "{}", e.message);
}
