//! Fault containment around one plugin instance in the tick chain.
//!
//! A call that returns an error, panics (caught inside the plugin and returned as an error)
//! or produces a non-finite output (checked by [`seahelm_host::fault`]) is a *fault*, a
//! [`Fault`] value. The slot then switches to its configured
//! fallback instance, if any, and retries the same call once on it; without a fallback, or
//! when the fallback faults too, the slot is *failed*: the chain uses the stage's safe output
//! and reports the failure, so the helm can take its countermeasure. Every switch is an event,
//! whose text is printed from the fault; the fault itself stays readable as
//! [`Slot::last_fault`].

use seahelm_common::events::EventLog;
use seahelm_host::Fault;
use std::sync::Arc;

/// Health of a slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlotState {
    /// The configured plugin is running.
    Primary,
    /// The primary faulted; the fallback is running.
    Fallback,
    /// No working instance is left.
    Failed,
}

/// One stage of the chain: a primary plugin instance and an optional fallback.
pub struct Slot<B> {
    /// What this slot does, for events: "allocation", "guidance.horizontal", …
    pub role: String,
    primary_id: Arc<str>,
    primary: B,
    fallback: Option<(String, B)>,
    state: SlotState,
    last_fault: Option<Fault>,
    /// From this time on, calls fail as if the plugin had faulted (simulation fault injection).
    inject_fault_at_s: f64,
}

impl<B> Slot<B> {
    pub fn new(role: impl Into<String>, id: impl Into<String>, primary: B) -> Slot<B> {
        Slot {
            role: role.into(),
            primary_id: Arc::from(id.into()),
            primary,
            fallback: None,
            state: SlotState::Primary,
            last_fault: None,
            inject_fault_at_s: f64::INFINITY,
        }
    }

    pub fn with_fallback(mut self, id: impl Into<String>, fallback: B) -> Slot<B> {
        self.fallback = Some((id.into(), fallback));
        self
    }

    /// Makes every call from `t_s` on fail, as a plugin fault would.
    pub fn inject_fault_at(&mut self, t_s: f64) {
        self.inject_fault_at_s = t_s;
    }

    /// Id of the configured (primary) plugin.
    pub fn primary_id(&self) -> &str {
        &self.primary_id
    }

    pub fn state(&self) -> SlotState {
        self.state
    }

    /// The most recent fault of this slot (the one that made it switch or fail), if any.
    pub fn last_fault(&self) -> Option<&Fault> {
        self.last_fault.as_ref()
    }

    /// Id of the plugin currently running in this slot.
    pub fn active_id(&self) -> &str {
        match (&self.state, &self.fallback) {
            (SlotState::Fallback, Some((id, _))) => id,
            _ => &self.primary_id,
        }
    }

    /// Direct access to the running instance (for reset and set-up calls).
    pub fn active_mut(&mut self) -> Option<&mut B> {
        match self.state {
            SlotState::Primary => Some(&mut self.primary),
            SlotState::Fallback => self.fallback.as_mut().map(|(_, b)| b),
            SlotState::Failed => None,
        }
    }

    /// Runs `f` on the running instance. `f` returns the [`Fault`] of a checked call (an
    /// error value, a caught panic, a non-finite output). On a fault, switches to the
    /// fallback and retries once. `None` means the slot has failed and the caller must use
    /// the stage's safe output. Nothing is allocated unless a fault happens.
    pub fn call<R>(
        &mut self,
        t_s: f64,
        events: &mut EventLog,
        mut f: impl FnMut(&mut B) -> Result<R, Fault>,
    ) -> Option<R> {
        loop {
            let injected = t_s >= self.inject_fault_at_s && self.state == SlotState::Primary;
            let result = match self.active_mut() {
                None => return None,
                Some(_) if injected => Err(Fault::injected(Arc::clone(&self.primary_id))),
                Some(b) => f(b),
            };
            let fault = match result {
                Ok(r) => return Some(r),
                Err(fault) => fault,
            };
            let role = &self.role;
            let id = self.active_id();
            let reason = fault.reason();
            match (&self.state, &self.fallback) {
                (SlotState::Primary, Some((fb, _))) => {
                    events.push(
                        t_s,
                        "plugin_fault",
                        format!("{role}: `{id}` faulted ({reason}); fallback `{fb}` takes over"),
                    );
                    self.state = SlotState::Fallback;
                }
                _ => {
                    events.push(
                        t_s,
                        "plugin_failed",
                        format!("{role}: `{id}` faulted ({reason}); no fallback left"),
                    );
                    self.state = SlotState::Failed;
                }
            }
            self.last_fault = Some(fault);
            if self.state == SlotState::Failed {
                return None;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_host::FaultCause;

    fn non_finite(what: &'static str) -> Fault {
        Fault {
            plugin_id: Arc::from("test"),
            call: "step",
            cause: FaultCause::NonFinite(what),
        }
    }

    #[test]
    fn a_fault_switches_to_the_fallback_once_and_is_logged() {
        let mut events = EventLog::with_capacity(8);
        let mut s = Slot::new("allocation", "a.primary", 1).with_fallback("a.backup", 2);
        let bad_primary = |b: &mut i32| {
            if *b == 1 {
                Err(non_finite("pitch set-point"))
            } else {
                Ok(*b)
            }
        };
        assert_eq!(s.call(1.0, &mut events, bad_primary), Some(2));
        assert_eq!(s.state(), SlotState::Fallback);
        assert_eq!(s.active_id(), "a.backup");
        assert_eq!(s.call(2.0, &mut events, bad_primary), Some(2));
        let ev: Vec<_> = events.drain().collect();
        assert_eq!(ev.len(), 1);
        assert_eq!(
            ev[0].detail,
            "allocation: `a.primary` faulted (non-finite pitch set-point from step); \
             fallback `a.backup` takes over"
        );
        assert_eq!(
            s.last_fault().map(|f| &f.cause),
            Some(&FaultCause::NonFinite("pitch set-point"))
        );
    }

    #[test]
    fn without_a_fallback_the_slot_fails_and_stays_failed() {
        let mut events = EventLog::with_capacity(8);
        let mut s = Slot::new("regulator.velocity", "r", ());
        assert_eq!(
            s.call(0.0, &mut events, |_| Err::<(), _>(non_finite("force"))),
            None
        );
        assert_eq!(s.state(), SlotState::Failed);
        assert_eq!(s.call(0.1, &mut events, |_| Ok(())), None);
        assert_eq!(events.drain().next().map(|e| e.kind), Some("plugin_failed"));
    }

    #[test]
    fn injected_fault_fires_at_its_time() {
        let mut events = EventLog::with_capacity(8);
        let mut s = Slot::new("allocation", "p", 1).with_fallback("f", 2);
        s.inject_fault_at(10.0);
        assert_eq!(s.call(9.9, &mut events, |b| Ok(*b)), Some(1));
        assert_eq!(s.call(10.0, &mut events, |b| Ok(*b)), Some(2));
        let f = s.last_fault().expect("the injected fault");
        assert_eq!((&*f.plugin_id, &f.cause), ("p", &FaultCause::Injected));
        let detail = events.drain().next().map(|e| e.detail);
        assert_eq!(
            detail.as_deref(),
            Some("allocation: `p` faulted (injected plugin fault (simulation)); fallback `f` takes over")
        );
    }
}
