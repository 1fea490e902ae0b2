//! Zero heap allocations per tick on the executive's side when every plugin of the chain
//! runs isolated: each call is posted into its host's shared page and its answer copied back,
//! with no allocation in the proxy, the checked wrapper or the time watch. The counting
//! allocator sees the executive's tick thread; the hosts are other processes.

seahelm_testkit::counting_allocator!();

use seahelm::host::{Isolation, Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::Step;
use seahelm::vehicle::Vehicle;
use std::path::Path;

#[test]
fn a_steady_control_period_with_every_plugin_isolated_allocates_nothing() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let exe = Path::new(env!("CARGO_BIN_EXE_seahelm"));
    let mut registry =
        Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).expect("standard plugins");
    assert!(
        registry.get("seahelm.guidance.track_following").is_some(),
        "build the standard plugins first: none beside {}",
        exe.display()
    );
    registry.place_every_plugin(Isolation::Process);
    let m = Mission::load(&root.join("missions/as5m062.yaml")).unwrap();
    let v = Vehicle::load(root.join("vehicles/autosub5.yaml")).unwrap();
    let mut flight = seahelm::run::simulated(&m, &v, &registry, 1).unwrap();
    let isolated = flight.chain().isolated().len();
    let placed = flight.chain().plugins().len();
    assert!(
        isolated >= placed,
        "{isolated} isolated instances for {placed} slots: every slot's plugin runs isolated"
    );
    for _ in 0..600 {
        assert!(matches!(
            flight.step(&mut |_| {}, &mut |_| {}),
            Step::Flying(_)
        ));
    }
    let mut quiet_ticks = 0;
    let mut allocating = Vec::new();
    for _ in 0..1000 {
        let mut ended = false;
        let before = seahelm_testkit::allocations();
        let step = flight.step(&mut |_| {}, &mut |_| ended = true);
        let n = seahelm_testkit::allocations() - before;
        assert!(
            matches!(step, Step::Flying(_)),
            "the mission ended during the test"
        );
        // Only a tick that ends a behaviour names it for the summary (a `String`).
        if !ended {
            quiet_ticks += 1;
            if n > 0 {
                allocating.push((flight.time(), n));
            }
        }
    }
    assert!(quiet_ticks > 900, "only {quiet_ticks} quiet ticks");
    assert!(
        allocating.is_empty(),
        "allocations at (t, count) {allocating:?}"
    );
}
