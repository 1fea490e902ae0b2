//! The tick path allocates no heap memory: a counting global allocator around steps of both
//! modes, across a track change and the S = D fallback.

use seahelm_los_guidance::{AdaptiveLos, IntegralLos};
use seahelm_plugin_api::*;
seahelm_testkit::counting_allocator!();
use seahelm_testkit::allocations;

fn run<G: Guidance>(g: &mut G) {
    let mut out = PlaneOutput::INACTIVE;
    let tracks = [
        ([0.0, 0.0], [500.0, 0.0]),
        ([500.0, 0.0], [500.0, 500.0]),
        ([500.0, 500.0], [500.0, 500.0]),
    ];
    for (k, (s, d)) in tracks.iter().enumerate() {
        for t in 0..50 {
            let mut nav = NavState::AT_ORIGIN;
            nav.position_ned_m = [100.0 * k as f64 + t as f64, 7.0, 3.0];
            let input = GuidanceInput {
                nav,
                goal: Goal {
                    start_ne_m: *s,
                    destination_ne_m: *d,
                    cruise_speed_mps: 1.0,
                    ..Goal::IDLE
                },
                constraints: Constraints::DEFAULT,
                dt_s: 0.1,
            };
            g.step(&input, &mut out).unwrap();
        }
        g.reset();
    }
}

#[test]
fn stepping_allocates_nothing() {
    let mut i = IntegralLos::with(50.0, 0.3, 10.0);
    let mut a = AdaptiveLos::with(50.0, 2e-4, 30.0, 10.0);
    let before = allocations();
    run(&mut i);
    run(&mut a);
    let after = allocations();
    assert_eq!(after - before, 0);
    // The last call of `run` is a reset, which forgets the limiter too.
    assert!(i.0.limiter.last().is_none());
}
