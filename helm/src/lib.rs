//! The helm (Sec. 4): the mission executive. Every tick it
//! 1. runs the health checks and applies any countermeasure that became due
//!    (warn → skip the behaviour → abort: fly the abort branch through the normal chain →
//!    emergency: raise [`HelmOutput::emergency`], which the caller turns into the vehicle
//!    file's direct actuator settings);
//! 2. decides on a path recommended by deliberative avoidance (Sec. 4.2) by the mission's
//!    policy: accept (fly it as a detour, then resume), or reject and skip or abort;
//! 3. ticks the behaviour tree (or the detour, or the abort branch), whose running behaviour
//!    writes the goal, constraints and guidance modes.
//!
//! The helm is a pure state machine: time and every measurement come in [`HelmInputs`]; it
//! reads no clock, does no I/O and, after [`Helm::new`], allocates nothing — the trees are
//! flat arenas and the event and behaviour logs are bounded queues the caller drains.

pub mod behaviours;
pub mod btcpp;
pub mod conditions;
pub mod controls;
pub mod decorators;
pub mod dot;
pub mod events;
pub mod health;
pub mod reference;
mod status;
mod tree;

pub use events::{BehaviourRecord, EndStatus};
pub use status::Status;

use events::{Logs, Ring};
use health::Health;
use seahelm_common::events::{
    AbortReason, CheckId, DetourEnd, Event, EventNames, NodeId, Rejection, TimedEvent,
};
use seahelm_mission::plan::{Action, ModeIds, Plan, RecommendationPolicy};
use seahelm_mission::Mission;
use seahelm_plugin_api::{Constraints, Goal, GuidanceFeedback, NavState, Path, MAX_EFFECTORS};
use tree::{Ctx, Tree};

/// Capacity of the event queue: drained every tick by the caller, it never fills.
pub const EVENT_CAPACITY: usize = 4096;
/// Capacity of the behaviour log queue.
pub const BEHAVIOUR_LOG_CAPACITY: usize = 1024;

/// Everything the helm reads on one tick.
#[derive(Debug, Clone, Copy)]
pub struct HelmInputs<'a> {
    /// Mission time, s (monotonic; the first tick's time is the mission start).
    pub t: f64,
    /// The navigation estimate (Sec. 4.1), {n} NED.
    pub nav: NavState,
    /// Guidance feedback of the previous tick: depth error (2), range to go (3), cross-track.
    pub feedback: GuidanceFeedback,
    /// Raw depth-sensor reading, m positive down, and the sensor's validity flag.
    pub depth_sensor_m: f64,
    pub depth_sensor_valid: bool,
    /// Availability ε_i of each effector, vehicle-file order (Sec. 4.5).
    pub actuators_available: [bool; MAX_EFFECTORS],
    /// A plugin of the chain reported a fault on the previous tick.
    pub plugin_faulted: bool,
    /// Age of the last GPS fix, s; `f64::INFINITY` when there has been none.
    pub gps_fix_age_s: f64,
    /// |p_fix − p̂| of the last GPS fix before the navigation fused it (5), horizontal, m;
    /// NaN when the navigation did not fuse it (an INS solution) or there was none.
    pub gps_fix_innovation_m: f64,
    /// A leak detector is wet.
    pub leak: bool,
    /// How long the vehicle has been silent on its link (nothing of any kind from it), s;
    /// 0 for a vehicle in this process.
    pub vehicle_silent_s: f64,
    /// A path proposed by a deliberative avoidance strategy on this tick.
    pub recommendation: Option<&'a Path>,
}

impl HelmInputs<'_> {
    /// Healthy inputs at time `t` with the navigation estimate `nav`: depth sensor reading
    /// the navigation depth, every actuator available, no fault, no fix, no leak.
    pub fn nominal(t: f64, nav: NavState) -> HelmInputs<'static> {
        HelmInputs {
            t,
            nav,
            feedback: GuidanceFeedback::NONE,
            depth_sensor_m: nav.position_ned_m[2],
            depth_sensor_valid: true,
            actuators_available: [true; MAX_EFFECTORS],
            plugin_faulted: false,
            gps_fix_age_s: f64::INFINITY,
            gps_fix_innovation_m: f64::NAN,
            leak: false,
            vehicle_silent_s: 0.0,
            recommendation: None,
        }
    }
}

