//! The effector models through this crate's exported root module, in process.

use seahelm_plugin_api::abi_stable::std_types::{RResult, RStr};
use seahelm_plugin_api::*;

#[test]
fn both_models_through_the_boundary() {
    let m = seahelm_effectors::__seahelm_export::module();
    let ids: Vec<_> = m.catalogue()()
        .unwrap()
        .iter()
        .map(|i| i.id.to_string())
        .collect();
    assert_eq!(
        ids,
        [
            "seahelm.effector.thruster",
            "seahelm.effector.control_surface"
        ]
    );

    let flow = FlowState {
        speed_mps: 1.0,
        density_kgpm3: 1000.0,
    };
    let mut t = m.new_effector()(
        RStr::from("seahelm.effector.thruster"),
        RStr::from(r#"{"k": 0.04, "input_min": 0, "input_max": 100}"#),
        HostServices::SILENT,
    )
    .unwrap();
    // k = 0.04: n = 50 → 0.04·2500 = 100 N, and back.
    assert_eq!(t.force(50.0, &flow).unwrap(), 100.0);
    assert_eq!(t.command(100.0, &flow).unwrap(), 50.0);
    assert_eq!(t.input_bounds().unwrap(), [0.0, 100.0]);

    let mut s = m.new_effector()(
        RStr::from("seahelm.effector.control_surface"),
        RStr::from(r#"{"area_m2": 0.2, "lift_slope_per_rad": 2.5}"#),
        HostServices::SILENT,
    )
    .unwrap();
    // ½·1000·1²·0.2·2.5 = 250 N/rad: 0.1 rad → 25 N.
    assert!((s.force(0.1, &flow).unwrap() - 25.0).abs() < 1e-12);

    match m.new_effector()(
        RStr::from("seahelm.effector.thruster"),
        RStr::from(r#"{"k": 0}"#),
        HostServices::SILENT,
    ) {
        RResult::RErr(e) => assert!(e.message.contains("`k`"), "{}", e.message),
        RResult::ROk(_) => panic!("k = 0 accepted"),
    }
}
