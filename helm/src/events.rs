//! Events and the behaviour log. Both are bounded queues reserved at start: pushing never
//! allocates; when full the oldest entry is dropped and counted. The caller drains them
//! (typically every tick) with [`Helm::drain_events`](super::Helm::drain_events) and
//! [`Helm::drain_behaviour_log`](super::Helm::drain_behaviour_log).

use super::Status;
use std::collections::VecDeque;

/// What happened. The subject of the event (a node or a health check) is in [`Event::subject`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// A behaviour started (subject: node id).
    BehaviourStarted,
    /// A behaviour ended (subject: node id; value: 1 success, 0 failure, −1 halted).
    BehaviourEnded,
    /// A behaviour's own timeout (1) expired (subject: node id; value: 1 counted as success,
    /// 0 as failure).
    BehaviourTimeout,
    /// A behaviour was skipped by a countermeasure or a rejected recommendation.
    BehaviourSkipped,
    /// A `timeout` decorator expired and halted its child (subject: node id).
    TimeoutExpired,
    /// A `retry` decorator starts another attempt (value: attempt number, from 2).
    Retry,
    /// A health check tripped (subject: check index; value: the action level 0..3).
    HealthTripped,
    /// A tripped health check escalated (value: the new action level).
    HealthEscalated,
    /// A health check cleared.
    HealthCleared,
    /// A health-check warning (countermeasure `warn`).
    Warning,
    /// The abort branch started (value: 0 countermeasure, 1 mission failure, 2 recommendation).
    AbortStarted,
    /// Emergency: the vehicle file's emergency actuator commands drive it, bypassing the chain.
    Emergency,
    /// A recommended path was accepted (value: number of points).
    RecommendationAccepted,
    /// A recommended path was rejected (value: 0 skip, 1 abort).
    RecommendationRejected,
    /// The detour ended; the interrupted behaviour resumes.
    DetourCompleted,
    /// The mission tree succeeded.
    MissionCompleted,
    /// The mission tree failed (the abort branch follows).
    MissionFailed,
    /// The abort branch finished (value: 1 success, 0 failure).
    AbortFinished,
    /// Older events were lost because the queue was full when they came (value: how many
    /// since the last such report). Reported ahead of the oldest event still queued.
    EventsDropped,
}

impl EventKind {
    pub fn name(self) -> &'static str {
        match self {
            EventKind::BehaviourStarted => "behaviour_started",
            EventKind::BehaviourEnded => "behaviour_ended",
            EventKind::BehaviourTimeout => "behaviour_timeout",
            EventKind::BehaviourSkipped => "behaviour_skipped",
            EventKind::TimeoutExpired => "timeout_expired",
            EventKind::Retry => "retry",
            EventKind::HealthTripped => "health_tripped",
            EventKind::HealthEscalated => "health_escalated",
            EventKind::HealthCleared => "health_cleared",
            EventKind::Warning => "warning",
            EventKind::AbortStarted => "abort_started",
            EventKind::Emergency => "emergency",
            EventKind::RecommendationAccepted => "recommendation_accepted",
            EventKind::RecommendationRejected => "recommendation_rejected",
            EventKind::DetourCompleted => "detour_completed",
            EventKind::MissionCompleted => "mission_completed",
            EventKind::MissionFailed => "mission_failed",
            EventKind::AbortFinished => "abort_finished",
            EventKind::EventsDropped => "events_dropped",
        }
    }

    /// Whether [`Event::subject`] is a health-check index (else a node id, or none).
    pub fn subject_is_check(self) -> bool {
        matches!(
            self,
            EventKind::HealthTripped
                | EventKind::HealthEscalated
                | EventKind::HealthCleared
                | EventKind::Warning
        )
    }
}

/// No subject.
pub const NO_SUBJECT: u32 = u32::MAX;

/// One event: mission time, kind, subject and a number whose meaning depends on the kind.
/// [`Helm::event_detail`](super::Helm::event_detail) turns it into text off the tick path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
    pub subject: u32,
    pub value: f64,
}

/// How a behaviour ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndStatus {
    Success,
    Failure,
    /// Halted by its parent, a countermeasure or the end of the mission.
    Halted,
}

impl EndStatus {
    pub fn name(self) -> &'static str {
        match self {
            EndStatus::Success => "success",
            EndStatus::Failure => "failure",
            EndStatus::Halted => "halted",
        }
    }
    pub(crate) fn from_status(s: Status) -> EndStatus {
        match s {
            Status::Success => EndStatus::Success,
            Status::Failure => EndStatus::Failure,
            Status::Running => EndStatus::Halted,
        }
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
    pub events: Ring<Event>,
    pub behaviours: Ring<BehaviourRecord>,
}

impl Logs {
    /// An [`EventKind::EventsDropped`] event when events were dropped since the last report,
    /// timed at the oldest event still queued (the lost ones came before it).
    pub fn drop_report(&mut self) -> Option<Event> {
        let t = self.events.front()?.t;
        match self.events.take_unreported_drops() {
            0 => None,
            n => Some(Event {
                t,
                kind: EventKind::EventsDropped,
                subject: NO_SUBJECT,
                value: n as f64,
            }),
        }
    }

    pub fn event(&mut self, t: f64, kind: EventKind, subject: u32, value: f64) {
        self.events.push(Event {
            t,
            kind,
            subject,
            value,
        });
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
            logs.event(f64::from(t), EventKind::Warning, 0, 0.0);
        }
        // Events at t = 0, 1, 2 were pushed out; the report is timed at the oldest kept one.
        let r = logs.drop_report().expect("three events were lost");
        assert_eq!((r.kind, r.t, r.value), (EventKind::EventsDropped, 3.0, 3.0));
        assert_eq!(logs.drop_report(), None);
        assert_eq!(logs.events.len(), 2);
    }
}