/// How the mission ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// The mission tree succeeded.
    Completed,
    /// A countermeasure or a rejected recommendation aborted; the abort branch succeeded.
    Aborted,
    /// The emergency flag was raised.
    Emergency,
    /// The mission tree failed; the abort branch succeeded.
    Failed,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Aborted => "aborted",
            Outcome::Emergency => "emergency",
            Outcome::Failed => "failed",
        }
    }
}

/// What the helm is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Mission,
    /// Flying an accepted recommendation; the interrupted behaviour resumes after it.
    Detour,
    /// Flying the abort branch.
    Abort,
    Emergency,
    /// Finished: `outcome` is set.
    Done,
}

/// What the helm writes on one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelmOutput {
    pub goal: Goal,
    pub constraints: Constraints,
    /// Guidance modes, as indices into [`Helm::modes`].
    pub modes: ModeIds,
    /// Drive the vehicle file's emergency actuator settings, bypassing the chain.
    pub emergency: bool,
    /// Node id of the running behaviour ([`Helm::node_path`]), if any.
    pub active: Option<u32>,
    pub outcome: Option<Outcome>,
    pub phase: Phase,
}

/// State shared by every node during a tick.
#[derive(Debug, Clone)]
pub(crate) struct Shared {
    pub out: HelmOutput,
    pub logs: Logs,
    pub last_destination: Option<[f64; 2]>,
    pub skip_pending: bool,
    pub t_start: f64,
    /// Where the last failure began ([`Tree::tick`]): how many have begun, and the node.
    pub failures: u32,
    pub failed: NodeId,
}

#[derive(Debug, Clone, Copy)]
struct Detour {
    path: Path,
    next: usize,
    from: [f64; 2],
    goal: Goal,
    constraints: Constraints,
    modes: ModeIds,
}

/// The mission executive of one mission run.
#[derive(Debug, Clone)]
pub struct Helm {
    main: Tree,
    abort: Tree,
    health: Health,
    policy: RecommendationPolicy,
    paths: Vec<String>,
    modes: Vec<String>,
    sh: Shared,
    detour: Option<Detour>,
    pending: Outcome,
    started: bool,
}

impl Helm {
    /// Builds the helm of a loaded mission.
    pub fn new(mission: &Mission) -> Helm {
        Helm::from_plan(&mission.plan)
    }

    /// Builds the helm of an expanded plan.
    pub fn from_plan(plan: &Plan) -> Helm {
        let mut paths = Vec::new();
        let main = Tree::build(&plan.tree, &mut paths);
        let abort = Tree::build(&plan.abort, &mut paths);
        let d = &plan.default_behaviour;
        Helm {
            main,
            abort,
            health: Health::new(&plan.effective_health()),
            policy: plan.recommendation_policy,
            paths,
            modes: plan.modes.clone(),
            sh: Shared {
                out: HelmOutput {
                    goal: Goal {
                        cruise_speed_mps: 0.0,
                        ..Goal::IDLE
                    },
                    constraints: d.constraints,
                    modes: d.modes,
                    emergency: false,
                    active: None,
                    outcome: None,
                    phase: Phase::Mission,
                },
                logs: Logs {
                    events: Ring::with_capacity(EVENT_CAPACITY),
                    behaviours: Ring::with_capacity(BEHAVIOUR_LOG_CAPACITY),
                },
                last_destination: None,
                skip_pending: false,
                t_start: 0.0,
                failures: 0,
                failed: NodeId(0),
            },
            detour: None,
            pending: Outcome::Aborted,
            started: false,
        }
    }

