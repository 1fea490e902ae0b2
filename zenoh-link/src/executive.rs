//! The executive's side of the link: a [`VehicleIo`] for a vehicle on the other end.

use crate::node::{queue, Arrival, LinkOptions, Node, Publisher};
use crate::timing::{Histogram, TickTimer};
use crate::LinkError;
use seahelm_link::inbox::Inbox;
use seahelm_link::readings::{self, Effector, Epoch};
use seahelm_link::topics::Topic;
use seahelm_plugin_api::link::LinkEvent;
use seahelm_vehicle_io::{LinkReport, SensorReadings, Truth, VehicleIo, VehicleIoError};
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Whose clock the flight ticks on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clocking {
    /// The executive's monotonic clock: tick k at t0 + k·period.
    RealTime,
    /// The vehicle's `/clock`: tick t starts when the vehicle has published time t, and the
    /// vehicle advances only when it has the tick's commands.
    Lockstep,
}

/// In real time, a simulator's true state older than this is no longer known, s.
const TRUTH_STALE_S: f64 = 0.5;

/// The ROS node name of the executive.
pub const NODE: &str = "seahelm";

/// A vehicle on the link, as the flight sees it.
pub struct LinkedVehicle {
    node: Node,
    rx: Receiver<Arrival>,
    inbox: Inbox,
    command: Publisher,
    effectors: Vec<Effector>,
    clocking: Clocking,
    link_timeout: Duration,
    timer: TickTimer,
    last_arrival: Instant,
    /// Real time: how long the vehicle had been silent at the last `sense`, s.
    silent_s: f64,
    /// Real time: when a simulator's true state last arrived, and whether it was recent at
    /// the last `sense` (a true state from before the vehicle went silent is not its state).
    truth_at: Option<Instant>,
    truth_fresh: bool,
    epoch_fixed: bool,
    /// Lockstep: when the last commands left, and how long the vehicle took to answer them
    /// with its next tick.
    commands_sent_at: Option<Instant>,
    round_trip: Histogram,
    /// The helm's reports (`‹p›/helm/state`, `‹p›/helm/events`) and the state last sent:
    /// sent again when it changes, and once a second of mission time.
    helm: HelmPublishers,
    /// Where warnings go: the executive's log, or a link plugin's host log.
    warn: Box<dyn Fn(&str) + Send>,
}

struct HelmPublishers {
    state: Publisher,
    events: Publisher,
    behaviour: String,
    emergency: bool,
    sent_at_s: Option<f64>,
}

/// Mission time between two helm states when nothing changes, s.
const HELM_STATE_PERIOD_S: f64 = 1.0;

fn unix_now_ns() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as i64)
}

