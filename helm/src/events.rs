//! The queues of the helm's events (of the one vocabulary, [`seahelm_common::events`]) and of
//! finished behaviours. Both are bounded queues reserved at start: pushing never allocates; when full the oldest entry is dropped and counted. The caller drains them
//! (typically every tick) with [`Helm::drain_events`](super::Helm::drain_events) and
//! [`Helm::drain_behaviour_log`](super::Helm::drain_behaviour_log).

use super::Status;
pub use seahelm_common::events::EndStatus;
use seahelm_common::events::{Event, TimedEvent};
use std::collections::VecDeque;

/// How a behaviour whose tick returned `s` ended (RUNNING: it was halted).
pub(crate) fn end_status(s: Status) -> EndStatus {
    match s {
        Status::Success => EndStatus::Success,
        Status::Failure => EndStatus::Failure,
        Status::Running => EndStatus::Halted,
    }
}

/// One finished behaviour: `{name, status, start_s, end_s}` once named with
/// [`Helm::node_path`](super::Helm::node_path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BehaviourRecord {
    pub node: u32,
    pub status: EndStatus,
    pub start_s: f64,
    pub end_s: f64,
}

/// A bounded FIFO that never grows past the capacity reserved at construction.
#[derive(Debug, Clone)]
pub struct Ring<T> {
    q: VecDeque<T>,
    cap: usize,
    /// Entries dropped because the caller did not drain in time.
    pub dropped: u64,
    /// How many of `dropped` have been reported.
    reported: u64,
}

impl<T> Ring<T> {
    pub fn with_capacity(cap: usize) -> Self {
        Ring {
            q: VecDeque::with_capacity(cap),
            cap: cap.max(1),
            dropped: 0,
            reported: 0,
        }
    }

    pub fn push(&mut self, v: T) {
        if self.q.len() >= self.cap {
            self.q.pop_front();
            self.dropped += 1;
        }
        self.q.push_back(v);
    }

    pub fn drain(&mut self) -> std::collections::vec_deque::Drain<'_, T> {
        self.q.drain(..)
    }

    /// The oldest entry, not removed.
    pub fn front(&self) -> Option<&T> {
        self.q.front()
    }

    /// Entries dropped since the last call (counted as reported from now on).
    pub fn take_unreported_drops(&mut self) -> u64 {
        let n = self.dropped - self.reported;
        self.reported = self.dropped;
        n
    }

    /// The oldest entry, removed.
    pub fn pop(&mut self) -> Option<T> {
        self.q.pop_front()
    }

    pub fn len(&self) -> usize {
        self.q.len()
    }

    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = &T> {
        self.q.iter()
    }
}

/// Event and behaviour queues of one helm.
#[derive(Debug, Clone)]
pub(crate) struct Logs {
    pub events: Ring<TimedEvent>,
    pub behaviours: Ring<BehaviourRecord>,
}

impl Logs {
    /// An [`Event::EventsDropped`] when events were dropped since the last report, timed at
    /// the oldest event still queued (the lost ones came before it).
    pub fn drop_report(&mut self) -> Option<TimedEvent> {
        let t = self.events.front()?.t;
        match self.events.take_unreported_drops() {
            0 => None,
            count => Some(Event::EventsDropped { count }.at(t)),
        }
    }

    /// Logs `event` at mission time `t`, s.
    pub fn event(&mut self, t: f64, event: Event) {
        self.events.push(event.at(t));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_overflowing_queue_reports_its_losses_once_ahead_of_the_rest() {
        let mut logs = Logs {
            events: Ring::with_capacity(2),
            behaviours: Ring::with_capacity(1),
        };
        for t in 0..5 {
            logs.event(f64::from(t), Event::MissionCompleted);
        }
        // Events at t = 0, 1, 2 were pushed out; the report is timed at the oldest kept one.
        let r = logs.drop_report().expect("three events were lost");
        assert_eq!(r, Event::EventsDropped { count: 3 }.at(3.0));
        assert_eq!(logs.drop_report(), None);
        assert_eq!(logs.events.len(), 2);
    }
}
