//! `seahelm run`: a mission flown in the built-in simulator, faster than real time.
//!
//! The loop, every control period (DESIGN.md "The tick"):
//! sensors → navigation → helm → (avoidance → guidance → regulators → allocation) → actuators,
//! or, in an emergency, the vehicle file's direct actuator commands; then the plant advances
//! by fixed RK4 steps until the next control tick. Time is the loop's counter, never a clock;
//! the same mission, vehicle, seed and plugins give the same run. Files are written only at the
//! edges: telemetry through its bounded queue, the summary at the end.

pub mod build;
pub mod metrics;
pub mod scenario;

use crate::events::Event;
use crate::gnc::{ChainInput, ChainOutput};
use crate::helm::{Helm, HelmInputs, Outcome};
use crate::mission::{Mission, MissionError};
use crate::navigation::Navigator;
use crate::plugins::{PluginLoadError, Registry, SearchPath};
use crate::sim::{SimError, Simulator};
use crate::telemetry::{Telemetry, TelemetryError, TelemetryMeta, TelemetryStats, TickRecord};
use crate::vehicle::{Vehicle, VehicleError};
use metrics::{Metrics, MetricsAccumulator, MetricsSample};
use seahelm_plugin_api::{NavState, MAX_EFFECTORS};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Control period, s: the rate of the helm and the GNC chain.
pub const CONTROL_PERIOD_S: f64 = 0.1;
/// Physics steps per control period (RK4 at 0.01 s).
pub const PHYSICS_STEPS: usize = 10;
/// A vehicle shallower than this is at the surface, m.
pub const SURFACED_DEPTH_M: f64 = 0.5;
/// How long emergency commands may drive the vehicle towards the surface before the run
/// stops anyway, s.
pub const EMERGENCY_LIMIT_S: f64 = 3.0 * 3600.0;
/// Hard stop when neither the mission nor its `simulation.max_time` ends the run, s.
pub const DEFAULT_MAX_TIME_S: f64 = 48.0 * 3600.0;

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub mission: PathBuf,
    pub vehicle: Option<PathBuf>,
    /// Folder for telemetry and the summary; nothing is written when `None`.
    pub out: Option<PathBuf>,
    pub seed: u64,
    pub plugin_path: Vec<PathBuf>,
    /// Telemetry record period, s (every control tick when ≤ the control period).
    pub telemetry_period_s: f64,
    pub progress: bool,
}

impl RunOptions {
    pub fn new(mission: impl Into<PathBuf>) -> RunOptions {
        RunOptions {
            mission: mission.into(),
            vehicle: None,
            out: None,
            seed: 1,
            plugin_path: Vec::new(),
            telemetry_period_s: 1.0,
            progress: false,
        }
    }
}