impl LinkedVehicle {
    /// Joins the link and waits up to `startup` for the vehicle: in lockstep its first
    /// `/clock`; in real time a valid sample on every topic of `required` (the pre-dive check:
    /// fresh readings from every sensor the mission relies on). A vehicle silent for
    /// `link_timeout` during the flight is lost. In real time a shorter silence is reported
    /// by [`VehicleIo::silent_s`], for the mission's `link` health check to act on while the
    /// flight goes on.
    pub fn connect(
        options: &LinkOptions,
        clocking: Clocking,
        effectors: Vec<Effector>,
        required: &[Topic],
        startup: Duration,
        link_timeout: Duration,
    ) -> Result<LinkedVehicle, LinkError> {
        let mut node = Node::open(options, NODE)?;
        let (tx, rx) = queue();
        let command =
            node.publisher(Topic::EffectorCommand, clocking == Clocking::Lockstep, true)?;
        // Reports for whoever listens: never waited for, in either clocking.
        let helm = HelmPublishers {
            state: node.publisher(Topic::HelmState, false, true)?,
            events: node.publisher(Topic::HelmEvents, false, true)?,
            behaviour: String::new(),
            emergency: false,
            sent_at_s: None,
        };
        node.subscribe(&Topic::FROM_VEHICLE, &tx)?;
        let epoch = Epoch {
            zero_ns: if clocking == Clocking::Lockstep {
                0
            } else {
                unix_now_ns()
            },
        };
        let mut v = LinkedVehicle {
            node,
            rx,
            inbox: Inbox::new(epoch, effectors.clone()),
            command,
            effectors,
            clocking,
            link_timeout,
            timer: TickTimer::new(),
            last_arrival: Instant::now(),
            silent_s: 0.0,
            truth_at: None,
            truth_fresh: false,
            epoch_fixed: clocking == Clocking::Lockstep,
            commands_sent_at: None,
            round_trip: Histogram::new(),
            helm,
            warn: Box::new(|m: &str| tracing::warn!("{m}")),
        };
        let started = Instant::now();
        let deadline = started + startup;
        loop {
            let ready = match clocking {
                Clocking::Lockstep => v.inbox.clock_s().is_some(),
                Clocking::RealTime => required.iter().all(|&t| v.inbox.has_reported(t)),
            };
            if ready {
                break;
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match v.rx.recv_timeout(left) {
                Ok(a) => v
                    .inbox
                    .receive(a.topic, &a.payload, a.attachment.as_deref(), 0.0),
                Err(_) if clocking == Clocking::RealTime && v.inbox.received() > 0 => {
                    return Err(LinkError::MissingReadings {
                        endpoint: options.endpoint.to_string(),
                        timeout_s: startup.as_secs_f64(),
                        missing: required
                            .iter()
                            .filter(|&&t| !v.inbox.has_reported(t))
                            .map(|t| t.name(&options.prefix))
                            .collect(),
                    })
                }
                Err(_) => {
                    return Err(LinkError::NoPeer {
                        what: match clocking {
                            Clocking::Lockstep => "vehicle publishing /clock",
                            Clocking::RealTime => "vehicle publishing",
                        },
                        endpoint: options.endpoint.to_string(),
                        timeout_s: startup.as_secs_f64(),
                    })
                }
            }
        }
        v.last_arrival = Instant::now();
        Ok(v)
    }

    fn take(&mut self, a: Arrival, t_s: f64) {
        self.inbox
            .receive(a.topic, &a.payload, a.attachment.as_deref(), t_s);
        self.last_arrival = Instant::now();
        if a.topic == Topic::Truth {
            self.truth_at = Some(self.last_arrival);
        }
    }

    fn lost(&self, what: &str) -> VehicleIoError {
        VehicleIoError::Lost(format!(
            "{what} for {:.1} s on {}",
            self.last_arrival.elapsed().as_secs_f64(),
            self.node.options.endpoint
        ))
    }
}

impl VehicleIo for LinkedVehicle {
    fn sense(&mut self, t_s: f64) -> Result<SensorReadings, VehicleIoError> {
        match self.clocking {
            Clocking::RealTime => {
                self.timer.start_tick(t_s);
                if !self.epoch_fixed {
                    // Mission time 0 is this first tick. What came during the wait served the
                    // pre-dive check; the first tick takes only what arrives from now on (the
                    // actuator feedback and the leak detector keep their last report).
                    self.inbox.set_epoch(Epoch {
                        zero_ns: unix_now_ns() - (t_s * 1e9) as i64,
                    });
                    self.inbox.take_readings(t_s);
                    self.epoch_fixed = true;
                }
                while let Ok(a) = self.rx.try_recv() {
                    self.take(a, t_s);
                }
                let silent = self.last_arrival.elapsed();
                if silent > self.link_timeout {
                    return Err(self.lost("nothing from the vehicle"));
                }
                self.silent_s = silent.as_secs_f64();
                self.truth_fresh = self
                    .truth_at
                    .is_some_and(|at| at.elapsed() < Duration::from_secs_f64(TRUTH_STALE_S));
            }
            Clocking::Lockstep => self.await_clock(t_s)?,
        }
        for d in self.inbox.new_drops() {
            (self.warn)(&format!(
                "link: dropped a message from the vehicle ({}); such drops are counted in summary.json and not logged again",
                d.name()
            ));
        }
        Ok(self.inbox.take_readings(t_s))
    }

    fn actuate(&mut self, t_s: f64, commands: &[f64]) -> Result<(), VehicleIoError> {
        let epoch = self.inbox.epoch();
        let m = readings::joint_state(&self.effectors, commands, t_s, &epoch)
            .map_err(|e| VehicleIoError::Refused(e.to_string()))?;
        self.command
            .put(&m)
            .map_err(|e| VehicleIoError::Lost(format!("cannot send the commands: {e}")))?;
        self.timer.commands_sent();
        self.commands_sent_at = Some(Instant::now());
        Ok(())
    }

