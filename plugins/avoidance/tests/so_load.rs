//! The real `.so` this crate builds (cargo puts it beside the test binary in `deps/`), loaded
//! with abi_stable's layout check as the executive loads it, and one call through it.

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

fn module() -> SeahelmModuleRef {
    seahelm_testkit::load_own_so("seahelm_avoidance")
}

#[test]
fn the_shared_library_loads_and_runs() {
    let m = module();
    let mut a = m.new_avoidance()(
        RStr::from("seahelm.avoidance.min_altitude"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    let mut input = AvoidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
    };
    input.nav.position_ned_m[2] = 80.0;
    input.nav.altitude_m = Some(30.0).into();
    input.goal.target_depth_m = 100.0;
    input.constraints.min_altitude_m = 50.0;
    let mut out = AvoidanceOutput {
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        status: AvoidanceStatus::Clear,
    };
    a.react(&input, &mut out).unwrap();
    // Seabed at 110 m, 50 m above it: 60 m.
    assert_eq!(
        (out.goal.target_depth_m, out.status),
        (60.0, AvoidanceStatus::Modified)
    );
}
