//! The real `.so` this crate builds (cargo puts it beside the test binary in `deps/`), loaded
//! with abi_stable's layout check as the executive loads it, and one call through it.

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

fn module() -> SeahelmModuleRef {
    seahelm_testkit::load_own_so("seahelm_guidance")
}

#[test]
fn the_shared_library_loads_and_steps() {
    let m = module();
    assert_eq!(m.catalogue()().unwrap().len(), 8);
    let mut g = m.new_guidance()(
        RStr::from("seahelm.guidance.track_following"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    let mut input = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    };
    input.nav.position_ned_m = [20.0, 5.0, 0.0];
    input.goal.destination_ne_m = [100.0, 0.0];
    let mut out = PlaneOutput::INACTIVE;
    g.step(&input, &mut out).unwrap();
    // ψ_d = atan2(−5, 50), as in the in-process tests.
    assert!((out.setpoints.angular[2].value - (-5f64).atan2(50.0)).abs() < 1e-12);
}
