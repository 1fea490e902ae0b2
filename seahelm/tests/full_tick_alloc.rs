//! Zero heap allocations per tick in the steady state, for the whole
//! control period: sensors, navigation, helm, the chain through the real `.so` plugins, and
//! ten RK4 steps. The counting allocator sees the executive's allocations; the plugins'
//! own (their `.so` has its own allocator) are counted by the conformance suite's
//! `no_tick_allocation` check, which every standard plugin passes.
//!
//! The same holds on the executive's side when every plugin of the chain runs isolated: each
//! call is posted into its host's shared page and its answer copied back, with no allocation
//! in the proxy, the checked wrapper or the time watch (the hosts are other processes).

seahelm_testkit::counting_allocator!();

use seahelm::host::{Isolation, Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::{Flight, Step};
use seahelm::vehicle::Vehicle;
use std::path::{Path, PathBuf};

/// The folder holding the `seahelm` binary and, after a workspace build, the standard plugins.
fn plugin_dir() -> PathBuf {
    Path::new(env!("CARGO_BIN_EXE_seahelm"))
        .parent()
        .unwrap()
        .to_path_buf()
}

#[test]
fn a_steady_control_period_allocates_nothing() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let registry = Registry::load(&search_path()).expect("standard plugins");
    assert!(
        registry.get("seahelm.guidance.track_following").is_some(),
        "build the workspace first (cargo build --workspace): no standard plugins in {}",
        plugin_dir().display()
    );
    for (mission, vehicle) in [
        ("missions/as5m062.yaml", "vehicles/autosub5.yaml"),
        ("missions/ah1m007.yaml", "vehicles/ah1.yaml"),
    ] {
        let m = Mission::load(&root.join(mission)).unwrap();
        let v = Vehicle::load(root.join(vehicle)).unwrap();
        let mut flight = seahelm::run::simulated(&m, &v, &registry, 1).unwrap();
        let mut events = 0usize;
        // Warm-up: the dive, the first behaviour starting, the navigation settling.
        for _ in 0..1200 {
            assert!(matches!(
                flight.step(&mut |_| events += 1, &mut |_| {}),
                Step::Flying(_)
            ));
        }
        let (quiet_ticks, allocating) = steady_allocations(&mut flight, 2000, mission);
        assert!(
            quiet_ticks > 1500,
            "{mission}: only {quiet_ticks} quiet ticks"
        );
        assert!(
            allocating.is_empty(),
            "{mission}: allocations at (t, count) {allocating:?}"
        );
    }
}

/// Flies `ticks` control periods and counts the heap allocations of each on this thread:
/// (the ticks that ended no behaviour, those of them that allocated as (t, count)). Only a
/// tick that ends a behaviour names it for the summary (a `String`); events are typed values,
/// so a tick that raises one allocates nothing either.
fn steady_allocations(
    flight: &mut Flight,
    ticks: usize,
    mission: &str,
) -> (usize, Vec<(f64, usize)>) {
    let mut quiet_ticks = 0;
    let mut allocating = Vec::new();
    for _ in 0..ticks {
        let mut ended = false;
        let before = seahelm_testkit::allocations();
        let step = flight.step(&mut |_| {}, &mut |_| ended = true);
        let n = seahelm_testkit::allocations() - before;
        assert!(
            matches!(step, Step::Flying(_)),
            "{mission} ended during the test"
        );
        if !ended {
            quiet_ticks += 1;
            if n > 0 {
                allocating.push((flight.time(), n));
            }
        }
    }
    (quiet_ticks, allocating)
}

#[test]
fn a_steady_control_period_with_every_plugin_isolated_allocates_nothing() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut registry = Registry::load(&search_path()).expect("standard plugins");
    assert!(
        registry.get("seahelm.guidance.track_following").is_some(),
        "build the workspace first (cargo build --workspace): no standard plugins in {}",
        plugin_dir().display()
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
    let (quiet_ticks, allocating) = steady_allocations(&mut flight, 1000, "as5m062");
    assert!(quiet_ticks > 900, "only {quiet_ticks} quiet ticks");
    assert!(
        allocating.is_empty(),
        "allocations at (t, count) {allocating:?}"
    );
}

/// The binary's default search path: its own folder, where foreign libraries are skipped.
fn search_path() -> SearchPath {
    SearchPath::from_parts(&[], None, Some(Path::new(env!("CARGO_BIN_EXE_seahelm"))))
}
