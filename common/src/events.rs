//! The one vocabulary of mission events: source switches, fixes, plugin and actuator faults,
//! countermeasures, behaviour changes, the end of a flight.
//!
//! An [`Event`] is a value with typed fields, `Copy`, and pushing one allocates nothing: the
//! navigation, the helm, the chain and the flight raise them on the tick path as they are.
//! Names (a node's path, a health check's, a plugin's id) and the text of a fault are not in
//! the event; they are known to whoever owns them, through [`EventNames`]. An event becomes
//! text once, at the edge, in one place: [`Event::kind`] is its stable machine-readable name
//! and [`Event::detail`] its human-readable detail, written to `summary.json` and telemetry
//! as an [`EventRecord`] `{t, kind, detail}`.
//!
//! [`EventLog`] is reserved once at start-up and drained by the flight every tick, so
//! pushing an event does not grow the buffer in the steady state. When the buffer is full the
//! event is dropped and counted, never silently lost.

use seahelm_plugin_api::NavSource;
use std::fmt;

/// A node of the mission's behaviour tree, by its id (its index in the helm's node table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct NodeId(pub u32);

/// A health check, by its index in the mission's `health` list.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CheckId(pub u32);

/// A plugin slot of the tick chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SlotId {
    /// A guidance mode, by its index in the mission's mode table.
    Mode(usize),
    VelocityRegulator,
    OrientationRegulator,
    /// A reactive avoidance strategy, by its index in the chain's reactive list.
    Reactive(usize),
    /// A deliberative avoidance strategy, by its index in the chain's deliberative list.
    Deliberative(usize),
    Allocation,
    /// An effector model, by the effector's index in vehicle-file order.
    Effector(usize),
}

/// Which instance of a slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Instance {
    /// The configured plugin.
    Primary,
    /// The plugin that takes over when the primary faults.
    Fallback,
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
}

/// A health check's countermeasure, mildest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Countermeasure {
    Warn,
    Skip,
    Abort,
    Emergency,
}

impl Countermeasure {
    /// The spelling of the mission file.
    pub fn name(self) -> &'static str {
        match self {
            Countermeasure::Warn => "warn",
            Countermeasure::Skip => "skip",
            Countermeasure::Abort => "abort",
            Countermeasure::Emergency => "emergency",
        }
    }
}

/// Why the abort branch started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AbortReason {
    /// A health check's `abort` countermeasure.
    Countermeasure,
    /// The mission tree failed.
    MissionFailed,
    /// A recommended path was rejected with the `abort` policy.
    RecommendationRejected,
}

/// What the helm does instead of a rejected recommended path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rejection {
    /// The active behaviour is skipped.
    SkipBehaviour,
    /// The abort branch starts.
    Abort,
}

/// How a detour ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DetourEnd {
    /// Its last point was reached.
    Flown,
    /// A `skip` countermeasure dropped it with the behaviour it interrupted.
    Skipped,
}

/// Which fix the navigation's complementary filter (5) fused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixKind {
    Gps,
    Usbl,
}

/// What the actuator fault detection concludes about one actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Diagnosis {
    /// Follows its reference model.
    Healthy,
    /// Isolated; not following its command and still moving.
    Unresponsive,
    /// Isolated; holding still at its neutral input: no force.
    Dead,
    /// Isolated; holding still at this input (rad for a control surface, rad/s for a
    /// thruster): it still produces h(u).
    Stuck(f64),
}

impl Diagnosis {
    /// Stable name for events and `summary.json`.
    pub fn name(&self) -> &'static str {
        match self {
            Diagnosis::Healthy => "healthy",
            Diagnosis::Unresponsive => "unresponsive",
            Diagnosis::Dead => "dead",
            Diagnosis::Stuck(_) => "stuck",
        }
    }
}

/// The stable name of a navigation source, as telemetry and events write it.
pub fn nav_source_name(s: NavSource) -> &'static str {
    match s {
        NavSource::Ins => "ins",
        NavSource::DeadReckoningDvl => "dead_reckoning_dvl",
        NavSource::DeadReckoningModel => "dead_reckoning_model",
        NavSource::Invalid => "invalid",
    }
}

/// How much an event matters to an operator ([`Event::severity`]), lowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub enum Severity {
    #[default]
    Info,
    Warning,
    Error,
}

