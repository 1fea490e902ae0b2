//! Test support shared by the standard plugin crates (a dev-dependency only).
//!
//! - [`load_own_so`] loads the `.so` a plugin crate builds, as the executive does: through
//!   abi_stable's header and layout check, never `RootModule::load_from_file`.
//! - [`counting_allocator!`] installs a global allocator in a test binary that counts heap
//!   allocations per thread; [`allocations`] reads the count.
//! - [`allocation`]: the allocation-under-saturation experiment (geometries, seeded demands,
//!   the pseudo-inverse plus clamp reference), shared by the WLS tests and tools/gnc-compare.

pub mod allocation;

use seahelm_plugin_api::abi_stable::library::lib_header_from_path;
use seahelm_plugin_api::SeahelmModuleRef;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Loads `lib<name>.so`, which cargo puts beside the test binary in `deps/`.
pub fn load_own_so(name: &str) -> SeahelmModuleRef {
    let exe = std::env::current_exe().expect("the test binary has a path");
    let dir = exe.parent().expect("the test binary is in a folder");
    let path = dir.join(format!(
        "{}{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    lib_header_from_path(&path)
        .and_then(|h| h.init_root_module::<SeahelmModuleRef>())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// Forwards to the system allocator and counts allocations and reallocations per thread.
pub struct Counting;

fn note() {
    // `try_with`: the allocator may run while thread-locals are torn down.
    let _ = COUNT.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Heap allocations made so far on this thread (needs [`counting_allocator!`]).
pub fn allocations() -> usize {
    COUNT.with(Cell::get)
}

/// Installs [`Counting`] as the test binary's global allocator.
#[macro_export]
macro_rules! counting_allocator {
    () => {
        #[global_allocator]
        static SEAHELM_TESTKIT_GLOBAL: $crate::Counting = $crate::Counting;
    };
}
