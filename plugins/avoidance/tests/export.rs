//! The minimum-altitude strategy through this crate's exported root module, in process.

use seahelm_plugin_api::abi_stable::std_types::{ROption, RStr};
use seahelm_plugin_api::*;

#[test]
fn catalogue_and_one_reactive_step() {
    let m = seahelm_avoidance::__seahelm_export::module();
    let cat = m.catalogue()().unwrap();
    assert_eq!(cat.len(), 3);
    assert_eq!(cat[0].id.as_str(), "seahelm.avoidance.min_altitude");
    assert_eq!(cat[0].role, PluginRole::AvoidanceReactive);

    let mut a = m.new_avoidance()(
        RStr::from("seahelm.avoidance.min_altitude"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m[2] = 80.0;
    nav.altitude_m = ROption::RSome(30.0);
    let mut goal = Goal::IDLE;
    goal.target_depth_m = 100.0;
    let mut constraints = Constraints::DEFAULT;
    constraints.min_altitude_m = 50.0;
    let input = AvoidanceInput {
        nav,
        goal,
        constraints,
    };
    let mut out = AvoidanceOutput {
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        status: AvoidanceStatus::Clear,
    };
    a.react(&input, &mut out).unwrap();
    // Seabed at 80 + 30 = 110 m, 50 m above it: 60 m.
    assert_eq!(out.goal.target_depth_m, 60.0);
    assert_eq!(out.status, AvoidanceStatus::Modified);
    let mut path = Path::EMPTY;
    assert!(!a.propose(&input, &mut path).unwrap());
    a.reset().unwrap();
}