/// Something that happened during a flight. Mission time is kept beside it, in
/// [`TimedEvent`]. Each variant's doc gives its [`Event::kind`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    // ---- the helm's behaviour tree
    /// `behaviour_started`.
    BehaviourStarted { node: NodeId },
    /// `behaviour_ended`.
    BehaviourEnded { node: NodeId, status: EndStatus },
    /// `behaviour_timeout`: the behaviour's own timeout of (1) expired; it ends counted as
    /// `counted_as` (success or failure, the behaviour's `on_timeout`).
    BehaviourTimeout { node: NodeId, counted_as: EndStatus },
    /// `behaviour_skipped`: a countermeasure or a rejected recommendation skipped it.
    BehaviourSkipped { node: NodeId },
    /// `timeout_expired`: a `timeout` decorator halted its child after `after_s`, s.
    TimeoutExpired { node: NodeId, after_s: f64 },
    /// `retry`: a `retry` decorator starts attempt number `attempt` (from 2).
    Retry { node: NodeId, attempt: u32 },
    /// `mission_completed`: the mission tree succeeded.
    MissionCompleted,
    /// `mission_failed`: the mission tree failed (the abort branch follows). `node` is where
    /// the failure began: the condition or behaviour that failed, or the decorator or
    /// control node that made a failure of its children's outcome (an `invert` whose child
    /// succeeded, a `timeout` that expired).
    MissionFailed { node: NodeId },
    /// `abort_started`.
    AbortStarted { reason: AbortReason },
    /// `abort_finished`: the abort branch ended with `status` (success, or failure: the
    /// emergency follows).
    AbortFinished { status: EndStatus },
    /// `emergency`: the vehicle file's emergency actuator commands drive the vehicle,
    /// bypassing the chain.
    Emergency,
    // ---- health checks
    /// `health_tripped`: the check tripped and takes `countermeasure`.
    HealthTripped {
        check: CheckId,
        countermeasure: Countermeasure,
    },
    /// `health_escalated`: a tripped check escalated to `countermeasure`.
    HealthEscalated {
        check: CheckId,
        countermeasure: Countermeasure,
    },
    /// `health_cleared`.
    HealthCleared { check: CheckId },
    /// `warning`: a check's `warn` countermeasure.
    Warning { check: CheckId },
    // ---- recommendations (Sec. 4.2)
    /// `recommendation_accepted`: a deliberative strategy's path of `points` points is flown.
    RecommendationAccepted { points: u32 },
    /// `recommendation_rejected`.
    RecommendationRejected { then: Rejection },
    /// `detour_completed`: the detour ended; the interrupted behaviour resumes (or, when
    /// skipped, the next one starts).
    DetourCompleted { end: DetourEnd },
    /// `events_dropped`: `count` events were lost because their log was full when they came.
    /// The helm's queue loses its oldest events and reports ahead of the oldest still queued;
    /// the chain's per-tick log loses the last events of a tick and reports after them.
    EventsDropped { count: u64 },
    // ---- navigation (Sec. 4.1)
    /// `nav_source`: the source of the solution changed.
    NavSourceChanged { from: NavSource, to: NavSource },
    /// `nav_fix`: a fix was fused with (5); `innovation_m` = p_fix − p̂_dr, [north, east] m.
    NavFix {
        fix: FixKind,
        innovation_m: [f64; 2],
    },
    // ---- the chain's plugin slots
    /// `plugin_fault`: the slot's primary faulted and its fallback takes over.
    PluginFault { slot: SlotId },
    /// `plugin_failed`: `instance` of the slot faulted and no instance is left.
    PluginFailed { slot: SlotId, instance: Instance },
    // ---- actuator fault detection (chain/src/fdi.rs)
    /// `actuator_fault`: effector `effector` (vehicle-file order) was isolated at
    /// `isolated_at_s`, s, or its diagnosis changed class. `residual` is the last
    /// u_measured − u_ref and a stuck input is in `diagnosis`, both in the effector's input
    /// unit: rad/s for a `thruster`, rad otherwise (printed in degrees). `compensated`: a
    /// stuck actuator's force is subtracted from the demand (`compensate_stuck`).
    /// `reported`: the effector's own health monitor reported the failure (else the
    /// residual of the fault detection found it).
    ActuatorFault {
        effector: usize,
        isolated_at_s: f64,
        diagnosis: Diagnosis,
        residual: f64,
        thruster: bool,
        compensated: bool,
        reported: bool,
    },
    // ---- the end of a flight
    /// `emergency_surfaced`: at the surface `after_s`, s, after the emergency.
    EmergencySurfaced { after_s: f64 },
    /// `emergency_not_surfaced`: still at `depth_m`, m (NaN: no depth reading), when the
    /// emergency commands reached their limit of `limit_s`, s.
    EmergencyNotSurfaced { depth_m: f64, limit_s: f64 },
    /// `time_limit`: the flight stopped at its hard limit of `limit_s`, s, before the mission
    /// ended.
    TimeLimit { limit_s: f64 },
    /// `vehicle_io`: the vehicle refused the commands or was lost; the error is the one the
    /// vehicle gave ([`EventNames::write_vehicle_error`]).
    VehicleIo,
    /// `interrupted`: SIGINT or SIGTERM ended the flight at a tick boundary.
    Interrupted,
    /// `telemetry_error`: writing telemetry failed and recording stopped
    /// ([`EventNames::write_telemetry_error`]).
    TelemetryError,
    /// `telemetry_dropped`: `records` telemetry records were dropped because the queue was
    /// full (real time only).
    TelemetryDropped { records: u64 },
}

