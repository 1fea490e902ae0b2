//! A malloc interposer for `seahelm conformance` (docs/CONFORMANCE.md, "no_tick_allocation").
//!
//! Every plugin `.so` carries its own copy of the Rust standard library, whose global
//! allocator is `System`, i.e. the C library's `malloc`. A counting `#[global_allocator]` in
//! the executive therefore never sees a plugin's allocations. This library is loaded into the
//! conformance child process with `LD_PRELOAD`, so its `malloc`, `calloc`, `realloc`,
//! `posix_memalign`, `aligned_alloc`, `memalign` and `free` come first in symbol lookup for the
//! executable *and* every library it opens later. Each forwards to glibc's own entry points
//! (`__libc_malloc`, ...) and, while the probe is armed, counts the call.
//!
//! The child arms and reads the counters through `dlsym`:
//! [`seahelm_alloc_probe_arm`], [`seahelm_alloc_probe_disarm`],
//! [`seahelm_alloc_probe_allocations`], [`seahelm_alloc_probe_frees`].
//!
//! Counting is process-wide (two relaxed atomics): the child is single-threaded while armed.
//! Nothing here allocates, locks or panics: it runs inside `malloc`.

use std::ffi::{c_int, c_void};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

extern "C" {
    fn __libc_malloc(size: usize) -> *mut c_void;
    fn __libc_calloc(n: usize, size: usize) -> *mut c_void;
    fn __libc_realloc(p: *mut c_void, size: usize) -> *mut c_void;
    fn __libc_memalign(align: usize, size: usize) -> *mut c_void;
    fn __libc_free(p: *mut c_void);
}

static ARMED: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static FREES: AtomicU64 = AtomicU64::new(0);

const EINVAL: c_int = 22;
const ENOMEM: c_int = 12;

#[inline]
fn note(counter: &AtomicU64) {
    if ARMED.load(Ordering::Relaxed) {
        counter.fetch_add(1, Ordering::Relaxed);
    }
}

/// # Safety
/// The C `malloc` contract.
#[no_mangle]
pub unsafe extern "C" fn malloc(size: usize) -> *mut c_void {
    note(&ALLOCATIONS);
    // SAFETY: forwards the caller's contract to glibc.
    unsafe { __libc_malloc(size) }
}

/// # Safety
/// The C `calloc` contract.
#[no_mangle]
pub unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut c_void {
    note(&ALLOCATIONS);
    // SAFETY: forwards the caller's contract to glibc.
    unsafe { __libc_calloc(n, size) }
}

/// # Safety
/// The C `realloc` contract.
#[no_mangle]
pub unsafe extern "C" fn realloc(p: *mut c_void, size: usize) -> *mut c_void {
    note(&ALLOCATIONS);
    // SAFETY: forwards the caller's contract to glibc.
    unsafe { __libc_realloc(p, size) }
}

/// # Safety
/// The C `memalign` contract.
#[no_mangle]
pub unsafe extern "C" fn memalign(align: usize, size: usize) -> *mut c_void {
    note(&ALLOCATIONS);
    // SAFETY: forwards the caller's contract to glibc.
    unsafe { __libc_memalign(align, size) }
}

/// # Safety
/// The C `aligned_alloc` contract.
#[no_mangle]
pub unsafe extern "C" fn aligned_alloc(align: usize, size: usize) -> *mut c_void {
    note(&ALLOCATIONS);
    // SAFETY: forwards the caller's contract to glibc.
    unsafe { __libc_memalign(align, size) }
}

/// # Safety
/// The C `posix_memalign` contract: `out` is valid for a write.
#[no_mangle]
pub unsafe extern "C" fn posix_memalign(out: *mut *mut c_void, align: usize, size: usize) -> c_int {
    note(&ALLOCATIONS);
    // A power of two is a multiple of the (power-of-two) pointer size iff it is at least as large.
    if !align.is_power_of_two() || align < std::mem::size_of::<*mut c_void>() {
        return EINVAL;
    }
    // SAFETY: forwards to glibc with an alignment it accepts.
    let p = unsafe { __libc_memalign(align, size) };
    if p.is_null() {
        return ENOMEM;
    }
    // SAFETY: the caller passes a writable pointer, per the posix_memalign contract.
    unsafe { *out = p };
    0
}

/// # Safety
/// The C `free` contract.
#[no_mangle]
pub unsafe extern "C" fn free(p: *mut c_void) {
    if !p.is_null() {
        note(&FREES);
    }
    // SAFETY: forwards the caller's contract to glibc.
    unsafe { __libc_free(p) }
}

/// Zeroes the counters and starts counting.
#[no_mangle]
pub extern "C" fn seahelm_alloc_probe_arm() {
    ALLOCATIONS.store(0, Ordering::Relaxed);
    FREES.store(0, Ordering::Relaxed);
    ARMED.store(true, Ordering::SeqCst);
}

/// Stops counting; the counters keep their values.
#[no_mangle]
pub extern "C" fn seahelm_alloc_probe_disarm() {
    ARMED.store(false, Ordering::SeqCst);
}

/// Allocation calls (malloc, calloc, realloc, the aligned variants) counted while armed.
#[no_mangle]
pub extern "C" fn seahelm_alloc_probe_allocations() -> u64 {
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// `free` calls on non-null pointers counted while armed.
#[no_mangle]
pub extern "C" fn seahelm_alloc_probe_frees() -> u64 {
    FREES.load(Ordering::Relaxed)
}
