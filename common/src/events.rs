//! Mission events: source switches, faults, countermeasures, behaviour changes.
//!
//! The log is reserved once at start-up and drained by the runner every tick, so pushing an
//! event on the tick path does not grow the buffer in the steady state. Events are rare by
//! nature; their `detail` text is formatted only when one happens. When the buffer is full the
//! event is dropped and counted, never silently lost.

/// One event, as written to `summary.json`: `{t, kind, detail}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Event {
    /// Mission time, s.
    pub t: f64,
    /// Stable machine-readable kind, snake_case (e.g. `plugin_fault`, `nav_source`).
    pub kind: &'static str,
    pub detail: String,
}

#[derive(Debug)]
pub struct EventLog {
    events: Vec<Event>,
    capacity: usize,
    dropped: u64,
}

impl EventLog {
    pub fn with_capacity(capacity: usize) -> EventLog {
        EventLog {
            events: Vec::with_capacity(capacity),
            capacity,
            dropped: 0,
        }
    }

    pub fn push(&mut self, t: f64, kind: &'static str, detail: impl Into<String>) {
        if self.events.len() >= self.capacity {
            self.dropped += 1;
            return;
        }
        self.events.push(Event {
            t,
            kind,
            detail: detail.into(),
        });
    }

    /// Takes the events logged since the last drain, oldest first.
    pub fn drain(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// Events dropped because the buffer was full.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overflow_is_counted_not_silent() {
        let mut log = EventLog::with_capacity(2);
        for i in 0..5 {
            log.push(i as f64, "test", "x");
        }
        assert_eq!(log.drain().count(), 2);
        assert_eq!(log.dropped(), 3);
        log.push(9.0, "test", "y");
        assert_eq!(log.drain().next().map(|e| e.t), Some(9.0));
    }
}
