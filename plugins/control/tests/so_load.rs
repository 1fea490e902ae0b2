//! The real `.so` this crate builds (cargo puts it beside the test binary in `deps/`), loaded
//! with abi_stable's layout check as the executive loads it, and one call through it.

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

fn module() -> SeahelmModuleRef {
    seahelm_testkit::load_own_so("seahelm_control")
}

#[test]
fn the_shared_library_loads_and_runs() {
    let m = module();
    let mut r = m.new_regulator()(
        RStr::from("seahelm.regulator.velocity_pid"),
        RStr::from(r#"{"kp": [40, 0, 0]}"#),
        HostServices::SILENT,
    )
    .unwrap();
    let mut input = RegulatorInput {
        nav: NavState::AT_ORIGIN,
        setpoints: Setpoints::INACTIVE,
        dt_s: 0.1,
    };
    input.setpoints.linear[0] = Setpoint::active(1.5);
    let mut out = [0.0; 3];
    r.step(&input, &mut out).unwrap();
    // 40 N·s/m × 1.5 m/s = 60 N.
    assert_eq!(out, [60.0, 0.0, 0.0]);
}