/// Why a run could not start (all exit status 2), or could not write its output.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{}", .0.render())]
    Mission(#[from] MissionError),
    #[error("{0}")]
    Vehicle(#[from] VehicleError),
    #[error("{0}")]
    Plugin(#[from] PluginLoadError),
    #[error("{0}")]
    Sim(#[from] SimError),
    #[error("{0}")]
    Telemetry(#[from] TelemetryError),
    #[error("{0}")]
    Config(String),
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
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
    /// `completed`, `aborted`, `emergency` or `failed`.
    pub outcome: &'static str,
    pub seed: u64,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub ticks: u64,
    pub behaviours: Vec<BehaviourSummary>,
    pub events: Vec<Event>,
    pub metrics: Metrics,
    pub telemetry: TelemetryStats,
    /// The plugin in each slot of the chain, as `{role, id}`.
    pub plugins: Vec<PluginUse>,
    /// Final true state, for scenario tests: [north, east, depth] m.
    pub final_position_ned_m: [f64; 3],
}

/// Loads everything, flies the mission, writes the outputs.
pub fn run(opts: &RunOptions) -> Result<RunSummary, RunError> {
    let mission = Mission::load(&opts.mission)?;
    let vehicle_path = match &opts.vehicle {
        Some(p) => p.clone(),
        None => mission.vehicle_path(&[])?,
    };
    let vehicle = Vehicle::load(&vehicle_path)?;
    let registry = Registry::load(&SearchPath::standard(&opts.plugin_path))?;
    fly(&mission, &vehicle, &registry, opts)
}

fn end_status(s: crate::helm::EndStatus) -> &'static str {
    match s {
        crate::helm::EndStatus::Success => "success",
        crate::helm::EndStatus::Failure => "failure",
        _ => "halted",
    }
}

/// Flies an already loaded mission.
pub fn fly(
    mission: &Mission,
    vehicle: &Vehicle,
    registry: &Registry,
    opts: &RunOptions,
) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    let mut chain = build::chain(vehicle, &mission.plan, registry)?;
    let (environment, faults, inj) = scenario::world(mission, vehicle).map_err(RunError::Config)?;
    let origin = environment.origin;
    let mut sim = Simulator::new(vehicle, environment, faults, opts.seed)?;
    let mut nav = Navigator::new(vehicle, origin);
    let mut helm = Helm::new(mission);
    for (plugin, at) in &inj.plugins {
        if chain.inject_fault(plugin, *at) == 0 {
            return Err(RunError::Config(format!(
                "{}: simulation: plugin fault for `{plugin}`, which this vehicle and mission do not use",
                mission.file.display()
            )));
        }
    }
    let n = vehicle.effectors.len();
    let emergency_cmds = {
        let e = vehicle.emergency_commands();
        let mut out = [0.0; MAX_EFFECTORS];
        for (o, c) in out.iter_mut().zip(e) {
            *o = c.unwrap_or(0.0);
        }
        out
    };
    let behaviour_names: Vec<String> = helm.node_paths().to_vec();
    let mut telemetry = match &opts.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|source| RunError::Io {
                path: dir.clone(),
                source,
            })?;
            Some(Telemetry::start(
                dir,
                TelemetryMeta {
                    mission: mission.spec.name.clone(),
                    vehicle: vehicle.spec.name.clone(),
                    effectors: vehicle.effectors.iter().map(|e| e.name.clone()).collect(),
                    behaviours: behaviour_names,
                },
            )?)
        }
        None => None,
    };
    let max_time = inj.max_time_s.unwrap_or(DEFAULT_MAX_TIME_S);
    let progress = opts.progress.then(|| progress_bar(max_time));

    let mut events: Vec<Event> = Vec::with_capacity(256);
    let mut behaviours: Vec<BehaviourSummary> = Vec::new();
    let mut metrics = MetricsAccumulator::default();
    let mut last: Option<ChainOutput> = None;
    let mut last_fix_t = f64::NEG_INFINITY;
    let mut next_record_t = 0.0;
    let mut ticks: u64 = 0;
    let outcome;
    let mut emergency_since: Option<f64> = None;
    let dt_sim = CONTROL_PERIOD_S / PHYSICS_STEPS as f64;
    let mut t = 0.0;
    let emit = |e: Event, events: &mut Vec<Event>, telemetry: &mut Option<Telemetry>| {
        if let Some(tel) = telemetry.as_mut() {
            tel.event(&e);
        }
        events.push(e);
    };

    loop {
        let readings = sim.sensors(t);
        let state: NavState = nav.update(&readings, t);
        for e in nav.events() {
            emit(nav_event(e), &mut events, &mut telemetry);
        }
        if readings.gps.is_some() {
            last_fix_t = t;
        }
        let available = sim.actuator_availability();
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
            gps_fix_age_s: t - last_fix_t,
            leak: inj.leak_at_s.is_some_and(|at| t >= at),
            recommendation: last.as_ref().and_then(|o| o.recommendation.as_ref()),
        };
        let out = *helm.tick(&inputs);
        for e in helm.drain_events().collect::<Vec<_>>() {
            let detail = helm.event_detail(&e);
            emit(
                Event {
                    t: e.t,
                    kind: e.kind.name(),
                    detail,
                },
                &mut events,
                &mut telemetry,
            );
        }
        for b in helm.drain_behaviour_log().collect::<Vec<_>>() {
            behaviours.push(BehaviourSummary {
                name: helm.node_path(b.node).to_string(),
                status: end_status(b.status),
                start_s: b.start_s,
                end_s: b.end_s,
            });
        }
        if let Some(o) = out.outcome {
            if o != Outcome::Emergency {
                outcome = o;
                break;
            }
            // An emergency ends the mission but not the run: the vehicle file's direct
            // actuator commands keep driving it until it is at the surface, so the summary
            // shows where the vehicle ended up.
            if emergency_since.is_none() {
                emergency_since = Some(t);
            }
            if sim.truth().position_ned_m[2] <= SURFACED_DEPTH_M {
                emit(
                    Event {
                        t,
                        kind: "emergency_surfaced",
                        detail: format!(
                            "at the surface {:.0} s after the emergency",
                            t - emergency_since.unwrap_or(t)
                        ),
                    },
                    &mut events,
                    &mut telemetry,
                );
                outcome = o;
                break;
            }
            if t - emergency_since.unwrap_or(t) >= EMERGENCY_LIMIT_S {
                emit(
                    Event {
                        t,
                        kind: "emergency_not_surfaced",
                        detail: format!(
                            "still at {:.1} m after {EMERGENCY_LIMIT_S} s of emergency commands",
                            sim.truth().position_ned_m[2]
                        ),
                    },
                    &mut events,
                    &mut telemetry,
                );
                outcome = o;
                break;
            }
        }
        if t >= max_time {
            emit(
                Event {
                    t,
                    kind: "time_limit",
                    detail: format!("simulation stopped at {max_time} s before the mission ended"),
                },
                &mut events,
                &mut telemetry,
            );
            outcome = Outcome::Failed;
            break;
        }

        let cin = ChainInput {
            nav: state,
            goal: out.goal,
            constraints: out.constraints,
            modes: [
                out.modes.frontal as usize,
                out.modes.vertical as usize,
                out.modes.horizontal as usize,
            ],
            available,
            dt_s: CONTROL_PERIOD_S,
        };
        let cout = if out.emergency || emergency_since.is_some() {
            chain.emergency_output(emergency_cmds, &cin)
        } else {
            chain.tick(&cin)
        };
        for e in chain.events.drain().collect::<Vec<_>>() {
            emit(e, &mut events, &mut telemetry);
        }
        for _ in 0..PHYSICS_STEPS {
            sim.step(&cout.commands[..n], dt_sim);
        }
        let truth = sim.truth();
        let horizontal_running =
            cout.setpoints.linear[0].active || cout.setpoints.angular[2].active;
        metrics.add(&MetricsSample {
            cross_track_m: cout
                .feedback
                .cross_track_m
                .into_option()
                .filter(|_| horizontal_running),
            depth_error_m: cout.feedback.depth_error_m.into_option(),
            heading_rad: cout.setpoints.angular[2]
                .active
                .then_some((cout.setpoints.angular[2].value, state.euler_rad[2])),
            true_ned_m: truth.position_ned_m,
            true_altitude_m: truth.altitude_m,
        });
        if let Some(tel) = telemetry.as_mut() {
            if t >= next_record_t {
                next_record_t = t + opts.telemetry_period_s.max(CONTROL_PERIOD_S) - 1e-9;
                tel.record(&TickRecord {
                    nav: state,
                    truth_ned_m: truth.position_ned_m,
                    truth_altitude_m: truth.altitude_m,
                    goal: out.goal,
                    safe_depth_m: cout.goal.target_depth_m,
                    constraints: cout.constraints,
                    setpoints: cout.setpoints,
                    feedback: cout.feedback,
                    demand: cout.demand,
                    allocated: cout.allocated,
                    commands: cout.commands,
                    available,
                    behaviour: out
                        .active
                        .map_or(u16::MAX, |a| a.min(u16::MAX as u32) as u16),
                    emergency: out.emergency,
                });
            }
        }
        last = Some(cout);
        ticks += 1;
        t = ticks as f64 * CONTROL_PERIOD_S;
        if let Some(pb) = &progress {
            if ticks.is_multiple_of(600) {
                pb.set_position(t as u64);
            }
        }
    }
    if let Some(pb) = progress {
        pb.finish_and_clear();
    }
    let stats = match telemetry {
        Some(tel) => tel.finish()?,
        None => TelemetryStats::default(),
    };
    if stats.dropped > 0 {
        events.push(Event {
            t,
            kind: "telemetry_dropped",
            detail: format!("{} telemetry records dropped (queue full)", stats.dropped),
        });
    }
    let summary = RunSummary {
        mission: mission.spec.name.clone(),
        vehicle: vehicle.spec.name.clone(),
        outcome: outcome.name(),
        seed: opts.seed,
        sim_time_s: t,
        wall_time_s: started.elapsed().as_secs_f64(),
        ticks,
        behaviours,
        events,
        metrics: metrics.finish(),
        telemetry: stats,
        plugins: chain
            .plugins()
            .into_iter()
            .map(|(role, id)| PluginUse { role, id })
            .collect(),
        final_position_ned_m: sim.truth().position_ned_m,
    };
    if let Some(dir) = &opts.out {
        write_summary(dir, &summary)?;
    }
    Ok(summary)
}

fn nav_event(e: &crate::navigation::NavEvent) -> Event {
    use crate::navigation::NavEvent;
    use crate::telemetry::record::source_name;
    match *e {
        NavEvent::SourceChanged { time_s, from, to } => Event {
            t: time_s,
            kind: "nav_source",
            detail: format!("{} → {}", source_name(from), source_name(to)),
        },
        NavEvent::FixFused {
            time_s,
            kind,
            innovation_m,
        } => Event {
            t: time_s,
            kind: "nav_fix",
            detail: format!(
                "{:?} fix fused with (5): innovation {:.1} m north, {:.1} m east",
                kind, innovation_m[0], innovation_m[1]
            ),
        },
    }
}

fn write_summary(dir: &Path, s: &RunSummary) -> Result<(), RunError> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(s).map_err(|e| RunError::Config(e.to_string()))?;
    std::fs::write(&path, text + "\n").map_err(|source| RunError::Io { path, source })
}

fn progress_bar(max_time: f64) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(max_time.min(DEFAULT_MAX_TIME_S) as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template("{spinner} simulated {pos} s [{elapsed_precise}]")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    pb
}