    /// One helm tick. Allocation-free.
    pub fn tick(&mut self, inp: &HelmInputs) -> &HelmOutput {
        if !self.started {
            self.started = true;
            self.sh.t_start = inp.t;
            let p = inp.nav.ne_m();
            self.sh.out.goal.start_ne_m = p;
            self.sh.out.goal.destination_ne_m = p;
        }
        let phase = self.sh.out.phase;
        if matches!(phase, Phase::Done | Phase::Emergency) {
            self.sh.out.active = None;
            return &self.sh.out;
        }
        // 1. Health checks, before the mission branch.
        if let Some(a) = self.health.update(inp, self.sh.t_start, &mut self.sh.logs) {
            match a {
                Action::Warn => {}
                Action::Skip => self.skip(inp),
                Action::Abort => {
                    self.start_abort(inp, AbortReason::Countermeasure, Outcome::Aborted)
                }
                Action::Emergency => self.emergency(inp),
            }
        }
        // 2. Recommendations.
        if self.sh.out.phase == Phase::Mission {
            if let Some(p) = inp.recommendation.filter(|p| !p.points().is_empty()) {
                self.recommendation(inp, p);
            }
        }
        // 3. The tree, the detour or the abort branch.
        self.sh.out.active = None;
        if self.sh.out.phase == Phase::Detour {
            self.detour_step(inp);
        }
        if self.sh.out.phase == Phase::Mission {
            let mut ctx = Ctx {
                inp,
                sh: &mut self.sh,
            };
            match self.main.tick(0, &mut ctx) {
                Status::Running => {}
                Status::Success => {
                    self.sh.logs.event(inp.t, Event::MissionCompleted);
                    self.finish(Outcome::Completed);
                }
                Status::Failure => {
                    let node = self.sh.failed;
                    self.sh.logs.event(inp.t, Event::MissionFailed { node });
                    self.start_abort(inp, AbortReason::MissionFailed, Outcome::Failed);
                }
            }
        }
        if self.sh.out.phase == Phase::Abort {
            let mut ctx = Ctx {
                inp,
                sh: &mut self.sh,
            };
            match self.abort.tick(0, &mut ctx) {
                Status::Running => {}
                Status::Success => {
                    let status = EndStatus::Success;
                    self.sh.logs.event(inp.t, Event::AbortFinished { status });
                    self.finish(self.pending);
                }
                Status::Failure => {
                    let status = EndStatus::Failure;
                    self.sh.logs.event(inp.t, Event::AbortFinished { status });
                    self.emergency(inp);
                }
            }
        }
        &self.sh.out
    }

    fn finish(&mut self, outcome: Outcome) {
        self.sh.out.outcome = Some(outcome);
        self.sh.out.phase = Phase::Done;
        self.sh.out.goal.cruise_speed_mps = 0.0;
    }

    fn skip(&mut self, inp: &HelmInputs) {
        match self.sh.out.phase {
            Phase::Mission => self.sh.skip_pending = true,
            Phase::Detour => {
                // The detour belongs to the behaviour being skipped: drop both.
                self.detour = None;
                self.sh.out.phase = Phase::Mission;
                self.sh.skip_pending = true;
                let end = DetourEnd::Skipped;
                self.sh.logs.event(inp.t, Event::DetourCompleted { end });
            }
            _ => {}
        }
    }

    fn start_abort(&mut self, inp: &HelmInputs, reason: AbortReason, outcome: Outcome) {
        if !matches!(self.sh.out.phase, Phase::Mission | Phase::Detour) {
            return;
        }
        let mut ctx = Ctx {
            inp,
            sh: &mut self.sh,
        };
        self.main.halt(0, &mut ctx);
        self.detour = None;
        self.sh.skip_pending = false;
        self.sh.out.phase = Phase::Abort;
        self.pending = outcome;
        self.sh.logs.event(inp.t, Event::AbortStarted { reason });
    }

    fn emergency(&mut self, inp: &HelmInputs) {
        let mut ctx = Ctx {
            inp,
            sh: &mut self.sh,
        };
        self.main.halt(0, &mut ctx);
        self.abort.halt(0, &mut ctx);
        self.detour = None;
        self.sh.out.emergency = true;
        self.sh.out.outcome = Some(Outcome::Emergency);
        self.sh.out.phase = Phase::Emergency;
        self.sh.out.active = None;
        let p = inp.nav.ne_m();
        self.sh.out.goal = Goal {
            start_ne_m: p,
            destination_ne_m: p,
            target_depth_m: 0.0,
            cruise_speed_mps: 0.0,
            ..self.sh.out.goal
        };
        self.sh.logs.event(inp.t, Event::Emergency);
    }

    fn recommendation(&mut self, inp: &HelmInputs, p: &Path) {
        match self.policy {
            RecommendationPolicy::Accept => {
                self.detour = Some(Detour {
                    path: *p,
                    next: 0,
                    from: inp.nav.ne_m(),
                    goal: self.sh.out.goal,
                    constraints: self.sh.out.constraints,
                    modes: self.sh.out.modes,
                });
                self.sh.out.phase = Phase::Detour;
                let points = p.points().len() as u32;
                self.sh
                    .logs
                    .event(inp.t, Event::RecommendationAccepted { points });
            }
            RecommendationPolicy::Skip => {
                let then = Rejection::SkipBehaviour;
                self.sh
                    .logs
                    .event(inp.t, Event::RecommendationRejected { then });
                self.sh.skip_pending = true;
            }
            RecommendationPolicy::Abort => {
                let then = Rejection::Abort;
                self.sh
                    .logs
                    .event(inp.t, Event::RecommendationRejected { then });
                self.start_abort(inp, AbortReason::RecommendationRejected, Outcome::Aborted);
            }
        }
    }

