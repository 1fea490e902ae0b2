//! The helm tick allocates nothing: a counting global allocator around ticks of the reference
//! tree and of AS5M062, through leg changes, health-check trips, an accepted detour, the abort
//! branch and the drain of events and behaviour log.

use seahelm::helm::{reference, Helm, HelmInputs, Outcome};
use seahelm::mission::Mission;
use seahelm_plugin_api::{NavState, Path as NePath};
use std::path::Path;

seahelm_testkit::counting_allocator!();

/// Runs `f` and returns its result with the heap allocations it made on this thread.
fn counted<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = seahelm_testkit::allocations();
    let r = f();
    (r, seahelm_testkit::allocations() - before)
}

fn tick_and_drain(h: &mut Helm, inp: &HelmInputs) -> Option<Outcome> {
    let o = h.tick(inp).outcome;
    for e in h.drain_events() {
        std::hint::black_box(e);
    }
    for r in h.drain_behaviour_log() {
        std::hint::black_box(r);
    }
    o
}

#[test]
fn the_counter_sees_an_allocation() {
    let (v, n) = counted(|| std::hint::black_box(Vec::<u64>::with_capacity(4)));
    assert_eq!((v.capacity() >= 4, n), (true, 1));
}

#[test]
fn reference_tree_ticks_without_allocating_through_every_leg() {
    let m =
        Mission::from_str(&reference::mission_yaml(10, 5), Path::new("r.yaml")).expect("parses");
    let mut h = Helm::new(&m);
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m[2] = 20.0;
    nav.altitude_m = abi_stable::std_types::ROption::RSome(50.0);
    let mut inp = HelmInputs::nominal(0.0, nav);
    inp.gps_fix_age_s = 1.0;
    let (outcome, allocs) = counted(|| {
        let mut out = None;
        for i in 0..10_100 {
            inp.t = i as f64 * reference::DT_S;
            out = tick_and_drain(&mut h, &inp);
            if out.is_some() {
                break;
            }
        }
        out
    });
    assert_eq!(outcome, Some(Outcome::Completed), "all ten legs ran");
    assert_eq!(allocs, 0);
}

#[test]
fn as5m062_ticks_without_allocating_through_detour_trip_and_abort() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions/as5m062.yaml");
    let m = Mission::load(&path).expect("as5m062 parses");
    let mut h = Helm::new(&m);
    let detour = {
        let mut p = NePath::EMPTY;
        p.push([100.0, 50.0]);
        p.push([300.0, 0.0]);
        p
    };
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m[2] = 30.0;
    nav.altitude_m = abi_stable::std_types::ROption::RSome(50.0);
    let (outcome, allocs) = counted(|| {
        let mut inp = HelmInputs::nominal(0.0, nav);
        let mut out = None;
        for i in 0..3000 {
            inp.t = i as f64;
            inp.recommendation = (i == 10).then_some(&detour);
            // Fly the detour points, then the first track's end, then leak from 200 s.
            inp.nav.position_ned_m = match i {
                0..=19 => [0.0, 0.0, 30.0],
                20..=29 => [100.0, 50.0, 30.0],
                30..=99 => [300.0, 0.0, 30.0],
                _ => [300.0, 0.0, 30.0 - (i as f64 - 100.0).min(30.0)],
            };
            inp.leak = i >= 200;
            out = tick_and_drain(&mut h, &inp);
            if out.is_some() {
                break;
            }
        }
        out
    });
    assert_eq!(
        outcome,
        Some(Outcome::Aborted),
        "the leak check aborts and the vehicle surfaces"
    );
    assert_eq!(allocs, 0);
}