    /// Real time: waits for the tick's due time. Lockstep: waits for the vehicle to publish
    /// the tick (its readings, its true state, then `/clock`), so that the true state after
    /// the step is known when this returns, as it is in-process.
    fn advance(&mut self, t_s: f64) -> Result<(), VehicleIoError> {
        match self.clocking {
            Clocking::RealTime => {
                if let Some(w) = self.timer.wait_until(t_s) {
                    (self.warn)(&w);
                }
                Ok(())
            }
            Clocking::Lockstep => self.await_clock(t_s),
        }
    }

    fn truth(&self) -> Option<Truth> {
        match self.clocking {
            Clocking::Lockstep => self.inbox.truth(),
            Clocking::RealTime => self.inbox.truth().filter(|_| self.truth_fresh),
        }
    }

    fn silent_s(&self) -> f64 {
        self.silent_s
    }

    fn link_report(&self) -> Option<LinkReport> {
        Some(self.measured())
    }
}

impl LinkedVehicle {
    /// Publishes what the helm is doing after the tick at `t_s` ([`VehicleIo::report`]'s
    /// job, in the plugin ABI's words): the events of the tick on `‹p›/helm/events`, and the
    /// state on `‹p›/helm/state` when it changes and once a second of mission time.
    pub fn report_helm(
        &mut self,
        t_s: f64,
        behaviour: &str,
        emergency: bool,
        events: &[LinkEvent],
    ) {
        let epoch = self.inbox.epoch();
        let h = &mut self.helm;
        // A report that cannot go out is the operator's loss, never the flight's.
        if !events.is_empty() {
            if let Ok(m) = readings::events_message(events, &epoch) {
                let _ = h.events.put(&m);
            }
        }
        let changed = behaviour != h.behaviour || emergency != h.emergency;
        let due = h
            .sent_at_s
            .is_none_or(|at| t_s - at >= HELM_STATE_PERIOD_S - 1e-9);
        if changed || due {
            if let Ok(m) = readings::helm_state_message(behaviour, emergency, t_s, &epoch) {
                let _ = h.state.put(&m);
            }
            if changed {
                h.behaviour.clear();
                h.behaviour.push_str(behaviour);
                h.emergency = emergency;
            }
            h.sent_at_s = Some(t_s);
        }
    }

    /// Sends the link's warnings (a dropped message's kind, an overrun) to `sink` instead of
    /// this crate's `tracing` (a link plugin's own `tracing` never reaches the executive).
    pub fn warn_with(&mut self, sink: Box<dyn Fn(&str) + Send>) {
        self.warn = sink;
    }

    /// What the link measured over the flight.
    pub fn measured(&self) -> LinkReport {
        let mut dropped: std::collections::BTreeMap<String, u64> = self
            .inbox
            .dropped()
            .filter(|&(_, n)| n > 0)
            .map(|(d, n)| (d.name().to_string(), n))
            .collect();
        let full = self.node.overflow.load(Ordering::Relaxed);
        if full > 0 {
            dropped.insert("queue_full".to_string(), full);
        }
        LinkReport {
            endpoint: self.node.options.endpoint.to_string(),
            clock: match self.clocking {
                Clocking::RealTime => "real_time",
                Clocking::Lockstep => "lockstep",
            }
            .to_string(),
            received: self.inbox.received(),
            dropped,
            timing: (self.clocking == Clocking::RealTime).then(|| self.timer.report()),
            round_trip: (self.clocking == Clocking::Lockstep)
                .then(|| self.round_trip.distribution()),
        }
    }
}

impl LinkedVehicle {
    /// Takes what arrives until the vehicle's `/clock` reaches `t_s`; everything the vehicle
    /// published for that tick came before it.
    fn await_clock(&mut self, t_s: f64) -> Result<(), VehicleIoError> {
        loop {
            while let Ok(a) = self.rx.try_recv() {
                self.take(a, t_s);
            }
            // The vehicle's clock and the tick counter agree to well under a microsecond.
            if self.inbox.clock_s().is_some_and(|c| c + 1e-6 >= t_s) {
                if let Some(sent) = self.commands_sent_at.take() {
                    self.round_trip.add(sent.elapsed().as_secs_f64());
                }
                return Ok(());
            }
            let left = self
                .link_timeout
                .saturating_sub(self.last_arrival.elapsed());
            match self.rx.recv_timeout(left) {
                Ok(a) => self.take(a, t_s),
                Err(RecvTimeoutError::Timeout | RecvTimeoutError::Disconnected) => {
                    return Err(self.lost("no /clock from the vehicle"))
                }
            }
        }
    }
}
