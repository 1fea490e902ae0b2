//! The real `.so` this crate builds (cargo puts it beside the test binary in `deps/`), loaded
//! with abi_stable's layout check as the executive loads it, and one call through it.

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

fn module() -> SeahelmModuleRef {
    seahelm_testkit::load_own_so("seahelm_effectors")
}

#[test]
fn the_shared_library_loads_and_runs() {
    let m = module();
    let mut t = m.new_effector()(
        RStr::from("seahelm.effector.thruster"),
        RStr::from(r#"{"k": 0.04}"#),
        HostServices::SILENT,
    )
    .unwrap();
    let flow = FlowState {
        speed_mps: 1.0,
        density_kgpm3: 1025.0,
    };
    // 0.04 × 50 × 50 = 100 N, and back.
    assert_eq!(t.force(50.0, &flow).unwrap(), 100.0);
    assert_eq!(t.command(100.0, &flow).unwrap(), 50.0);
}
