//! The tick path allocates no heap memory: a counting global allocator around steps of both
//! modes, across a track change and the S = D fallback.

use seahelm_los_guidance::{AdaptiveLos, IntegralLos};
use seahelm_plugin_api::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    run(&mut i);
    run(&mut a);
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0);
    // The last call of `run` is a reset, which forgets the limiter too.
    assert!(i.0.limiter.last().is_none());
}
