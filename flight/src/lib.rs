//! A flight: a mission flown through the vehicle I/O boundary ([`seahelm_vehicle_io`]),
//! whatever vehicle is behind it.
//!
//! The loop, every control period (the paper's Fig. 3):
//! sensors → navigation → helm → (avoidance → guidance → regulators → allocation) → actuators,
//! or, in an emergency, the vehicle file's direct actuator commands; then the vehicle advances
//! to the next control tick. Time is the loop's counter, never a clock: the vehicle side owns
//! the clock. With the built-in simulator the same mission, vehicle, seed and plugins give the
//! same run. Files are written only at the edges: telemetry through its bounded queue, the
//! summary at the end.

pub mod metrics;
pub mod preflight;

use metrics::{Metrics, MetricsAccumulator, MetricsSample};
use seahelm_chain::{Chain, ChainInput, ChainOutput};
use seahelm_common::events::{
    CheckId, Event, EventNames, EventRecord, FixKind, Instance, NodeId, SlotId, TimedEvent,
};
use seahelm_helm::{Helm, HelmInputs, Outcome};
use seahelm_host::PluginLoadError;
use seahelm_mission::{Mission, MissionError};
use seahelm_navigation::Navigator;
use seahelm_plugin_api::{NavState, MAX_EFFECTORS};
use seahelm_telemetry::{
    OnFull, PlannedPath, Telemetry, TelemetryError, TelemetryMeta, TelemetryStats, TickRecord,
    Waypoint, Zone,
};
use seahelm_vehicle::{Vehicle, VehicleError};
use seahelm_vehicle_io::{Truth, VehicleIo, VehicleIoError};
use serde::Serialize;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Control period, s: the rate of the helm and the GNC chain.
pub const CONTROL_PERIOD_S: f64 = 0.1;
/// A vehicle shallower than this is at the surface, m.
pub const SURFACED_DEPTH_M: f64 = 0.5;
/// How long emergency commands may drive the vehicle towards the surface before the run
/// stops anyway, s.
pub const EMERGENCY_LIMIT_S: f64 = 3.0 * 3600.0;
/// Hard stop when neither the mission nor its `simulation.max_time` ends the run, s.
pub const DEFAULT_MAX_TIME_S: f64 = seahelm_mission::fields::simulation::DEFAULT_MAX_TIME_S;

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub mission: PathBuf,
    pub vehicle: Option<PathBuf>,
    /// Extra folders holding `<name>.yaml` vehicle files, searched first.
    pub vehicle_dirs: Vec<PathBuf>,
    /// Folder for telemetry and the summary; nothing is written when `None`.
    pub out: Option<PathBuf>,
    pub seed: u64,
    pub plugin_path: Vec<PathBuf>,
    /// Where every plugin runs unless its slot says otherwise; `None`: the standard
    /// catalogue in-process, every other file isolated.
    pub placement: Option<seahelm_host::Isolation>,
    /// Serves the telemetry live to Foxglove while flying (needs `out`: the live channels are
    /// the MCAP file's).
    pub live: Option<seahelm_telemetry::Live>,
    /// Flies a simulated flight at this many times real time instead of as fast as it can
    /// (to watch it live).
    pub pace: Option<f64>,
    /// The time limit of an isolated call, in time budgets (`None`:
    /// [`seahelm_host::isolate::OVERRUN_FACTOR`]).
    pub overrun_factor: Option<u32>,
    /// Telemetry record period, s (every control tick when ≤ the control period).
    pub telemetry_period_s: f64,
    pub progress: bool,
    /// The vehicle is a simulator, whose time is not real: telemetry waits for queue space
    /// instead of dropping records, and a telemetry write error ends the run as `failed` (the
    /// record is what a simulation is for). On a real-time vehicle a full queue drops records
    /// (counted, and warned in the summary's events) and a write error stops only the
    /// recording: the flight goes on.
    pub simulated: bool,
    /// Set (by a signal handler) to end the flight at the next tick boundary, as
    /// `interrupted`; the summary is still written.
    pub interrupt: Option<&'static AtomicBool>,
}

impl RunOptions {
    pub fn new(mission: impl Into<PathBuf>) -> RunOptions {
        RunOptions {
            mission: mission.into(),
            vehicle: None,
            vehicle_dirs: Vec::new(),
            out: None,
            seed: 1,
            plugin_path: Vec::new(),
            placement: None,
            live: None,
            pace: None,
            overrun_factor: None,
            telemetry_period_s: 1.0,
            progress: false,
            simulated: true,
            interrupt: None,
        }
    }
}

