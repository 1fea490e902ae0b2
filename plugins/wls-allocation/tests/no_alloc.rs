//! The tick path allocates no heap memory: a counting global allocator around solves of
//! saturated, unsaturated and rank-deficient problems.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

mod common;

use seahelm_plugin_api::{AllocationResult, Allocator};
use seahelm_wls_allocation::{WlsAllocation, WlsSettings};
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

#[test]
fn solving_allocates_nothing() {
    let mut problems = vec![common::ah1(), common::autosub5()];
    let mut lost = common::ah1();
    lost.available[3] = false;
    problems.push(lost);
    let demands = [
        [10.0, 5.0, 20.0, 1.0, 2.0, 3.0],
        [300.0, -200.0, 400.0, 80.0, -150.0, 200.0],
    ];
    let mut a = WlsAllocation::with_settings(WlsSettings {
        rate_limit_n_per_s: [100.0; 16],
        ..WlsSettings::default()
    });
    let mut out = AllocationResult::ZERO;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for p in &problems {
        for d in demands {
            let mut p = *p;
            p.demand = d;
            a.solve(&p, &mut out).unwrap();
        }
    }
    a.reset();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(
        after - before,
        0,
        "{} allocations in 6 solves",
        after - before
    );
    assert!(out.saturated, "the last demand should saturate");
}
