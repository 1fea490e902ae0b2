//! Fault containment around one plugin instance in the tick chain.
//!
//! A call that returns an error, panics (caught inside the plugin and returned as an error)
//! or produces a non-finite output (checked by [`seahelm_host::fault`]) is a *fault*, a
//! [`Fault`] value. The slot then switches to its configured
//! fallback instance, if any, and retries the same call once on it; without a fallback, or
//! when the fallback faults too, the slot is *failed*: the chain uses the stage's safe output
//! and reports the failure, so the helm can take its countermeasure. Every switch is an
//! [`Event`] naming the slot; the slot keeps the fault of each instance ([`Slot::fault`]),
//! from which the event's text is printed ([`EventNames`]).

use seahelm_common::events::{Event, EventLog, EventNames, Instance, SlotId};
use seahelm_host::Fault;
use std::fmt;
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
    /// Which slot of the chain this is, for its events.
    pub id: SlotId,
    /// What this slot does, for events: "allocation", "guidance.horizontal", …
    pub role: String,
    primary_id: Arc<str>,
    primary: B,
    fallback: Option<(String, B)>,
    state: SlotState,
    /// The fault of the primary and of the fallback, once each faulted.
    faults: [Option<Fault>; 2],
    /// From this time on, the primary's calls fail as if it had faulted: a simulated plugin
    /// fault the chain was built with ([`crate::build::chain_with_faults`]); +∞ for none.
    faults_from_s: f64,
}

impl<B> Slot<B> {
    pub fn new(
        id: SlotId,
        role: impl Into<String>,
        plugin: impl Into<String>,
        primary: B,
    ) -> Slot<B> {
        Slot {
            id,
            role: role.into(),
            primary_id: Arc::from(plugin.into()),
            primary,
            fallback: None,
            state: SlotState::Primary,
            faults: [None, None],
            faults_from_s: f64::INFINITY,
        }
    }

    pub fn with_fallback(mut self, id: impl Into<String>, fallback: B) -> Slot<B> {
        self.fallback = Some((id.into(), fallback));
        self
    }

    /// Makes every call of the primary from `t_s` on fail, as a plugin fault would (the
    /// earliest time wins). Only the chain's builder does this, from plain data.
    pub(crate) fn schedule_fault(&mut self, t_s: f64) {
        self.faults_from_s = self.faults_from_s.min(t_s);
    }

    /// Every instance of the slot with its plugin id: the primary, then the fallback.
    pub fn instances(&self) -> impl Iterator<Item = (&str, &B)> {
        std::iter::once((&*self.primary_id, &self.primary))
            .chain(self.fallback.iter().map(|(id, b)| (id.as_str(), b)))
    }

    /// Id of the configured (primary) plugin.
    pub fn primary_id(&self) -> &str {
        &self.primary_id
    }

    /// Id of the plugin of `instance` ("" for a fallback the slot does not have).
    pub fn plugin_id(&self, instance: Instance) -> &str {
        match (instance, &self.fallback) {
            (Instance::Primary, _) => &self.primary_id,
            (Instance::Fallback, Some((id, _))) => id,
            (Instance::Fallback, None) => "",
        }
    }

    pub fn state(&self) -> SlotState {
        self.state
    }

    /// The fault that made `instance` stop, if it faulted.
    pub fn fault(&self, instance: Instance) -> Option<&Fault> {
        self.faults[instance as usize].as_ref()
    }

    /// The most recent fault of this slot (the one that made it switch or fail), if any.
    pub fn last_fault(&self) -> Option<&Fault> {
        self.fault(Instance::Fallback)
            .or(self.fault(Instance::Primary))
    }

    /// Id of the plugin currently running in this slot.
    pub fn active_id(&self) -> &str {
        match self.state {
            SlotState::Fallback => self.plugin_id(Instance::Fallback),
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
    /// the stage's safe output. Nothing is allocated, fault or not.
    pub fn call<R>(
        &mut self,
        t_s: f64,
        events: &mut EventLog,
        mut f: impl FnMut(&mut B) -> Result<R, Fault>,
    ) -> Option<R> {
        loop {
            let instance = match self.state {
                SlotState::Primary => Instance::Primary,
                SlotState::Fallback => Instance::Fallback,
                SlotState::Failed => return None,
            };
            let scheduled = instance == Instance::Primary && t_s >= self.faults_from_s;
            let result = match self.active_mut() {
                None => return None,
                Some(_) if scheduled => Err(Fault::injected(Arc::clone(&self.primary_id))),
                Some(b) => f(b),
            };
            let fault = match result {
                Ok(r) => return Some(r),
                Err(fault) => fault,
            };
            self.faults[instance as usize] = Some(fault);
            let slot = self.id;
            if instance == Instance::Primary && self.fallback.is_some() {
                events.push(t_s, Event::PluginFault { slot });
                self.state = SlotState::Fallback;
            } else {
                events.push(t_s, Event::PluginFailed { slot, instance });
                self.state = SlotState::Failed;
                return None;
            }
        }
    }
}

/// A slot names itself and its plugins, and tells its faults, whatever slot id it is asked
/// about.
impl<B> EventNames for Slot<B> {
    fn slot_role(&self, _: SlotId) -> &str {
        &self.role
    }

    fn plugin_id(&self, _: SlotId, instance: Instance) -> &str {
        Slot::plugin_id(self, instance)
    }

    fn write_fault_reason(
        &self,
        _: SlotId,
        instance: Instance,
        f: &mut fmt::Formatter<'_>,
    ) -> fmt::Result {
        match self.fault(instance) {
            Some(fault) => write!(f, "{}", fault.reason()),
            None => Ok(()),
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
        let mut s = Slot::new(SlotId::Allocation, "allocation", "a.primary", 1)
            .with_fallback("a.backup", 2);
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
        assert_eq!(
            ev,
            [Event::PluginFault {
                slot: SlotId::Allocation
            }
            .at(1.0)]
        );
        assert_eq!(
            ev[0].event.detail(&s),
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
        let slot = SlotId::VelocityRegulator;
        let mut s = Slot::new(slot, "regulator.velocity", "r", ());
        assert_eq!(
            s.call(0.0, &mut events, |_| Err::<(), _>(non_finite("force"))),
            None
        );
        assert_eq!(s.state(), SlotState::Failed);
        assert_eq!(s.call(0.1, &mut events, |_| Ok(())), None);
        let ev: Vec<_> = events.drain().collect();
        let failed = Event::PluginFailed {
            slot,
            instance: Instance::Primary,
        };
        assert_eq!(ev, [failed.at(0.0)]);
        assert_eq!(
            failed.detail(&s),
            "regulator.velocity: `r` faulted (non-finite force from step); no fallback left"
        );
    }

    #[test]
    fn a_scheduled_fault_fires_at_its_time() {
        let mut events = EventLog::with_capacity(8);
        let mut s = Slot::new(SlotId::Allocation, "allocation", "p", 1).with_fallback("f", 2);
        s.schedule_fault(10.0);
        assert_eq!(s.call(9.9, &mut events, |b| Ok(*b)), Some(1));
        assert_eq!(s.call(10.0, &mut events, |b| Ok(*b)), Some(2));
        let f = s.last_fault().expect("the injected fault");
        assert_eq!((&*f.plugin_id, &f.cause), ("p", &FaultCause::Injected));
        let detail = events.drain().next().map(|e| e.event.detail(&s));
        assert_eq!(
            detail.as_deref(),
            Some("allocation: `p` faulted (injected plugin fault (simulation)); fallback `f` takes over")
        );
    }
}
