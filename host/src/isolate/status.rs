//! What became of a plugin host process, shared between its proxy (which finds out) and the
//! checked wrapper on the tick path (which turns it into a typed [`FaultCause`]).

use crate::fault::FaultCause;
use std::sync::atomic::{AtomicU64, Ordering};

const ALIVE: u64 = 0;
const CRASHED: u64 = 1;
const EXITED: u64 = 2;
const DEADLINE: u64 = 3;

/// Lock-free, allocation-free: a tag and a value in one word.
#[derive(Debug, Default)]
pub struct HostStatus(AtomicU64);

impl HostStatus {
    pub fn new() -> HostStatus {
        HostStatus(AtomicU64::new(ALIVE))
    }

    fn set(&self, tag: u64, value: u32) {
        let _ = self.0.compare_exchange(
            ALIVE,
            (tag << 32) | u64::from(value),
            Ordering::SeqCst,
            Ordering::SeqCst,
        );
    }

    /// The host was killed by `signal`.
    pub fn crashed(&self, signal: i32) {
        self.set(CRASHED, signal as u32)
    }

    /// The host exited by itself with `code`.
    pub fn exited(&self, code: i32) {
        self.set(EXITED, code as u32)
    }

    /// The host did not answer within `deadline_ms` (it has been killed since).
    pub fn deadline_missed(&self, deadline_ms: u32) {
        self.set(DEADLINE, deadline_ms)
    }

    /// `None` while the host is alive and answering.
    pub fn cause(&self) -> Option<FaultCause> {
        let v = self.0.load(Ordering::SeqCst);
        let value = (v & 0xffff_ffff) as u32;
        match v >> 32 {
            CRASHED => Some(FaultCause::Crashed {
                signal: value as i32,
            }),
            EXITED => Some(FaultCause::Exited { code: value as i32 }),
            DEADLINE => Some(FaultCause::DeadlineMissed { deadline_ms: value }),
            _ => None,
        }
    }
}

/// The conventional name of a signal, for fault messages.
pub fn signal_name(signal: i32) -> &'static str {
    match signal {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGBUS => "SIGBUS",
        libc::SIGILL => "SIGILL",
        libc::SIGFPE => "SIGFPE",
        libc::SIGKILL => "SIGKILL",
        libc::SIGSYS => "SIGSYS",
        libc::SIGTRAP => "SIGTRAP",
        libc::SIGTERM => "SIGTERM",
        libc::SIGPIPE => "SIGPIPE",
        _ => "a signal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_cause_sticks() {
        let s = HostStatus::new();
        assert_eq!(s.cause(), None);
        s.crashed(libc::SIGSEGV);
        s.deadline_missed(50);
        assert_eq!(s.cause(), Some(FaultCause::Crashed { signal: 11 }));
        let d = HostStatus::new();
        d.deadline_missed(50);
        assert_eq!(
            d.cause(),
            Some(FaultCause::DeadlineMissed { deadline_ms: 50 })
        );
        let e = HostStatus::new();
        e.exited(3);
        assert_eq!(e.cause(), Some(FaultCause::Exited { code: 3 }));
    }
}
