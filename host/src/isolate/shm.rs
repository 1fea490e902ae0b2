//! The page shared between the executive and one plugin host process, and the futex calls
//! that wake either side.
//!
//! # Protocol
//!
//! Two sequence words, each on its own cache line: `request` (written by the executive) and
//! `response` (written by the host). To make call *n* the executive writes the call's inputs
//! and in/out buffers into the page, stores *n* into `request` and wakes the host if it
//! sleeps; the host runs the call, writes the outputs, stores *n* into `response` and wakes
//! the executive if it sleeps. Each side spins briefly before it sleeps in `FUTEX_WAIT`, and
//! announces that it sleeps in its `*_sleeping` word, so the other side makes the wake-up
//! system call only when someone waits (both use sequentially consistent order on the
//! sequence word and the sleeping word, so a wake-up is never lost).
//!
//! Every input and output is a plain `#[repr(C)]` `Copy` type of the plugin API, copied
//! into and out of the page: nothing is serialised, nothing is allocated.

use seahelm_plugin_api::{
    AllocationProblem, AllocationResult, AvoidanceInput, AvoidanceOutput, FlowState, GuidanceInput,
    Path, PlaneOutput, RegulatorInput, Vec3,
};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Duration;

/// Capacity of an error message crossing back, bytes (longer ones are cut at a char).
pub const ERROR_CAPACITY: usize = 1024;

/// Host states in [`Shared::state`].
pub mod state {
    /// Loading the library and constructing the plugin.
    pub const STARTING: u32 = 0;
    /// Constructed and sandboxed: serving calls.
    pub const READY: u32 = 1;
    /// Loading or construction failed; the error is in the page. The host exits.
    pub const FAILED: u32 = 2;
}

/// The call to make, in [`Shared::op`].
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    GuidanceStep = 1,
    GuidanceReset,
    RegulatorStep,
    RegulatorReset,
    AvoidanceReact,
    AvoidancePropose,
    AvoidanceReset,
    AllocatorSolve,
    AllocatorReset,
    EffectorForce,
    EffectorCommand,
    EffectorInputBounds,
}

impl Op {
    pub fn from_u32(v: u32) -> Option<Op> {
        use Op::*;
        const ALL: [Op; 12] = [
            GuidanceStep,
            GuidanceReset,
            RegulatorStep,
            RegulatorReset,
            AvoidanceReact,
            AvoidancePropose,
            AvoidanceReset,
            AllocatorSolve,
            AllocatorReset,
            EffectorForce,
            EffectorCommand,
            EffectorInputBounds,
        ];
        ALL.into_iter().find(|op| *op as u32 == v)
    }
}

/// The arguments of an effector call: the scalar (u or f) and the flow.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct EffectorArgs {
    pub value: f64,
    pub flow: FlowState,
}

/// A call's inputs: one field per call shape.
#[repr(C)]
#[derive(Clone, Copy)]
pub union Input {
    pub guidance: GuidanceInput,
    pub regulator: RegulatorInput,
    pub avoidance: AvoidanceInput,
    pub allocation: AllocationProblem,
    pub effector: EffectorArgs,
}

/// A call's in/out buffer or return value: one field per call shape. In/out buffers are
/// copied in before the call and back after it, so a plugin that writes only part of its
/// buffer leaves the rest as the executive had it, exactly as in-process.
#[repr(C)]
#[derive(Clone, Copy)]
pub union Output {
    pub plane: PlaneOutput,
    pub vec3: Vec3,
    pub avoidance: AvoidanceOutput,
    pub path: Path,
    pub allocation: AllocationResult,
    pub scalar: f64,
    pub bounds: [f64; 2],
}

/// Call outcome in [`Shared::outcome`].
pub const OUTCOME_OK: u32 = 0;
pub const OUTCOME_ERROR: u32 = 1;

#[repr(C, align(64))]
pub struct Line(pub AtomicU32);