impl Event {
    /// The stable machine-readable name, snake_case, as `summary.json` and telemetry write it.
    pub fn kind(&self) -> &'static str {
        match self {
            Event::BehaviourStarted { .. } => "behaviour_started",
            Event::BehaviourEnded { .. } => "behaviour_ended",
            Event::BehaviourTimeout { .. } => "behaviour_timeout",
            Event::BehaviourSkipped { .. } => "behaviour_skipped",
            Event::TimeoutExpired { .. } => "timeout_expired",
            Event::Retry { .. } => "retry",
            Event::MissionCompleted => "mission_completed",
            Event::MissionFailed { .. } => "mission_failed",
            Event::AbortStarted { .. } => "abort_started",
            Event::AbortFinished { .. } => "abort_finished",
            Event::Emergency => "emergency",
            Event::HealthTripped { .. } => "health_tripped",
            Event::HealthEscalated { .. } => "health_escalated",
            Event::HealthCleared { .. } => "health_cleared",
            Event::Warning { .. } => "warning",
            Event::RecommendationAccepted { .. } => "recommendation_accepted",
            Event::RecommendationRejected { .. } => "recommendation_rejected",
            Event::DetourCompleted { .. } => "detour_completed",
            Event::EventsDropped { .. } => "events_dropped",
            Event::NavSourceChanged { .. } => "nav_source",
            Event::NavFix { .. } => "nav_fix",
            Event::PluginFault { .. } => "plugin_fault",
            Event::PluginFailed { .. } => "plugin_failed",
            Event::ActuatorFault { .. } => "actuator_fault",
            Event::EmergencySurfaced { .. } => "emergency_surfaced",
            Event::EmergencyNotSurfaced { .. } => "emergency_not_surfaced",
            Event::TimeLimit { .. } => "time_limit",
            Event::VehicleIo => "vehicle_io",
            Event::Interrupted => "interrupted",
            Event::TelemetryError => "telemetry_error",
            Event::TelemetryDropped { .. } => "telemetry_dropped",
        }
    }

    /// How much this event matters to an operator: [`Severity::Error`] where the vehicle or
    /// the mission is lost or unsafe, [`Severity::Warning`] where something went wrong and
    /// was handled, [`Severity::Info`] for the rest. Exhaustive: a new event decides its own.
    pub fn severity(&self) -> Severity {
        match self {
            Event::MissionFailed { .. }
            | Event::Emergency
            | Event::EmergencyNotSurfaced { .. }
            | Event::PluginFailed { .. }
            | Event::VehicleIo
            | Event::TelemetryError => Severity::Error,
            Event::BehaviourTimeout { .. }
            | Event::BehaviourSkipped { .. }
            | Event::TimeoutExpired { .. }
            | Event::AbortStarted { .. }
            | Event::HealthTripped { .. }
            | Event::HealthEscalated { .. }
            | Event::Warning { .. }
            | Event::RecommendationRejected { .. }
            | Event::EventsDropped { .. }
            | Event::PluginFault { .. }
            | Event::ActuatorFault { .. }
            | Event::TimeLimit { .. }
            | Event::Interrupted
            | Event::TelemetryDropped { .. } => Severity::Warning,
            Event::BehaviourStarted { .. }
            | Event::BehaviourEnded { .. }
            | Event::Retry { .. }
            | Event::MissionCompleted
            | Event::AbortFinished { .. }
            | Event::HealthCleared { .. }
            | Event::RecommendationAccepted { .. }
            | Event::DetourCompleted { .. }
            | Event::NavSourceChanged { .. }
            | Event::NavFix { .. }
            | Event::EmergencySurfaced { .. } => Severity::Info,
        }
    }

    /// The human-readable detail, with the names `names` knows (allocates: call off the tick
    /// path).
    pub fn detail(&self, names: &dyn EventNames) -> String {
        Detail { event: self, names }.to_string()
    }

    /// This event at mission time `t`, s.
    pub fn at(self, t: f64) -> TimedEvent {
        TimedEvent { t, event: self }
    }
}

