//! The no-go-zone strategies on the tick path allocate nothing: the reactive check, and the
//! deliberative `propose` (which the chain calls on every tick a reactive strategy fails),
//! through the exported root module as the executive calls them.

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

seahelm_testkit::counting_allocator!();

const ZONES: &str = r#"{"no_go_zones": [
    {"name": "box", "polygon": [[400, -50], [400, 50], [500, 50], [500, -50]]},
    {"name": "l", "polygon": [[700, 100], [700, 300], [800, 300], [800, 200], [900, 200], [900, 100]]}
], "margin_m": 25}"#;

#[test]
fn react_and_propose_do_not_allocate() {
    let m = seahelm_avoidance::__seahelm_export::module();
    let mut planner = m.new_avoidance()(
        RStr::from("seahelm.avoidance.visibility_graph"),
        RStr::from(ZONES),
        HostServices::SILENT,
    )
    .unwrap();
    let mut reactive = m.new_avoidance()(
        RStr::from("seahelm.avoidance.no_go_zones"),
        RStr::from(
            r#"{"no_go_zones": [{"polygon": [[400, -50], [400, 50], [500, 50], [500, -50]]}]}"#,
        ),
        HostServices::SILENT,
    )
    .unwrap();
    let mut input = AvoidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
    };
    input.goal.destination_ne_m = [1200.0, 150.0];
    let mut out = AvoidanceOutput {
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        status: AvoidanceStatus::Clear,
    };
    let mut path = Path::EMPTY;
    // Warm up once (nothing lazy is expected, but the count must be of the steady state).
    assert!(planner.propose(&input, &mut path).unwrap());
    let before = seahelm_testkit::allocations();
    let mut proposals = 0;
    for k in 0..200 {
        input.nav.position_ned_m = [k as f64 * 2.0 - 100.0, (k % 7) as f64 * 10.0 - 30.0, 5.0];
        reactive.react(&input, &mut out).unwrap();
        planner.react(&input, &mut out).unwrap();
        if planner.propose(&input, &mut path).unwrap() {
            proposals += 1;
        }
    }
    let allocs = seahelm_testkit::allocations() - before;
    assert_eq!(allocs, 0, "{allocs} allocations in 200 ticks");
    assert!(proposals > 150, "only {proposals} proposals");
}