/// The shared page (a few KiB; one per isolated plugin instance).
#[repr(C)]
pub struct Shared {
    /// Sequence number of the last call posted by the executive.
    pub request: Line,
    /// Sequence number of the last call the host answered.
    pub response: Line,
    /// Non-zero while the host sleeps on `request`.
    pub host_sleeping: Line,
    /// Non-zero while the executive sleeps on `response`.
    pub executive_sleeping: Line,
    /// One of [`state`].
    pub state: Line,
    pub op: u32,
    pub outcome: u32,
    /// `ErrorKind as u8` of an error outcome.
    pub error_kind: u32,
    pub error_len: u32,
    pub error: [u8; ERROR_CAPACITY],
    /// `propose`'s "has a path".
    pub flag: u32,
    /// The CPU time the host's thread spent in the call, ns (its thread CPU clock read
    /// around the plugin's call).
    pub cpu_ns: u64,
    pub input: Input,
    pub output: Output,
}

/// Bytes to map: the page layout rounded up to whole pages.
pub fn mapping_len() -> usize {
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(4096) as usize;
    std::mem::size_of::<Shared>().div_ceil(page) * page
}

/// A mapping of the shared page. Unmapped on drop.
pub struct Mapping {
    ptr: *mut Shared,
    len: usize,
}

// SAFETY: the mapping is plain shared memory; access is synchronised by the protocol above
// (one call in flight, owned by whoever holds the proxy or the serving loop).
unsafe impl Send for Mapping {}

impl Mapping {
    /// A new anonymous memory file of [`mapping_len`] bytes, zero-filled, close-on-exec
    /// (the spawner clears that flag in the child only), and its mapping.
    pub fn create() -> std::io::Result<(std::os::fd::OwnedFd, Mapping)> {
        use std::os::fd::FromRawFd;
        let name = c"seahelm-plugin-call";
        // SAFETY: a valid C string; the returned fd is checked.
        let fd = unsafe { libc::memfd_create(name.as_ptr(), libc::MFD_CLOEXEC) };
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        // SAFETY: fd is a fresh descriptor we own.
        let fd = unsafe { std::os::fd::OwnedFd::from_raw_fd(fd) };
        let len = mapping_len();
        use std::os::fd::AsRawFd;
        // SAFETY: fd is valid; ftruncate has no memory preconditions.
        if unsafe { libc::ftruncate(fd.as_raw_fd(), len as libc::off_t) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
        let map = Mapping::map(fd.as_raw_fd())?;
        Ok((fd, map))
    }

    /// Maps an existing memory file of [`mapping_len`] bytes (the host's side).
    pub fn map(fd: std::os::fd::RawFd) -> std::io::Result<Mapping> {
        let len = mapping_len();
        // SAFETY: a fresh shared mapping of a file we were given; checked for failure.
        let ptr = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                len,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED,
                fd,
                0,
            )
        };
        if ptr == libc::MAP_FAILED {
            return Err(std::io::Error::last_os_error());
        }
        Ok(Mapping {
            ptr: ptr.cast(),
            len,
        })
    }

    /// The shared page. Callers follow the protocol: only the side whose turn it is touches
    /// the non-atomic fields.
    pub fn shared(&self) -> *mut Shared {
        self.ptr
    }

    /// The atomic words (always safe to touch from either side).
    pub fn words(&self) -> &Shared {
        // SAFETY: the mapping lives as long as self; the atomics are valid at any bit
        // pattern, and the non-atomic fields are only read through `shared()` by protocol.
        unsafe { &*self.ptr }
    }
}

impl Drop for Mapping {
    fn drop(&mut self) {
        // SAFETY: ptr/len are exactly what mmap returned.
        unsafe { libc::munmap(self.ptr.cast(), self.len) };
    }
}

/// Sleeps while `word` holds `expected`, at most `timeout`. Returns early on a wake-up, a
/// signal, or when the word already differs (the caller re-checks the word either way).
pub fn futex_wait(word: &AtomicU32, expected: u32, timeout: Duration) {
    let ts = libc::timespec {
        tv_sec: timeout.as_secs() as libc::time_t,
        tv_nsec: timeout.subsec_nanos() as libc::c_long,
    };
    // SAFETY: word points into a live shared mapping; FUTEX_WAIT (not private) because the
    // word is shared between processes. The result is ignored: the caller re-reads the word.
    unsafe {
        libc::syscall(
            libc::SYS_futex,
            word.as_ptr(),
            libc::FUTEX_WAIT,
            expected,
            &ts as *const libc::timespec,
            std::ptr::null::<u32>(),
            0u32,
        )
    };
}

