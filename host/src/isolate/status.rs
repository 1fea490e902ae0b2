//! What became of a plugin host process, shared between its proxy (which finds out) and the
//! checked wrapper on the tick path (which turns it into a typed [`FaultCause`]), and the
//! watch on the time of its calls ([`TimeWatch`]).

use crate::fault::FaultCause;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::time::Duration;

const ALIVE: u64 = 0;
const CRASHED: u64 = 1;
const EXITED: u64 = 2;
const DEADLINE: u64 = 3;
const OVERRUN: u64 = 4;
const CPU_OVERRUN: u64 = 5;

const RULE_REPORT: u32 = 0;
const RULE_CPU: u32 = 1;
const RULE_ENFORCE: u32 = 2;

/// What an isolated call that takes longer than its time limit is
/// (docs/PLUGIN_API.md, "The tick watch").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeWatch {
    /// Counted and reported, never a fault.
    Report,
    /// A call whose CPU time in its host (the host thread's own clock, read around the
    /// plugin's call) is over the limit is a fault of the slot; a call over the limit on the
    /// wall clock only is counted and reported. The default, and the rule of every simulated
    /// or lockstep run: the CPU a call burns does not depend on how long the machine's
    /// load kept it waiting, so the run's events stay a function of its inputs.
    CpuTime,
    /// A call over the limit on the wall clock is a fault of the slot, like a missed
    /// deadline (the host is killed, the fallback answers the same call): the rule of a
    /// real-time flight.
    Enforce,
}

/// How many time budgets an isolated call may take before the watch takes note of it.
pub const OVERRUN_FACTOR: u32 = 20;

/// Lock-free, allocation-free: a tag and a value in one word, and the time watch's
/// settings and counts.
#[derive(Debug)]
pub struct HostStatus {
    state: AtomicU64,
    enforce: AtomicU32,
    limit_ns: AtomicU64,
    overruns: AtomicU32,
    longest_ns: AtomicU64,
}

impl Default for HostStatus {
    fn default() -> HostStatus {
        HostStatus::new()
    }
}

impl HostStatus {
    /// A live host, watched with [`TimeWatch::CpuTime`] and a limit of [`OVERRUN_FACTOR`] ×
    /// [`super::CALL_TIME_BUDGET`].
    pub fn new() -> HostStatus {
        HostStatus {
            state: AtomicU64::new(ALIVE),
            enforce: AtomicU32::new(RULE_CPU),
            limit_ns: AtomicU64::new((super::CALL_TIME_BUDGET * OVERRUN_FACTOR).as_nanos() as u64),
            overruns: AtomicU32::new(0),
            longest_ns: AtomicU64::new(0),
        }
    }

    /// Sets what an overrun is, and the time limit of one call.
    pub fn watch(&self, rule: TimeWatch, limit: Duration) {
        let code = match rule {
            TimeWatch::Report => RULE_REPORT,
            TimeWatch::CpuTime => RULE_CPU,
            TimeWatch::Enforce => RULE_ENFORCE,
        };
        self.enforce.store(code, Ordering::Relaxed);
        self.limit_ns.store(
            limit.as_nanos().min(u64::MAX as u128) as u64,
            Ordering::Relaxed,
        );
    }

    /// The watch's rule and limit.
    pub fn watched(&self) -> (TimeWatch, Duration) {
        let rule = match self.enforce.load(Ordering::Relaxed) {
            RULE_REPORT => TimeWatch::Report,
            RULE_CPU => TimeWatch::CpuTime,
            _ => TimeWatch::Enforce,
        };
        (
            rule,
            Duration::from_nanos(self.limit_ns.load(Ordering::Relaxed)),
        )
    }

    /// Called by the proxy with the wall time and the host's CPU time of every answered
    /// call; `true` if the call is a fault (an overrun under the rule in force, recorded as
    /// this host's cause).
    #[inline]
    pub fn timed(&self, took: Duration, cpu: Duration) -> bool {
        let limit = self.limit_ns.load(Ordering::Relaxed);
        let ns = took.as_nanos().min(u64::MAX as u128) as u64;
        let cpu_ns = cpu.as_nanos().min(u64::MAX as u128) as u64;
        let us = |ns: u64| u32::try_from(ns / 1000).unwrap_or(u32::MAX);
        if ns > limit {
            self.overruns.fetch_add(1, Ordering::Relaxed);
            self.longest_ns.fetch_max(ns, Ordering::Relaxed);
        }
        match self.enforce.load(Ordering::Relaxed) {
            RULE_ENFORCE if ns > limit => {
                self.set(OVERRUN, us(ns));
                true
            }
            RULE_CPU if cpu_ns > limit => {
                self.set(CPU_OVERRUN, us(cpu_ns));
                true
            }
            _ => false,
        }
    }

    /// Calls that took longer than the limit, and the longest of them.
    pub fn overruns(&self) -> (u32, Duration) {
        (
            self.overruns.load(Ordering::Relaxed),
            Duration::from_nanos(self.longest_ns.load(Ordering::Relaxed)),
        )
    }

    fn set(&self, tag: u64, value: u32) {
        let _ = self.state.compare_exchange(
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

    fn limit_us(&self) -> u32 {
        u32::try_from(self.limit_ns.load(Ordering::Relaxed) / 1000).unwrap_or(u32::MAX)
    }

    /// `None` while the host is alive and answering.
    pub fn cause(&self) -> Option<FaultCause> {
        let v = self.state.load(Ordering::SeqCst);
        let value = (v & 0xffff_ffff) as u32;
        match v >> 32 {
            CRASHED => Some(FaultCause::Crashed {
                signal: value as i32,
            }),
            EXITED => Some(FaultCause::Exited { code: value as i32 }),
            DEADLINE => Some(FaultCause::DeadlineMissed { deadline_ms: value }),
            OVERRUN => Some(FaultCause::Overrun {
                took_us: value,
                limit_us: self.limit_us(),
            }),
            CPU_OVERRUN => Some(FaultCause::CpuOverrun {
                used_us: value,
                limit_us: self.limit_us(),
            }),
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

    #[test]
    fn an_overrun_is_counted_always_and_a_fault_only_under_its_rule() {
        let us = Duration::from_micros;
        let s = HostStatus::new();
        assert_eq!(s.watched(), (TimeWatch::CpuTime, Duration::from_millis(1)));
        assert!(!s.timed(us(1000), us(1000)), "at the limit is not over it");
        // Waiting on the wall clock (a loaded machine, a sleeping plugin): counted only.
        assert!(!s.timed(us(2500), us(20)));
        assert!(!s.timed(us(1500), us(900)));
        assert_eq!(s.overruns(), (2, us(2500)));
        assert_eq!(s.cause(), None);
        // Burning CPU over the limit: a fault under the CPU-time rule.
        let c = HostStatus::new();
        assert!(c.timed(us(2100), us(2050)));
        assert_eq!(
            c.cause(),
            Some(FaultCause::CpuOverrun {
                used_us: 2050,
                limit_us: 1000
            })
        );
        // Reporting only: never a fault.
        let r = HostStatus::new();
        r.watch(TimeWatch::Report, us(1000));
        assert!(!r.timed(us(5000), us(5000)));
        assert_eq!((r.cause(), r.overruns().0), (None, 1));
        s.watch(TimeWatch::Enforce, us(300));
        assert!(!s.timed(us(299), us(299)));
        assert!(s.timed(us(450), us(10)));
        assert_eq!(
            s.cause(),
            Some(FaultCause::Overrun {
                took_us: 450,
                limit_us: 300
            })
        );
        assert_eq!(s.overruns().0, 3);
    }
}