/// What an event's text needs that the event does not carry: the names of what it is about
/// and the faults and errors their owners keep. The helm knows nodes and checks, the chain its
/// slots and effectors, the flight the vehicle's error; the flight answers for all of them. A
/// provider answers the default (an empty name, nothing written) for what it does not know.
pub trait EventNames {
    /// A node's full path, e.g. `tree/AS5M062/survey/leg 3`.
    fn node_path(&self, _node: NodeId) -> &str {
        ""
    }
    /// A health check's name.
    fn check_name(&self, _check: CheckId) -> &str {
        ""
    }
    /// An effector's name (vehicle-file order).
    fn effector_name(&self, _effector: usize) -> &str {
        "?"
    }
    /// What a slot does: `allocation`, `guidance.horizontal`, `effector.propeller`, ...
    fn slot_role(&self, _slot: SlotId) -> &str {
        ""
    }
    /// The id of the plugin of `instance` in `slot`.
    fn plugin_id(&self, _slot: SlotId, _instance: Instance) -> &str {
        ""
    }
    /// Writes why `instance` of `slot` faulted, without the plugin id.
    fn write_fault_reason(
        &self,
        _slot: SlotId,
        _instance: Instance,
        _f: &mut fmt::Formatter<'_>,
    ) -> fmt::Result {
        Ok(())
    }
    /// Writes the error the vehicle gave when it refused the commands or was lost.
    fn write_vehicle_error(&self, _f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Ok(())
    }
    /// Writes the error that stopped the telemetry recording.
    fn write_telemetry_error(&self, _f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Ok(())
    }
}

/// Names nothing: every name is the default.
pub struct NoNames;

impl EventNames for NoNames {}

/// [`Event::detail`], written into a formatter.
struct Detail<'a> {
    event: &'a Event,
    names: &'a dyn EventNames,
}

