//! Zero executive heap allocations on the ticks of a deliberative avoidance episode:
//! `missions/avoidance/no-go-detour.yaml` through the real `.so` plugins,
//! across the reactive `Failure`, the visibility graph's `propose`, the recommendation handed
//! to the helm and the detour legs. As in full_tick_alloc.rs, the counting allocator sees the
//! executive's allocations; the plugins' own are counted in plugins/avoidance/tests/no_alloc.rs
//! (react and propose, in process) and by the conformance suite.

seahelm_testkit::counting_allocator!();

use seahelm::events::Event;
use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::Step;
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::AvoidanceStatus;
use std::path::Path;

#[test]
fn the_detour_episode_allocates_nothing_in_the_executive() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let exe = Path::new(env!("CARGO_BIN_EXE_seahelm"));
    let registry = Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).unwrap();
    assert!(
        registry.get("seahelm.avoidance.visibility_graph").is_some(),
        "build the workspace first (cargo build --workspace)"
    );
    let m = Mission::load(&root.join("missions/avoidance/no-go-detour.yaml")).unwrap();
    let v = Vehicle::load(root.join("vehicles/autosub5.yaml")).unwrap();
    let mut flight = seahelm::run::simulated(&m, &v, &registry, 1).unwrap();
    // Up to 450 s: straight on the track, the zone not yet within the 300 m look-ahead.
    for _ in 0..4500 {
        let step = flight.step(&mut |_| {}, &mut |_| {});
        if let Step::Flying(t) = step {
            assert_eq!(t.chain.avoidance, AvoidanceStatus::Clear, "at {} s", t.t);
        }
    }
    let (mut quiet, mut failures, mut proposals) = (0, 0, 0);
    let mut accepted = 0;
    let mut allocating = Vec::new();
    // 450–750 s: the failure, the proposal and the first detour legs.
    for _ in 0..3000 {
        let (mut event, mut ended) = (false, false);
        let before = seahelm_testkit::allocations();
        let step = flight.step(
            &mut |e| {
                event = true;
                if matches!(e.event, Event::RecommendationAccepted { .. }) {
                    accepted += 1;
                }
            },
            &mut |_| ended = true,
        );
        let n = seahelm_testkit::allocations() - before;
        let Step::Flying(t) = step else {
            panic!("the mission ended during the test")
        };
        // Events are typed values: a tick that raises one allocates nothing either. Only a
        // tick that ends a behaviour names it for the summary (a `String`).
        if !ended {
            quiet += 1;
            if n > 0 {
                allocating.push((t.t, n));
            }
        }
        if t.chain.avoidance == AvoidanceStatus::Failure {
            failures += 1;
        }
        if t.chain.recommendation.is_some() && !event {
            proposals += 1;
        }
    }
    assert!(
        failures >= 1 && proposals >= 1,
        "{failures} failures, {proposals} quiet proposals"
    );
    assert!(quiet > 2900, "only {quiet} quiet ticks");
    assert_eq!(accepted, 1, "the detour is accepted on a measured tick");
    assert!(
        allocating.is_empty(),
        "allocations at (t, count) {allocating:?}"
    );
}