/// Why a run could not start (all exit status 2), or could not write its output.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{}", .0.render())]
    Mission(#[from] MissionError),
    /// The pre-launch checks ([`preflight`]) refused the mission: every error, in order.
    #[error("{}", render_all(.0))]
    Preflight(Vec<MissionError>),
    #[error("{0}")]
    Vehicle(#[from] VehicleError),
    #[error("{0}")]
    Plugin(#[from] PluginLoadError),
    /// The vehicle behind the boundary could not be set up (for the simulator: its world).
    #[error("{0}")]
    VehicleSetup(String),
    #[error("{0}")]
    Telemetry(#[from] TelemetryError),
    #[error("{0}")]
    Config(String),
    #[error("{0}")]
    Build(#[from] seahelm_chain::BuildError),
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// `--out` cannot be used: not a folder, not writable. Found before the flight starts.
    #[error("--out {}: {reason}", path.display())]
    Output { path: PathBuf, reason: String },
    /// Another run holds the lock of the `--out` folder.
    #[error("--out {}: another run is writing into this folder (it holds {})", path.display(), path.join(LOCK_FILE).display())]
    OutputLocked { path: PathBuf },
}

/// Each error in the `FILE:L:C: error: …` form with its snippet, one after the other.
fn render_all(errors: &[MissionError]) -> String {
    errors.iter().map(MissionError::render).collect()
}

/// The lock file of an output folder: a run holds an exclusive `flock` on it while it writes
/// there; the kernel releases it when the run exits, however it exits.
pub const LOCK_FILE: &str = ".seahelm.lock";

/// An output folder, checked and locked for one run.
#[derive(Debug)]
pub struct OutputDir {
    path: PathBuf,
    /// Holds the lock; closing it releases the lock.
    _lock: std::fs::File,
}

impl OutputDir {
    /// Creates `path` if missing, checks that it is a writable folder, and takes its lock.
    pub fn open(path: &Path) -> Result<OutputDir, RunError> {
        let bad = |reason: String| RunError::Output {
            path: path.to_path_buf(),
            reason,
        };
        if path.exists() && !path.is_dir() {
            return Err(bad("exists and is not a folder".into()));
        }
        std::fs::create_dir_all(path).map_err(|e| bad(format!("cannot create the folder: {e}")))?;
        // Creating the lock file is also the check that the folder is writable.
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(path.join(LOCK_FILE))
            .map_err(|e| bad(format!("the folder is not writable: {e}")))?;
        use std::os::fd::AsRawFd;
        // SAFETY: flock on a file descriptor this function owns; no memory is shared.
        let r = unsafe { libc::flock(lock.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        if r != 0 {
            let e = std::io::Error::last_os_error();
            return Err(if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
                RunError::OutputLocked {
                    path: path.to_path_buf(),
                }
            } else {
                bad(format!("cannot lock {LOCK_FILE}: {e}"))
            });
        }
        Ok(OutputDir {
            path: path.to_path_buf(),
            _lock: lock,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// One entry of `behaviours` in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct BehaviourSummary {
    pub name: String,
    pub status: &'static str,
    pub start_s: f64,
    pub end_s: f64,
}

/// One slot of the chain in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct PluginUse {
    pub role: String,
    pub id: String,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    pub mission: String,
    pub vehicle: String,
    /// `completed`, `aborted`, `emergency`, `failed`, or `interrupted` (SIGINT or SIGTERM
    /// ended the flight at a tick boundary).
    pub outcome: &'static str,
    pub seed: u64,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    /// The wall clock when the flight started (mission time 0), UTC, RFC 3339 with
    /// milliseconds (`2026-12-24T03:01:02.500Z`).
    pub started_utc: String,
    /// Mission seconds per wall-clock second: 1 for a real-time flight, the `--speed` of a
    /// paced simulation, `null` for a simulation flown as fast as it goes (its mission time
    /// is no clock time). Mission time t was at wall-clock `started_utc` + t / `clock_rate`.
    pub clock_rate: Option<f64>,
    pub ticks: u64,
    pub behaviours: Vec<BehaviourSummary>,
    pub events: Vec<EventRecord>,
    pub metrics: Metrics,
    pub telemetry: TelemetryStats,
    /// The plugin in each slot of the chain, as `{role, id}`.
    pub plugins: Vec<PluginUse>,
    /// Final true state, for scenario tests: [north, east, depth] m.
    pub final_position_ned_m: [f64; 3],
    /// Actuators the fault detection isolated (gnc/fdi.rs), with their classification.
    pub actuator_faults: Vec<seahelm_chain::FaultReport>,
    /// A flight over a link: what the link received, dropped and measured (docs/LINK.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link: Option<seahelm_vehicle_io::LinkReport>,
}

/// Everything that flies: the plant, navigation, the helm and the chain, advanced one control
/// period at a time by [`Flight::step`]. `fly` wraps it with telemetry and the summary; the
/// benchmarks and the allocation test drive it directly.
pub struct Flight {
    chain: Chain,
    fdi: seahelm_chain::Fdi,
    vehicle: Box<dyn VehicleIo>,
    nav: Navigator,
    helm: Helm,
    n: usize,
    emergency_cmds: [f64; MAX_EFFECTORS],
    last: Option<ChainOutput>,
    last_fix_t: f64,
    /// |innovation| of the last GPS fix the navigation fused, m (NaN: not fused).
    last_fix_innovation_m: f64,
    emergency_since: Option<f64>,
    max_time_s: f64,
    ticks: u64,
    /// Why the vehicle was lost, once it was (the text of the `vehicle_io` event).
    lost: Option<VehicleIoError>,
    /// Origin of {n}.
    origin: seahelm_common::geodesy::GeoPoint,
}

/// What one control period did.
#[derive(Debug, Clone, Copy)]
pub struct TickReport {
    /// Mission time at the start of the period, s.
    pub t: f64,
    pub nav: NavState,
    pub helm: seahelm_helm::HelmOutput,
    pub chain: ChainOutput,
    pub available: [bool; MAX_EFFECTORS],
    /// Measured actuator positions at the start of the period (rad, rad/s).
    pub measured: [f64; MAX_EFFECTORS],
    /// The true state after the period ([`Truth::UNKNOWN`] on a real vehicle).
    pub truth: Truth,
    /// The emergency bypass drove the actuators.
    pub emergency: bool,
}

/// The result of [`Flight::step`].
#[derive(Debug, Clone, Copy)]
// Boxing the report would allocate on every tick; it is returned by value on the stack.
#[allow(clippy::large_enum_variant)]
pub enum Step {
    Flying(TickReport),
    Finished(Outcome),
}

/// How a flight may end besides the mission's own end.
#[derive(Debug, Clone, Default)]
pub struct FlightLimits {
    /// Hard stop, s ([`DEFAULT_MAX_TIME_S`] when `None`).
    pub max_time_s: Option<f64>,
}

impl Flight {
    /// A flight of `mission` on `vehicle` (its model, for the navigation, the fault
    /// detection and the emergency commands) through `chain` (built for them,
    /// [`seahelm_chain::build`]), talking to the vehicle through `io`.
    pub fn new(
        mission: &Mission,
        vehicle: &Vehicle,
        chain: Chain,
        io: Box<dyn VehicleIo>,
        limits: &FlightLimits,
        origin: seahelm_common::geodesy::GeoPoint,
    ) -> Flight {
        let nav = Navigator::new(vehicle, origin);
        let helm = Helm::new(mission);
        let mut emergency_cmds = [0.0; MAX_EFFECTORS];
        for (o, c) in emergency_cmds.iter_mut().zip(vehicle.emergency_commands()) {
            *o = c.unwrap_or(0.0);
        }
        let fdi = seahelm_chain::Fdi::new(
            &vehicle.effectors,
            seahelm_chain::FdiConfig::from(&*vehicle.spec.fault_detection),
        );
        Flight {
            chain,
            fdi,
            vehicle: io,
            nav,
            helm,
            max_time_s: limits.max_time_s.unwrap_or(DEFAULT_MAX_TIME_S),
            n: vehicle.effectors.len(),
            emergency_cmds,
            last: None,
            last_fix_t: f64::NEG_INFINITY,
            last_fix_innovation_m: f64::NAN,
            emergency_since: None,
            ticks: 0,
            lost: None,
            origin,
        }
    }

    /// Origin of {n}, as the navigation uses it.
    pub fn origin(&self) -> seahelm_common::geodesy::GeoPoint {
        self.origin
    }

    /// Tells the vehicle's side the helm's state (the running behaviour, the emergency) and
    /// `events`, the records of the last step's events ([`VehicleIo::report`]).
    pub fn report_to_vehicle(&mut self, events: &[EventRecord]) {
        let behaviour = self.helm.active_path().unwrap_or("");
        let emergency = self.emergency_since.is_some();
        self.vehicle
            .report(self.time(), behaviour, emergency, events);
    }

    pub fn helm(&self) -> &Helm {
        &self.helm
    }

    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The actuator fault detection (gnc/fdi.rs).
    pub fn fdi(&self) -> &seahelm_chain::Fdi {
        &self.fdi
    }

    /// The vehicle's true state, where the vehicle knows it (simulation), else
    /// [`Truth::UNKNOWN`].
    pub fn truth(&self) -> Truth {
        self.vehicle.truth().unwrap_or(Truth::UNKNOWN)
    }

    /// Mission time of the next step, s.
    pub fn time(&self) -> f64 {
        self.ticks as f64 * CONTROL_PERIOD_S
    }

    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// What the link to the vehicle measured, for a vehicle on a link.
    pub fn link_report(&self) -> Option<seahelm_vehicle_io::LinkReport> {
        self.vehicle.link_report()
    }

    pub fn max_time_s(&self) -> f64 {
        self.max_time_s
    }

    /// An event of this flight as `summary.json` and telemetry write it, with the names of
    /// its nodes, checks, slots and effectors (allocates: call off the tick path).
    pub fn record(&self, e: &TimedEvent) -> EventRecord {
        e.record(self)
    }

    /// One control period: sensors → navigation → helm → chain (or the emergency bypass) →
    /// actuators, then the vehicle advances to the next tick. Events go to `on_event` as they
    /// are, typed ([`Flight::record`] prints them); finished behaviours go to `on_behaviour`
    /// (named: this allocates only when one ends).
    pub fn step(
        &mut self,
        on_event: &mut dyn FnMut(TimedEvent),
        on_behaviour: &mut dyn FnMut(BehaviourSummary),
    ) -> Step {
        let t = self.time();
        let readings = match self.vehicle.sense(t) {
            Ok(r) => r,
            Err(e) => return self.vehicle_lost(t, e, on_event),
        };
        let state: NavState = self.nav.update(&readings, t);
        if readings.gps.is_some() {
            self.last_fix_t = t;
            self.last_fix_innovation_m = f64::NAN;
        }
        for e in self.nav.events() {
            if let Event::NavFix {
                fix: FixKind::Gps,
                innovation_m: [n, e],
            } = e.event
            {
                self.last_fix_innovation_m = n.hypot(e);
            }
            on_event(*e);
        }
        // Fault detection on the effectors' health reports and on the measured actuator
        // positions against the commands sent last period (chain/src/fdi.rs); its
        // availability ε_i feeds the helm and the chain.
        let changed = self.fdi.update(
            t,
            &readings.actuator_positions,
            &readings.actuator_health,
            CONTROL_PERIOD_S,
        );
        for i in (0..MAX_EFFECTORS).filter(|i| changed & (1 << i) != 0) {
            on_event(self.fdi.event(i).at(t));
        }
        let available = self.fdi.available();
        let last = self.last;
        let inputs = HelmInputs {
            t,
            nav: state,
            feedback: last
                .map(|o| o.feedback)
                .unwrap_or(seahelm_plugin_api::GuidanceFeedback::NONE),
            depth_sensor_m: readings.depth.map_or(f64::NAN, |d| d.depth_m),
            depth_sensor_valid: readings.depth.is_some_and(|d| d.depth_m.is_finite()),
            actuators_available: available,
            plugin_faulted: last.is_some_and(|o| o.plugin_failed),
            gps_fix_age_s: t - self.last_fix_t,
            gps_fix_innovation_m: self.last_fix_innovation_m,
            leak: readings.leak,
            vehicle_silent_s: self.vehicle.silent_s(),
            recommendation: last.as_ref().and_then(|o| o.recommendation.as_ref()),
        };
        let out = *self.helm.tick(&inputs);
        for e in self.helm.drain_events() {
            on_event(e);
        }
        while let Some(b) = self.helm.pop_behaviour() {
            on_behaviour(BehaviourSummary {
                name: self.helm.node_path(b.node).to_string(),
                status: b.status.name(),
                start_s: b.start_s,
                end_s: b.end_s,
            });
        }
        if let Some(o) = out.outcome {
            if o != Outcome::Emergency {
                return Step::Finished(o);
            }
            // An emergency ends the mission but not the run: the vehicle file's direct
            // actuator commands keep driving it until it is at the surface, so the summary
            // shows where the vehicle ended up.
            let since = *self.emergency_since.get_or_insert(t);
            // At the surface by the vehicle's true depth where it is known (simulation),
            // else by this tick's depth reading: a vehicle that has gone silent, or whose
            // depth sensor has, is not known to be at the surface, and the emergency goes on.
            let depth = self.vehicle.truth().map_or_else(
                || readings.depth.map_or(f64::NAN, |d| d.depth_m),
                |t| t.position_ned_m[2],
            );
            if depth <= SURFACED_DEPTH_M {
                let after_s = t - since;
                on_event(Event::EmergencySurfaced { after_s }.at(t));
                return Step::Finished(o);
            }
            if t - since >= EMERGENCY_LIMIT_S {
                let limit_s = EMERGENCY_LIMIT_S;
                on_event(
                    Event::EmergencyNotSurfaced {
                        depth_m: depth,
                        limit_s,
                    }
                    .at(t),
                );
                return Step::Finished(o);
            }
        }
        if t >= self.max_time_s {
            let limit_s = self.max_time_s;
            on_event(Event::TimeLimit { limit_s }.at(t));
            return Step::Finished(Outcome::Failed);
        }

        let cin = ChainInput {
            nav: state,
            goal: out.goal,
            constraints: out.constraints,
            modes: out.modes.indices(),
            available,
            fixed_inputs: self.fdi.fixed_inputs(),
            dt_s: CONTROL_PERIOD_S,
        };
        let emergency = out.emergency || self.emergency_since.is_some();
        let cout = if emergency {
            self.chain.emergency_output(self.emergency_cmds, &cin)
        } else {
            self.chain.tick(&cin)
        };
        for e in self.chain.events.drain() {
            on_event(e);
        }
        if let Some(e) = self.chain.events.take_drop_report(t) {
            on_event(e);
        }
        self.fdi.commanded(&cout.commands);
        if let Err(e) = self.vehicle.actuate(t, &cout.commands[..self.n]) {
            return self.vehicle_lost(t, e, on_event);
        }
        self.last = Some(cout);
        self.ticks += 1;
        if let Err(e) = self.vehicle.advance(self.time()) {
            return self.vehicle_lost(t, e, on_event);
        }
        Step::Flying(TickReport {
            t,
            nav: state,
            helm: out,
            chain: cout,
            available,
            measured: readings.actuator_positions,
            truth: self.truth(),
            emergency,
        })
    }

    /// The boundary failed: the flight ends here, with the reason as an event. Its outcome
    /// is `emergency` when an emergency was already in force (a `link` check that tripped on
    /// the vehicle's silence, say), else `failed`.
    fn vehicle_lost(
        &mut self,
        t: f64,
        e: VehicleIoError,
        on_event: &mut dyn FnMut(TimedEvent),
    ) -> Step {
        self.lost = Some(e);
        on_event(Event::VehicleIo.at(t));
        Step::Finished(if self.emergency_since.is_some() {
            Outcome::Emergency
        } else {
            Outcome::Failed
        })
    }
}

/// The flight names everything its events are about: the helm's nodes and checks, the
/// chain's slots, plugins and effectors, and the vehicle's error.
impl EventNames for Flight {
    fn node_path(&self, node: NodeId) -> &str {
        self.helm.node_path(node.0)
    }

    fn check_name(&self, check: CheckId) -> &str {
        self.helm.check_name(check.0)
    }

    fn effector_name(&self, effector: usize) -> &str {
        self.chain.effector_name(effector)
    }

    fn slot_role(&self, slot: SlotId) -> &str {
        self.chain.slot_role(slot)
    }

    fn plugin_id(&self, slot: SlotId, instance: Instance) -> &str {
        self.chain.plugin_id(slot, instance)
    }

    fn write_fault_reason(
        &self,
        slot: SlotId,
        instance: Instance,
        f: &mut fmt::Formatter<'_>,
    ) -> fmt::Result {
        self.chain.write_fault_reason(slot, instance, f)
    }

    fn write_vehicle_error(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.lost {
            Some(e) => write!(f, "{e}"),
            None => Ok(()),
        }
    }
}

/// Names the error that stopped the telemetry recording (the one name its event needs).
struct RecordingStopped<'a>(&'a TelemetryError);

impl EventNames for RecordingStopped<'_> {
    fn write_telemetry_error(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// Flies `flight` (of `mission` on `vehicle`) to its end, with telemetry, metrics and the summary.
///
/// The flight ends at a tick boundary when the mission ends, when `opts.interrupt` is set
/// (`interrupted`), or when telemetry cannot be written in simulation (`failed`, with a
/// `telemetry_error` event). The summary is written whenever the disk allows.
pub fn fly(
    mission: &Mission,
    vehicle: &Vehicle,
    mut flight: Flight,
    opts: &RunOptions,
) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    let started_utc = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64());
    let out = opts.out.as_deref().map(OutputDir::open).transpose()?;
    let mut telemetry = match &out {
        Some(dir) => Some(Telemetry::start_live(
            dir.path(),
            TelemetryMeta {
                mission: mission.spec.name.clone(),
                vehicle: vehicle.spec.name.clone(),
                effectors: vehicle.effectors.iter().map(|e| e.name.clone()).collect(),
                behaviours: flight.helm().node_paths().to_vec(),
                origin: Some(flight.origin()),
                plan: planned_path(&mission.plan),
                vehicle_length_m: vehicle.spec.dimensions.length_m,
            },
            if opts.simulated {
                OnFull::Wait
            } else {
                OnFull::Drop
            },
            opts.live.clone(),
        )?),
        None => None,
    };
    let progress = opts.progress.then(|| progress_bar(flight.max_time_s()));
    let mut events: Vec<EventRecord> = Vec::with_capacity(256);
    // The events of one step, typed, printed once the step has returned.
    let mut pending: Vec<TimedEvent> = Vec::with_capacity(256);
    let mut behaviours: Vec<BehaviourSummary> = Vec::new();
    let mut metrics = MetricsAccumulator::default();
    let mut next_record_t = 0.0;
    // What telemetry wrote, once it has been closed (at the end, or on a write error).
    let mut stats: Option<TelemetryStats> = None;
    let outcome: &'static str = loop {
        if opts.interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
            let e = flight.record(&Event::Interrupted.at(flight.time()));
            log_event(e, telemetry.as_mut(), &mut events);
            break "interrupted";
        }
        let step = flight.step(&mut |e| pending.push(e), &mut |b| behaviours.push(b));
        let before = events.len();
        for e in pending.drain(..) {
            log_event(flight.record(&e), telemetry.as_mut(), &mut events);
        }
        // The step's events, as recorded, for the vehicle's side of the link.
        flight.report_to_vehicle(&events[before..]);
        let r = match step {
            Step::Finished(o) => break o.name(),
            Step::Flying(r) => r,
        };
        if let Some(speed) = opts.pace {
            // Mission time t is due at t / speed of wall time from the start.
            let due = started + Duration::from_secs_f64((r.t / speed).max(0.0));
            std::thread::sleep(due.saturating_duration_since(Instant::now()));
        }
        let c = &r.chain;
        let horizontal_running = c.setpoints.linear[0].active || c.setpoints.angular[2].active;
        let cross_track = c
            .feedback
            .cross_track_m
            .into_option()
            .filter(|_| horizontal_running);
        let off_track = |p: [f64; 3]| {
            cross_track.and(metrics::cross_track_m(
                c.goal.start_ne_m,
                c.goal.destination_ne_m,
                [p[0], p[1]],
            ))
        };
        let depth_error = c.feedback.depth_error_m.into_option();
        // The depth actually demanded: the safe goal's, after the minimum-altitude saturation.
        let safe_depth = c.goal.target_depth_m;
        metrics.add(&MetricsSample {
            t_s: r.t,
            cross_track_m: cross_track,
            cross_track_estimated_m: off_track(r.nav.position_ned_m),
            cross_track_true_m: off_track(r.truth.position_ned_m),
            depth_error_m: depth_error,
            depth_error_estimated_m: depth_error.map(|_| safe_depth - r.nav.position_ned_m[2]),
            depth_error_true_m: depth_error.map(|_| safe_depth - r.truth.position_ned_m[2]),
            heading_rad: c.setpoints.angular[2]
                .active
                .then_some((c.setpoints.angular[2].value, r.nav.euler_rad[2])),
            pitch_rad: c.setpoints.angular[1]
                .active
                .then_some((c.setpoints.angular[1].value, r.nav.euler_rad[1])),
            true_ned_m: r.truth.position_ned_m,
            true_altitude_m: r.truth.altitude_m,
        });
        if let Some(tel) = telemetry.as_mut() {
            if r.t >= next_record_t {
                next_record_t = r.t + opts.telemetry_period_s.max(CONTROL_PERIOD_S) - 1e-9;
                tel.record(&TickRecord {
                    nav: r.nav,
                    truth_ned_m: r.truth.position_ned_m,
                    truth_altitude_m: r.truth.altitude_m,
                    goal: r.helm.goal,
                    safe_depth_m: c.goal.target_depth_m,
                    constraints: c.constraints,
                    setpoints: c.setpoints,
                    feedback: c.feedback,
                    demand: c.demand,
                    allocated: c.allocated,
                    commands: c.commands,
                    available: r.available,
                    measured: r.measured,
                    fixed: c.fixed,
                    behaviour: r
                        .helm
                        .active
                        .map_or(u16::MAX, |a| a.min(u16::MAX as u32) as u16),
                    emergency: r.emergency,
                });
            }
        }
        if telemetry.as_ref().is_some_and(Telemetry::stopped) {
            if let Some(tel) = telemetry.take() {
                stats = Some(close_telemetry(tel, r.t, &mut events).0);
            }
            if opts.simulated {
                break "failed";
            }
        }
        if let Some(pb) = &progress {
            // Every minute of mission time: cheap next to 600 ticks, often enough for a bar.
            if flight.ticks().is_multiple_of(600) {
                // The behaviour first, so that the redraw the position causes shows it.
                let active = flight.helm().active_path().unwrap_or("-");
                if pb.message() != active {
                    pb.set_message(active.to_string());
                }
                pb.set_position(flight.time() as u64);
            }
        }
    };
    if let Some(pb) = progress {
        pb.finish_and_clear();
    }
    let t = flight.time();
    let mut outcome = outcome;
    if let Some(tel) = telemetry.take() {
        let (written, failed) = close_telemetry(tel, t, &mut events);
        stats = Some(written);
        // The files could not be finished: in simulation the run lost its product.
        if failed && opts.simulated {
            outcome = "failed";
        }
    }
    let stats = stats.unwrap_or_default();
    if stats.dropped > 0 {
        let records = stats.dropped;
        events.push(flight.record(&Event::TelemetryDropped { records }.at(t)));
    }
    report_overruns(flight.chain());
    let summary = RunSummary {
        mission: mission.spec.name.clone(),
        vehicle: vehicle.spec.name.clone(),
        outcome,
        seed: opts.seed,
        sim_time_s: t,
        wall_time_s: started.elapsed().as_secs_f64(),
        started_utc: seahelm_common::utc::rfc3339(started_utc),
        clock_rate: if opts.simulated { opts.pace } else { Some(1.0) },
        ticks: flight.ticks(),
        behaviours,
        events,
        metrics: metrics.finish(),
        telemetry: stats,
        plugins: flight
            .chain()
            .plugins()
            .into_iter()
            .map(|(role, id)| PluginUse { role, id })
            .collect(),
        final_position_ned_m: flight.truth().position_ned_m,
        actuator_faults: flight.fdi().report(),
        link: flight.link_report(),
    };
    if let Some(dir) = &out {
        write_summary(dir.path(), &summary)?;
    }
    Ok(summary)
}

/// Warns of every isolated plugin call that took longer than its time limit on the wall
/// clock. Under the CPU-time watch (every run but a real-time flight) such a call is a fault
/// only if it also used that much CPU, so that events and telemetry stay a function of the
/// mission, the vehicle and the seed; the log is where the machine's timing goes
/// (docs/PLUGIN_API.md, "The tick watch").
fn report_overruns(chain: &Chain) {
    for (role, id, host) in chain.isolated() {
        let (count, longest) = host.overruns();
        if count > 0 {
            let (rule, limit) = host.watched();
            tracing::warn!(
                slot = role,
                plugin = id,
                "{count} isolated call(s) took longer than their {} µs limit (longest {} µs){}",
                limit.as_micros(),
                longest.as_micros(),
                match rule {
                    seahelm_host::isolate::TimeWatch::Report => {
                        "; not a fault in this run, whose events must not depend on the machine's load"
                    }
                    seahelm_host::isolate::TimeWatch::CpuTime => {
                        "; only CPU time over the limit is a fault in this run, whose events must not depend on the machine's load"
                    }
                    seahelm_host::isolate::TimeWatch::Enforce => "",
                }
            );
        }
    }
}

/// What the mission tree plans to fly, for telemetry's map and 3D scene: the waypoints of its
/// behaviours in tree order (a track's or a profile's start when it is given and is not the
/// previous waypoint, then its destination; a hover's position), at the behaviour's depth (a
/// profile's lower depth), and the no-go zones. Behaviours that start where the vehicle is
/// (a track without `from`, a hold) add no point of their own; the abort branch is not
/// planned.
pub fn planned_path(plan: &seahelm_mission::plan::Plan) -> PlannedPath {
    use seahelm_mission::plan::{BehaviourKind, PlanKind, PlanNode};
    fn walk(n: &PlanNode, out: &mut Vec<Waypoint>) {
        if let PlanKind::Behaviour(b) = &n.kind {
            let mut push = |ne: [f64; 2], depth: f64| {
                let p = [ne[0], ne[1], depth];
                if out.last().map(|w| w.ned_m) != Some(p) {
                    out.push(Waypoint {
                        name: n.path.clone(),
                        ned_m: p,
                    });
                }
            };
            match &b.kind {
                BehaviourKind::Track { from, to } => {
                    if let Some(f) = from {
                        push(*f, b.depth_m);
                    }
                    push(*to, b.depth_m);
                }
                BehaviourKind::Profile {
                    from, to, lower_m, ..
                } => {
                    if let Some(f) = from {
                        push(*f, *lower_m);
                    }
                    push(*to, *lower_m);
                }
                BehaviourKind::Hover { at: Some(a), .. } => push(*a, b.depth_m),
                _ => {}
            }
        }
        for c in &n.children {
            walk(c, out);
        }
    }
    let mut waypoints = Vec::new();
    walk(&plan.tree, &mut waypoints);
    PlannedPath {
        waypoints,
        no_go_zones: plan
            .no_go_zones
            .iter()
            .map(|z| Zone {
                name: z.name.clone(),
                polygon_ne_m: z.polygon.clone(),
            })
            .collect(),
    }
}

/// Sends an event to telemetry (when recording) and keeps it for the summary.
fn log_event(e: EventRecord, telemetry: Option<&mut Telemetry>, events: &mut Vec<EventRecord>) {
    if let Some(tel) = telemetry {
        tel.event(&e);
    }
    events.push(e);
}

/// Closes telemetry; a write error becomes a `telemetry_error` event at `t` (and `true`).
fn close_telemetry(
    tel: Telemetry,
    t: f64,
    events: &mut Vec<EventRecord>,
) -> (TelemetryStats, bool) {
    let (stats, error) = tel.close();
    let failed = error.is_some();
    if let Some(e) = error {
        events.push(Event::TelemetryError.at(t).record(&RecordingStopped(&e)));
    }
    (stats, failed)
}

fn write_summary(dir: &Path, s: &RunSummary) -> Result<(), RunError> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(s).map_err(|e| RunError::Config(e.to_string()))?;
    std::fs::write(&path, text + "\n").map_err(|source| RunError::Io { path, source })
}

/// The terminal's progress bar (stderr): mission time flown out of `max_time` (the mission's
/// hard stop, so a mission that completes early ends below 100 %), the percentage, the
/// estimated wall time left at the rate so far, and the behaviour flying now.
fn progress_bar(max_time: f64) -> indicatif::ProgressBar {
    let max_time = if max_time.is_finite() {
        max_time
    } else {
        DEFAULT_MAX_TIME_S
    };
    let pb = indicatif::ProgressBar::new(max_time.max(1.0) as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:20} {percent:>3}% t {pos}/{len} s, ETA {eta}: {wide_msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    pb
}

#[cfg(test)]
mod tests {
    use super::planned_path;
    use seahelm_mission::Mission;

    /// The tutorial's triangle: leg 1 from the origin to 300 m north at 30 m, leg 2 to 300 m
    /// east, leg 3 home at the surface; the GPS wait adds no point.
    #[test]
    fn the_planned_path_lists_the_tutorials_legs_in_flying_order() {
        let m = Mission::load(std::path::Path::new("../missions/tutorial/three-legs.yaml"))
            .unwrap_or_else(|e| panic!("{}", e.render()));
        let p = planned_path(&m.plan);
        let pts: Vec<[f64; 3]> = p.waypoints.iter().map(|w| w.ned_m).collect();
        assert_eq!(
            pts,
            [
                [0.0, 0.0, 30.0],
                [300.0, 0.0, 30.0],
                [0.0, 300.0, 30.0],
                [0.0, 0.0, 0.0]
            ]
        );
        assert!(
            p.waypoints[1].name.ends_with("leg 1 north"),
            "{:?}",
            p.waypoints[1]
        );
        assert!(p.no_go_zones.is_empty());
    }

    #[test]
    fn the_planned_path_keeps_the_no_go_zones() {
        let m = Mission::load(std::path::Path::new(
            "../missions/avoidance/no-go-detour.yaml",
        ))
        .unwrap_or_else(|e| panic!("{}", e.render()));
        let p = planned_path(&m.plan);
        assert_eq!(p.waypoints.len(), 3);
        assert_eq!(p.no_go_zones.len(), 1);
        assert_eq!(p.no_go_zones[0].name, "wreck field");
        assert_eq!(p.no_go_zones[0].polygon_ne_m[2], [1050.0, 60.0]);
    }
}
