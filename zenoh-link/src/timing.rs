//! Real-time ticking on the monotonic clock, and what it measured.
//!
//! Tick k is due at t0 + k·period, whatever happened before it: a late tick is counted as an
//! overrun and the next one is still due on the grid, so the schedule never drifts. Latency
//! (from a tick's start to its commands leaving) and lateness (how long after its due time a
//! tick started) go into fixed histograms, so a month of ticks costs no more memory than one.

use seahelm_vehicle_io::{Distribution, TickTiming};
use std::time::{Duration, Instant};

/// Log-spaced bins from 1 µs to 100 s, 20 per decade.
const BINS: usize = 8 * 20 + 1;

#[derive(Debug, Clone)]
pub(crate) struct Histogram {
    counts: [u64; BINS],
    n: u64,
    max_s: f64,
}

impl Default for Histogram {
    fn default() -> Histogram {
        Histogram::new()
    }
}

impl Histogram {
    pub(crate) fn new() -> Histogram {
        Histogram {
            counts: [0; BINS],
            n: 0,
            max_s: 0.0,
        }
    }

    fn bin(s: f64) -> usize {
        if s <= 1e-6 {
            return 0;
        }
        (((s.log10() + 6.0) * 20.0).ceil() as usize).min(BINS - 1)
    }

    /// The upper edge of bin `i`, s.
    fn edge(i: usize) -> f64 {
        10f64.powf(i as f64 / 20.0 - 6.0)
    }

    pub(crate) fn add(&mut self, s: f64) {
        let s = s.max(0.0);
        self.counts[Self::bin(s)] += 1;
        self.n += 1;
        self.max_s = self.max_s.max(s);
    }

    /// The `q` quantile, as the upper edge of its bin (at most 12 % above the true value), never
    /// above the maximum seen.
    fn quantile(&self, q: f64) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        let rank = ((q * self.n as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return Self::edge(i).min(self.max_s);
            }
        }
        self.max_s
    }

    pub(crate) fn distribution(&self) -> Distribution {
        Distribution {
            p50_ms: self.quantile(0.5) * 1e3,
            p99_ms: self.quantile(0.99) * 1e3,
            max_ms: self.max_s * 1e3,
        }
    }
}

/// The real-time schedule of a flight and its measurements.
#[derive(Debug, Clone, Default)]
pub struct TickTimer {
    t0: Option<Instant>,
    tick_started: Option<Instant>,
    latency: Histogram,
    lateness: Histogram,
    ticks: u64,
    overruns: u64,
}

impl TickTimer {
    pub fn new() -> TickTimer {
        TickTimer {
            t0: None,
            tick_started: None,
            latency: Histogram::new(),
            lateness: Histogram::new(),
            ticks: 0,
            overruns: 0,
        }
    }

    /// The tick at mission time `t_s` starts now (the first call fixes t0 = now − t_s).
    pub fn start_tick(&mut self, t_s: f64) {
        let now = Instant::now();
        let t0 = *self
            .t0
            .get_or_insert_with(|| now - Duration::from_secs_f64(t_s.max(0.0)));
        let due = t0 + Duration::from_secs_f64(t_s.max(0.0));
        self.lateness
            .add(now.saturating_duration_since(due).as_secs_f64());
        self.tick_started = Some(now);
        self.ticks += 1;
    }

    /// The tick's commands have left.
    pub fn commands_sent(&mut self) {
        if let Some(s) = self.tick_started.take() {
            self.latency.add(s.elapsed().as_secs_f64());
        }
    }

    /// Waits until mission time `t_s` is due. A tick that is already late is an overrun: it is
    /// counted, and the flight goes on at once (the grid is kept; nothing is absorbed).
    /// Returns the warning to log when this tick overran and the count is a power of ten.
    pub fn wait_until(&mut self, t_s: f64) -> Option<String> {
        let t0 = self.t0?;
        let mut warning = None;
        let due = t0 + Duration::from_secs_f64(t_s.max(0.0));
        let now = Instant::now();
        if now > due {
            self.overruns += 1;
            // Logged on the 1st, 10th, 100th… so that a month of overruns is a few lines.
            if power_of_ten(self.overruns) {
                warning = Some(format!(
                    "real time: tick at {t_s:.1} s due {:.1} ms ago ({} overruns so far)",
                    (now - due).as_secs_f64() * 1e3,
                    self.overruns
                ));
            }
        }
        if due > now {
            std::thread::sleep(due - now);
        }
        warning
    }

    pub fn report(&self) -> TickTiming {
        TickTiming {
            ticks: self.ticks,
            overruns: self.overruns,
            latency: self.latency.distribution(),
            lateness: self.lateness.distribution(),
        }
    }
}

fn power_of_ten(mut n: u64) -> bool {
    while n >= 10 && n.is_multiple_of(10) {
        n /= 10;
    }
    n == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_come_from_the_bins_within_their_width() {
        let mut h = Histogram::new();
        // 1..=1000 µs: the median is 500 µs, p99 990 µs.
        for i in 1..=1000 {
            h.add(f64::from(i) * 1e-6);
        }
        let d = h.distribution();
        assert!(d.p50_ms >= 0.5 && d.p50_ms <= 0.5 * 1.13, "{d:?}");
        assert!(d.p99_ms >= 0.99 && d.p99_ms <= 1.0, "{d:?}");
        assert_eq!(d.max_ms, 1.0);
        assert_eq!(Histogram::new().distribution().p99_ms, 0.0);
        // Out of range on either side lands in the end bins.
        assert_eq!(Histogram::bin(0.0), 0);
        assert_eq!(Histogram::bin(1e6), BINS - 1);
    }

    #[test]
    fn overruns_are_logged_at_powers_of_ten() {
        let logged: Vec<u64> = (1..=2000).filter(|&n| power_of_ten(n)).collect();
        assert_eq!(logged, [1, 10, 100, 1000]);
    }
}
