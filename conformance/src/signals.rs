//! Crash reporting in the conformance child: a handler for the fatal signals that writes the
//! signal's name and a backtrace to stderr (which the parent captures into the report), then
//! re-raises the signal with its default action so the child dies of the real cause.
//!
//! The handler first uses glibc's `backtrace` + `backtrace_symbols_fd`, which are safe here
//! (`backtrace` is called once at install time so that it never loads libgcc inside the
//! handler). It then tries `std::backtrace::Backtrace::force_capture()` for file and line
//! numbers. That call is not async-signal-safe (it allocates and locks); it is best effort,
//! guarded by `alarm(2)`: if it deadlocks, SIGALRM re-raises the original signal.

use std::sync::atomic::{AtomicI32, Ordering};

static SIGNAL: AtomicI32 = AtomicI32::new(0);
const FATAL: [i32; 5] = [
    libc::SIGSEGV,
    libc::SIGBUS,
    libc::SIGILL,
    libc::SIGFPE,
    libc::SIGABRT,
];
/// The line the parent looks for in the child's stderr.
pub const MARKER: &str = "seahelm-conformance-child: fatal signal ";

/// The conventional name of a signal number.
pub fn name(sig: i32) -> String {
    let n = match sig {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGBUS => "SIGBUS",
        libc::SIGILL => "SIGILL",
        libc::SIGFPE => "SIGFPE",
        libc::SIGABRT => "SIGABRT",
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        libc::SIGTRAP => "SIGTRAP",
        libc::SIGALRM => "SIGALRM",
        libc::SIGPIPE => "SIGPIPE",
        libc::SIGSYS => "SIGSYS",
        _ => return format!("signal {sig}"),
    };
    n.to_string()
}

fn write_fd2(bytes: &[u8]) {
    // SAFETY: write(2) on stderr with a valid buffer; async-signal-safe.
    unsafe {
        libc::write(2, bytes.as_ptr().cast(), bytes.len());
    }
}

fn reraise(sig: i32) {
    // SAFETY: resetting a handler and raising are async-signal-safe.
    unsafe {
        libc::signal(sig, libc::SIG_DFL);
        libc::raise(sig);
    }
}

extern "C" fn on_alarm(_: libc::c_int) {
    write_fd2(b"(backtrace capture timed out)\n");
    reraise(SIGNAL.load(Ordering::SeqCst));
}

extern "C" fn on_fatal(sig: libc::c_int) {
    SIGNAL.store(sig, Ordering::SeqCst);
    let n = match sig {
        libc::SIGSEGV => &b"SIGSEGV"[..],
        libc::SIGBUS => b"SIGBUS",
        libc::SIGILL => b"SIGILL",
        libc::SIGFPE => b"SIGFPE",
        _ => b"SIGABRT",
    };
    write_fd2(MARKER.as_bytes());
    write_fd2(n);
    write_fd2(b"\nbacktrace (glibc):\n");
    let mut frames = [std::ptr::null_mut::<libc::c_void>(); 64];
    // SAFETY: the buffer holds 64 frames; backtrace was primed at install time.
    unsafe {
        let k = libc::backtrace(frames.as_mut_ptr(), frames.len() as libc::c_int);
        libc::backtrace_symbols_fd(frames.as_ptr(), k, 2);
    }
    // SAFETY: installing a handler and arming an alarm are async-signal-safe.
    unsafe {
        libc::signal(
            libc::SIGALRM,
            on_alarm as extern "C" fn(libc::c_int) as libc::sighandler_t,
        );
        libc::alarm(3);
    }
    let bt = std::backtrace::Backtrace::force_capture();
    let text = format!("backtrace (symbolised):\n{bt}\n");
    write_fd2(text.as_bytes());
    reraise(sig);
}

/// Installs the handlers, on an alternate stack so that a stack overflow is reported too.
pub fn install() {
    let mut frames = [std::ptr::null_mut::<libc::c_void>(); 4];
    // SAFETY: primes glibc's unwinder (it loads libgcc_s on the first call) outside a handler.
    unsafe {
        libc::backtrace(frames.as_mut_ptr(), frames.len() as libc::c_int);
    }
    const ALT: usize = 1 << 20;
    let stack: &'static mut [u8] = Box::leak(vec![0u8; ALT].into_boxed_slice());
    let ss = libc::stack_t {
        ss_sp: stack.as_mut_ptr().cast(),
        ss_flags: 0,
        ss_size: ALT,
    };
    // SAFETY: the alternate stack is leaked and so lives for the process; the sigaction
    // structure is fully initialised before use.
    unsafe {
        libc::sigaltstack(&ss, std::ptr::null_mut());
        for sig in FATAL {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_fatal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            sa.sa_flags = libc::SA_ONSTACK | libc::SA_RESETHAND;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}