impl fmt::Display for Detail<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.names;
        let node = |id| n.node_path(id);
        let check = |id| n.check_name(id);
        let success = |s: EndStatus| s == EndStatus::Success;
        match *self.event {
            Event::BehaviourStarted { node: id } | Event::BehaviourSkipped { node: id } => {
                f.write_str(node(id))
            }
            Event::BehaviourEnded { node: id, status } => {
                write!(f, "{}: {}", node(id), status.name())
            }
            Event::BehaviourTimeout {
                node: id,
                counted_as,
            } => write!(
                f,
                "{}: timeout expired, counted as {}",
                node(id),
                if success(counted_as) {
                    "success"
                } else {
                    "failure"
                }
            ),
            Event::TimeoutExpired { node: id, after_s } => {
                write!(f, "{}: {after_s} s elapsed, child halted", node(id))
            }
            Event::Retry { node: id, attempt } => write!(f, "{}: attempt {attempt}", node(id)),
            Event::MissionFailed { node: id } => write!(f, "failed at {}", node(id)),
            Event::MissionCompleted | Event::Emergency => Ok(()),
            Event::AbortStarted { reason } => write!(
                f,
                "abort branch started ({})",
                match reason {
                    AbortReason::Countermeasure => "countermeasure",
                    AbortReason::MissionFailed => "mission tree failed",
                    AbortReason::RecommendationRejected => "recommendation rejected",
                }
            ),
            Event::AbortFinished { status } => f.write_str(if success(status) {
                "abort branch succeeded"
            } else {
                "abort branch failed: emergency"
            }),
            Event::HealthTripped {
                check: c,
                countermeasure,
            } => write!(
                f,
                "{}: tripped, countermeasure {}",
                check(c),
                countermeasure.name()
            ),
            Event::HealthEscalated {
                check: c,
                countermeasure,
            } => write!(f, "{}: escalated to {}", check(c), countermeasure.name()),
            Event::HealthCleared { check: c } | Event::Warning { check: c } => {
                f.write_str(check(c))
            }
            Event::RecommendationAccepted { points } => {
                write!(f, "detour of {points} points accepted")
            }
            Event::RecommendationRejected { then } => write!(
                f,
                "recommended path rejected: {}",
                match then {
                    Rejection::Abort => "abort",
                    Rejection::SkipBehaviour => "skip behaviour",
                }
            ),
            Event::DetourCompleted { .. } => Ok(()),
            Event::EventsDropped { count } => {
                write!(f, "{count} events lost: the event log was full")
            }
            Event::NavSourceChanged { from, to } => {
                write!(f, "{} → {}", nav_source_name(from), nav_source_name(to))
            }
            Event::NavFix { fix, innovation_m } => write!(
                f,
                "{fix:?} fix fused with (5): innovation {:.1} m north, {:.1} m east",
                innovation_m[0], innovation_m[1]
            ),
            Event::PluginFault { slot } => {
                let primary = n.plugin_id(slot, Instance::Primary);
                write!(f, "{}: `{primary}` faulted (", n.slot_role(slot))?;
                n.write_fault_reason(slot, Instance::Primary, f)?;
                let fallback = n.plugin_id(slot, Instance::Fallback);
                write!(f, "); fallback `{fallback}` takes over")
            }
            Event::PluginFailed { slot, instance } => {
                let id = n.plugin_id(slot, instance);
                write!(f, "{}: `{id}` faulted (", n.slot_role(slot))?;
                n.write_fault_reason(slot, instance, f)?;
                f.write_str("); no fallback left")
            }
            Event::ActuatorFault {
                effector,
                isolated_at_s,
                diagnosis,
                residual,
                thruster,
                compensated,
                reported,
            } => {
                let shown = |u: f64| if thruster { u } else { u.to_degrees() };
                let unit = if thruster { "rad/s" } else { "deg" };
                let by = if reported {
                    " on its health monitor's report"
                } else {
                    ""
                };
                write!(
                    f,
                    "{} (effector {effector}) isolated at {isolated_at_s:.1} s{by}: ",
                    n.effector_name(effector)
                )?;
                match diagnosis {
                    Diagnosis::Healthy => f.write_str("healthy"),
                    Diagnosis::Unresponsive if reported => {
                        f.write_str("failed, still moving (classified once it holds still)")
                    }
                    Diagnosis::Unresponsive => write!(
                        f,
                        "unresponsive: not following its command (residual {:.1} {unit}), \
                         still moving",
                        shown(residual)
                    ),
                    Diagnosis::Dead => {
                        f.write_str("dead: holding still at its neutral input, no force")
                    }
                    Diagnosis::Stuck(u) => write!(
                        f,
                        "stuck at {:+.1} {unit}; its force is {}",
                        shown(u),
                        if compensated {
                            "subtracted from the demand"
                        } else {
                            "not compensated"
                        }
                    ),
                }
            }
            Event::EmergencySurfaced { after_s } => {
                write!(f, "at the surface {after_s:.0} s after the emergency")
            }
            Event::EmergencyNotSurfaced { depth_m, limit_s } if depth_m.is_nan() => write!(
                f,
                "not known to be at the surface (no depth reading) after {limit_s} s of emergency commands"
            ),
            Event::EmergencyNotSurfaced { depth_m, limit_s } => write!(
                f,
                "still at {depth_m:.1} m after {limit_s} s of emergency commands"
            ),
            Event::TimeLimit { limit_s } => write!(
                f,
                "simulation stopped at {limit_s} s before the mission ended"
            ),
            Event::VehicleIo => n.write_vehicle_error(f),
            Event::Interrupted => {
                f.write_str("stopped by a signal (SIGINT or SIGTERM) before the mission ended")
            }
            Event::TelemetryError => {
                f.write_str("recording stopped: ")?;
                n.write_telemetry_error(f)
            }
            Event::TelemetryDropped { records } => {
                write!(f, "{records} telemetry records dropped (queue full)")
            }
        }
    }
}