/// Wakes every sleeper on `word`.
pub fn futex_wake(word: &AtomicU32) {
    // SAFETY: as in futex_wait.
    unsafe {
        libc::syscall(
            libc::SYS_futex,
            word.as_ptr(),
            libc::FUTEX_WAKE,
            i32::MAX,
            std::ptr::null::<libc::timespec>(),
            std::ptr::null::<u32>(),
            0u32,
        )
    };
}

/// Publishes `value` in `word` and wakes the other side if it announced that it sleeps.
pub fn publish(word: &AtomicU32, sleeping: &AtomicU32, value: u32) {
    word.store(value, Ordering::SeqCst);
    if sleeping.load(Ordering::SeqCst) != 0 {
        futex_wake(word);
    }
}

/// Polls between two `sched_yield` calls while spinning (about a microsecond).
pub const YIELD_EVERY: u32 = 256;

/// Waits until `word` differs from `old`: spins `spins` times (yielding the core every
/// [`YIELD_EVERY`] polls), then sleeps on the futex for
/// at most `slice` (announcing it in `sleeping`). Returns the new value, or `None` if it
/// still holds `old` after the slice (the caller checks on the other side and calls again).
pub fn await_change(
    word: &AtomicU32,
    sleeping: &AtomicU32,
    old: u32,
    spins: u32,
    slice: Duration,
) -> Option<u32> {
    for i in 0..spins {
        let v = word.load(Ordering::Acquire);
        if v != old {
            return Some(v);
        }
        if i % YIELD_EVERY == YIELD_EVERY - 1 {
            // The other side may be waiting for this very core (two processes, few cores,
            // a loaded machine): let it run rather than spin out the time slice.
            // SAFETY: no preconditions.
            unsafe { libc::sched_yield() };
        } else {
            std::hint::spin_loop();
        }
    }
    sleeping.store(1, Ordering::SeqCst);
    let v = word.load(Ordering::SeqCst);
    if v == old {
        futex_wait(word, old, slice);
    }
    sleeping.store(0, Ordering::SeqCst);
    let v = word.load(Ordering::Acquire);
    (v != old).then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_fits_every_call_and_the_words_sit_on_their_own_lines() {
        assert!(std::mem::size_of::<Shared>() <= mapping_len());
        let base = std::mem::offset_of!(Shared, request);
        assert_eq!(std::mem::offset_of!(Shared, response) - base, 64);
        assert_eq!(std::mem::offset_of!(Shared, host_sleeping) - base, 128);
    }

    #[test]
    fn every_op_round_trips_through_its_number() {
        for v in 1..=12 {
            assert_eq!(Op::from_u32(v).map(|op| op as u32), Some(v));
        }
        assert_eq!(Op::from_u32(0), None);
        assert_eq!(Op::from_u32(13), None);
    }

    /// Two mappings of one memory file see each other's stores, and a sleeper on the futex
    /// is woken by a publish from another thread (as another process would).
    #[test]
    fn a_publish_on_one_mapping_wakes_a_waiter_on_another() {
        use std::os::fd::AsRawFd;
        let (fd, a) = Mapping::create().unwrap();
        let b = Mapping::map(fd.as_raw_fd()).unwrap();
        let t = std::thread::spawn(move || {
            let w = b.words();
            let mut seen = 0;
            for _ in 0..1000 {
                if let Some(v) = await_change(
                    &w.request.0,
                    &w.host_sleeping.0,
                    seen,
                    0,
                    Duration::from_millis(50),
                ) {
                    seen = v;
                    if v == 3 {
                        break;
                    }
                }
            }
            seen
        });
        for v in 1..=3 {
            std::thread::sleep(Duration::from_millis(2));
            let w = a.words();
            publish(&w.request.0, &w.host_sleeping.0, v);
        }
        assert_eq!(t.join().unwrap(), 3);
    }
}
