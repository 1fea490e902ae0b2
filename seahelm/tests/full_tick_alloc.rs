//! Zero heap allocations per tick in the steady state, for the whole
//! control period: sensors, navigation, helm, the chain through the real `.so` plugins, and
//! ten RK4 steps. The counting allocator sees the executive's allocations; the plugins'
//! own (their `.so` has its own allocator) are counted by the conformance suite's
//! `no_tick_allocation` check, which every standard plugin passes.

seahelm_testkit::counting_allocator!();

use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::Step;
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
        let mut quiet_ticks = 0;
        let mut allocating = Vec::new();
        for _ in 0..2000 {
            let mut ended = false;
            let before = seahelm_testkit::allocations();
            let step = flight.step(&mut |_| {}, &mut |_| ended = true);
            let n = seahelm_testkit::allocations() - before;
            assert!(
                matches!(step, Step::Flying(_)),
                "{mission} ended during the test"
            );
            // Events are typed values: a tick that raises one allocates nothing either. Only
            // a tick that ends a behaviour names it for the summary (a `String`).
            if !ended {
                quiet_ticks += 1;
                if n > 0 {
                    allocating.push((flight.time(), n));
                }
            }
        }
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

/// The binary's default search path: its own folder, where foreign libraries are skipped.
fn search_path() -> SearchPath {
    SearchPath::from_parts(&[], None, Some(Path::new(env!("CARGO_BIN_EXE_seahelm"))))
}