    /// Flies the accepted path point by point, each leg a track from the previous point
    /// completed by (3), with the interrupted behaviour's depth, speed, limits and modes.
    fn detour_step(&mut self, inp: &HelmInputs) {
        let Some(d) = self.detour.as_mut() else {
            self.sh.out.phase = Phase::Mission;
            return;
        };
        let pts = d.path.points();
        while d.next < pts.len() {
            let target = pts[d.next];
            let [n, e] = inp.nav.ne_m();
            if (target[0] - n).hypot(target[1] - e) <= d.constraints.acceptance_radius_m {
                d.from = target;
                d.next += 1;
            } else {
                break;
            }
        }
        if d.next >= pts.len() {
            self.detour = None;
            self.sh.out.phase = Phase::Mission;
            let end = DetourEnd::Flown;
            self.sh.logs.event(inp.t, Event::DetourCompleted { end });
            return;
        }
        self.sh.out.goal = Goal {
            start_ne_m: d.from,
            destination_ne_m: pts[d.next],
            ..d.goal
        };
        self.sh.out.constraints = d.constraints;
        self.sh.out.modes = d.modes;
    }

    /// The current output (as of the last tick).
    pub fn output(&self) -> &HelmOutput {
        &self.sh.out
    }

    /// Events since the last drain, oldest first, led by an [`Event::EventsDropped`] when the
    /// queue overflowed. Draining does not allocate; the helm names their nodes and checks
    /// ([`EventNames`]).
    pub fn drain_events(&mut self) -> impl Iterator<Item = TimedEvent> + '_ {
        let report = self.sh.logs.drop_report();
        report.into_iter().chain(self.sh.logs.events.drain())
    }

    /// The oldest queued event, removed.
    pub fn pop_event(&mut self) -> Option<TimedEvent> {
        self.sh
            .logs
            .drop_report()
            .or_else(|| self.sh.logs.events.pop())
    }

    /// The oldest finished behaviour, removed.
    pub fn pop_behaviour(&mut self) -> Option<BehaviourRecord> {
        self.sh.logs.behaviours.pop()
    }

    /// Finished behaviours since the last drain, oldest first.
    pub fn drain_behaviour_log(&mut self) -> impl Iterator<Item = BehaviourRecord> + '_ {
        self.sh.logs.behaviours.drain()
    }

    /// Events dropped because the queue was full (the caller drained too rarely).
    pub fn dropped_events(&self) -> u64 {
        self.sh.logs.events.dropped
    }

    /// Full path of a node, e.g. `tree/AS5M062/survey/leg 3`; "" for an unknown id.
    pub fn node_path(&self, id: u32) -> &str {
        self.paths
            .get(id as usize)
            .map(String::as_str)
            .unwrap_or("")
    }

    /// Every node's path, indexed by node id (for telemetry's name table).
    pub fn node_paths(&self) -> &[String] {
        &self.paths
    }

    /// Path of the running behaviour.
    pub fn active_path(&self) -> Option<&str> {
        self.sh.out.active.map(|id| self.node_path(id))
    }

    /// The guidance-mode plugin ids; [`ModeIds`] index this table.
    pub fn modes(&self) -> &[String] {
        &self.modes
    }

    /// Name of health check `i`.
    pub fn check_name(&self, i: u32) -> &str {
        self.health
            .checks
            .get(i as usize)
            .map(|c| c.name.as_str())
            .unwrap_or("")
    }

    /// Health-check states, in mission order.
    pub fn check_states(&self) -> &[health::CheckState] {
        &self.health.state
    }
}

/// The helm names the nodes and health checks its events are about.
impl EventNames for Helm {
    fn node_path(&self, node: NodeId) -> &str {
        Helm::node_path(self, node.0)
    }

    fn check_name(&self, check: CheckId) -> &str {
        Helm::check_name(self, check.0)
    }
}

#[cfg(test)]
mod tests;