/// An event at its mission time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedEvent {
    /// Mission time, s.
    pub t: f64,
    pub event: Event,
}

impl TimedEvent {
    /// The event as `summary.json` and telemetry write it, with the names `names` knows
    /// (allocates: call off the tick path).
    pub fn record(&self, names: &dyn EventNames) -> EventRecord {
        EventRecord {
            t: self.t,
            kind: self.event.kind(),
            severity: self.event.severity(),
            detail: self.event.detail(names),
        }
    }
}

/// One event as written to `summary.json` and to telemetry's `/events`: `{t, kind, detail}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EventRecord {
    /// Mission time, s.
    pub t: f64,
    /// [`Event::kind`].
    pub kind: &'static str,
    /// [`Event::severity`]: the level of the event on telemetry's Foxglove log; not written
    /// to `summary.json`.
    #[serde(skip)]
    pub severity: Severity,
    /// [`Event::detail`].
    pub detail: String,
}

/// A bounded log of events, reserved at start-up; drained by its reader (typically every
/// tick). Beyond its capacity, events are dropped and counted.
#[derive(Debug)]
pub struct EventLog {
    events: Vec<TimedEvent>,
    capacity: usize,
    dropped: u64,
    /// Of `dropped`, how many [`EventLog::take_drop_report`] has reported.
    reported: u64,
}

impl EventLog {
    pub fn with_capacity(capacity: usize) -> EventLog {
        EventLog {
            events: Vec::with_capacity(capacity),
            capacity,
            dropped: 0,
            reported: 0,
        }
    }

    /// Logs `event` at mission time `t`, s. Never allocates.
    pub fn push(&mut self, t: f64, event: Event) {
        if self.events.len() >= self.capacity {
            self.dropped += 1;
            return;
        }
        self.events.push(event.at(t));
    }

    /// Takes the events logged since the last drain, oldest first.
    pub fn drain(&mut self) -> std::vec::Drain<'_, TimedEvent> {
        self.events.drain(..)
    }

    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// Events dropped because the buffer was full.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// An [`Event::EventsDropped`] at mission time `t`, s, when events were dropped since the
    /// last report. Never allocates.
    pub fn take_drop_report(&mut self, t: f64) -> Option<TimedEvent> {
        let count = self.dropped - self.reported;
        self.reported = self.dropped;
        (count > 0).then(|| Event::EventsDropped { count }.at(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn severity_puts_loss_above_handled_faults_above_progress() {
        assert_eq!(Event::MissionCompleted.severity(), Severity::Info);
        assert_eq!(
            Event::NavFix {
                fix: FixKind::Gps,
                innovation_m: [0.0; 2]
            }
            .severity(),
            Severity::Info
        );
        assert_eq!(
            Event::TimeLimit { limit_s: 1.0 }.severity(),
            Severity::Warning
        );
        assert_eq!(Event::Emergency.severity(), Severity::Error);
        assert_eq!(Event::VehicleIo.severity(), Severity::Error);
        assert!(Severity::Error > Severity::Warning && Severity::Warning > Severity::Info);
        let record = Event::Emergency.at(2.0).record(&NoNames);
        assert_eq!(
            (record.kind, record.severity),
            ("emergency", Severity::Error)
        );
    }

    #[test]
    fn overflow_is_counted_not_silent() {
        let mut log = EventLog::with_capacity(2);
        for i in 0..5 {
            log.push(i as f64, Event::Interrupted);
        }
        assert_eq!(log.drain().count(), 2);
        assert_eq!(log.dropped(), 3);
        assert_eq!(
            log.take_drop_report(4.0),
            Some(Event::EventsDropped { count: 3 }.at(4.0))
        );
        assert_eq!(log.take_drop_report(5.0), None, "reported once");
        log.push(9.0, Event::MissionCompleted);
        assert_eq!(log.drain().next().map(|e| e.t), Some(9.0));
    }

    /// One of each variant (kinds must be unique: a reader tells events apart by them).
    fn one_of_each() -> Vec<Event> {
        let node = NodeId(0);
        let check = CheckId(0);
        let slot = SlotId::Allocation;
        vec![
            Event::BehaviourStarted { node },
            Event::BehaviourEnded {
                node,
                status: EndStatus::Halted,
            },
            Event::BehaviourTimeout {
                node,
                counted_as: EndStatus::Success,
            },
            Event::BehaviourSkipped { node },
            Event::TimeoutExpired { node, after_s: 1.0 },
            Event::Retry { node, attempt: 2 },
            Event::MissionCompleted,
            Event::MissionFailed { node },
            Event::AbortStarted {
                reason: AbortReason::Countermeasure,
            },
            Event::AbortFinished {
                status: EndStatus::Success,
            },
            Event::Emergency,
            Event::HealthTripped {
                check,
                countermeasure: Countermeasure::Warn,
            },
            Event::HealthEscalated {
                check,
                countermeasure: Countermeasure::Skip,
            },
            Event::HealthCleared { check },
            Event::Warning { check },
            Event::RecommendationAccepted { points: 3 },
            Event::RecommendationRejected {
                then: Rejection::Abort,
            },
            Event::DetourCompleted {
                end: DetourEnd::Flown,
            },
            Event::EventsDropped { count: 1 },
            Event::NavSourceChanged {
                from: NavSource::Invalid,
                to: NavSource::Ins,
            },
            Event::NavFix {
                fix: FixKind::Gps,
                innovation_m: [0.0; 2],
            },
            Event::PluginFault { slot },
            Event::PluginFailed {
                slot,
                instance: Instance::Primary,
            },
            Event::ActuatorFault {
                effector: 0,
                isolated_at_s: 0.0,
                diagnosis: Diagnosis::Dead,
                residual: 0.0,
                thruster: true,
                compensated: false,
                reported: false,
            },
            Event::EmergencySurfaced { after_s: 1.0 },
            Event::EmergencyNotSurfaced {
                depth_m: 1.0,
                limit_s: 1.0,
            },
            Event::TimeLimit { limit_s: 1.0 },
            Event::VehicleIo,
            Event::Interrupted,
            Event::TelemetryError,
            Event::TelemetryDropped { records: 1 },
        ]
    }

    #[test]
    fn every_kind_is_unique_and_snake_case() {
        let kinds: Vec<&str> = one_of_each().iter().map(Event::kind).collect();
        let unique: std::collections::BTreeSet<&str> = kinds.iter().copied().collect();
        assert_eq!(unique.len(), kinds.len(), "{kinds:?}");
        for k in kinds {
            assert!(
                !k.is_empty() && k.chars().all(|c| c.is_ascii_lowercase() || c == '_'),
                "{k}"
            );
        }
    }

    /// Names for the rendering tests: node 3 is `tree/a/leg`, check 1 is `wet`, the
    /// allocation slot runs `p` with fallback `f`, and the primary faulted with "boom".
    struct Names;

    impl EventNames for Names {
        fn node_path(&self, node: NodeId) -> &str {
            if node == NodeId(3) {
                "tree/a/leg"
            } else {
                ""
            }
        }
        fn check_name(&self, check: CheckId) -> &str {
            if check == CheckId(1) {
                "wet"
            } else {
                ""
            }
        }
        fn effector_name(&self, effector: usize) -> &str {
            ["propeller", "plane"].get(effector).copied().unwrap_or("?")
        }
        fn slot_role(&self, _: SlotId) -> &str {
            "allocation"
        }
        fn plugin_id(&self, _: SlotId, instance: Instance) -> &str {
            match instance {
                Instance::Primary => "p",
                Instance::Fallback => "f",
            }
        }
        fn write_fault_reason(
            &self,
            _: SlotId,
            instance: Instance,
            f: &mut fmt::Formatter<'_>,
        ) -> fmt::Result {
            f.write_str(match instance {
                Instance::Primary => "boom",
                Instance::Fallback => "bang",
            })
        }
        fn write_vehicle_error(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("the vehicle is lost: link down")
        }
    }

    #[test]
    fn details_read_as_the_operator_documentation_quotes_them() {
        let d = |e: Event| e.detail(&Names);
        let leg = NodeId(3);
        let wet = CheckId(1);
        assert_eq!(
            d(Event::BehaviourEnded {
                node: leg,
                status: EndStatus::Halted
            }),
            "tree/a/leg: halted"
        );
        assert_eq!(
            d(Event::BehaviourTimeout {
                node: leg,
                counted_as: EndStatus::Failure
            }),
            "tree/a/leg: timeout expired, counted as failure"
        );
        assert_eq!(
            d(Event::TimeoutExpired {
                node: leg,
                after_s: 90.5
            }),
            "tree/a/leg: 90.5 s elapsed, child halted"
        );
        assert_eq!(
            d(Event::HealthTripped {
                check: wet,
                countermeasure: Countermeasure::Abort
            }),
            "wet: tripped, countermeasure abort"
        );
        assert_eq!(
            d(Event::AbortStarted {
                reason: AbortReason::MissionFailed
            }),
            "abort branch started (mission tree failed)"
        );
        assert_eq!(
            d(Event::AbortFinished {
                status: EndStatus::Failure
            }),
            "abort branch failed: emergency"
        );
        assert_eq!(
            d(Event::NavSourceChanged {
                from: NavSource::DeadReckoningDvl,
                to: NavSource::DeadReckoningModel
            }),
            "dead_reckoning_dvl → dead_reckoning_model"
        );
        assert_eq!(
            d(Event::NavFix {
                fix: FixKind::Usbl,
                innovation_m: [-12.34, 0.07]
            }),
            "Usbl fix fused with (5): innovation -12.3 m north, 0.1 m east"
        );
        assert_eq!(
            d(Event::PluginFault {
                slot: SlotId::Allocation
            }),
            "allocation: `p` faulted (boom); fallback `f` takes over"
        );
        assert_eq!(
            d(Event::PluginFailed {
                slot: SlotId::Allocation,
                instance: Instance::Fallback
            }),
            "allocation: `f` faulted (bang); no fallback left"
        );
        // A plane stuck at 0.2 rad = 11.459°; the residual is not shown for a stuck one.
        assert_eq!(
            d(Event::ActuatorFault {
                effector: 1,
                isolated_at_s: 61.26,
                diagnosis: Diagnosis::Stuck(0.2),
                residual: 0.3,
                thruster: false,
                compensated: true,
                reported: false
            }),
            "plane (effector 1) isolated at 61.3 s: stuck at +11.5 deg; its force is \
             subtracted from the demand"
        );
        assert_eq!(
            d(Event::ActuatorFault {
                effector: 0,
                isolated_at_s: 3.0,
                diagnosis: Diagnosis::Unresponsive,
                residual: -40.04,
                thruster: true,
                compensated: true,
                reported: false
            }),
            "propeller (effector 0) isolated at 3.0 s: unresponsive: not following its \
             command (residual -40.0 rad/s), still moving"
        );
        assert_eq!(
            d(Event::ActuatorFault {
                effector: 1,
                isolated_at_s: 602.0,
                diagnosis: Diagnosis::Unresponsive,
                residual: 0.0,
                thruster: false,
                compensated: true,
                reported: true
            }),
            "plane (effector 1) isolated at 602.0 s on its health monitor's report: failed, \
             still moving (classified once it holds still)"
        );
        assert_eq!(
            d(Event::ActuatorFault {
                effector: 1,
                isolated_at_s: 602.0,
                diagnosis: Diagnosis::Dead,
                residual: 0.0,
                thruster: false,
                compensated: true,
                reported: true
            }),
            "plane (effector 1) isolated at 602.0 s on its health monitor's report: dead: \
             holding still at its neutral input, no force"
        );
        assert_eq!(
            d(Event::EmergencyNotSurfaced {
                depth_m: 41.26,
                limit_s: 10800.0
            }),
            "still at 41.3 m after 10800 s of emergency commands"
        );
        assert_eq!(d(Event::VehicleIo), "the vehicle is lost: link down");
        assert_eq!(d(Event::Emergency), "");
        assert_eq!(
            d(Event::MissionFailed { node: leg }),
            "failed at tree/a/leg"
        );
        let r = Event::Retry {
            node: leg,
            attempt: 2,
        }
        .at(7.5)
        .record(&Names);
        assert_eq!(
            (r.t, r.kind, r.detail.as_str()),
            (7.5, "retry", "tree/a/leg: attempt 2")
        );
    }
}
