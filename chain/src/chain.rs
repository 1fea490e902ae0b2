//! The tick chain of the paper's Fig. 3, after the helm:
//! avoidance → guidance → regulators → allocation → effector inverses → actuator commands.
//!
//! One call of [`Chain::tick`] is a pure function of its inputs and the plugins' state: time
//! comes in as `nav.time_s`, nothing is read from a clock, nothing is allocated in the steady
//! state (every value crossing a plugin boundary is a fixed-size `repr(C)` value on the stack
//! or in a buffer owned here). Every plugin call goes through a [`Slot`], so an error, a
//! caught panic or a non-finite output switches to the fallback or fails the stage safely.

use super::slot::{Slot, SlotState};
use seahelm_common::events::{EventLog, EventNames, Instance, SlotId};
use seahelm_host::isolate::{HostStatus, TimeWatch};
use seahelm_host::{
    CheckedAllocator, CheckedAvoidance, CheckedEffector, CheckedGuidance, CheckedRegulator,
};
use seahelm_plugin_api::{
    AllocationProblem, AllocationResult, AvoidanceInput, AvoidanceOutput, AvoidanceStatus,
    Constraints, EffectorGeometry, FlowState, Goal, GuidanceFeedback, GuidanceInput, NavState,
    Path, PlaneOutput, RegulatorInput, Setpoints, Wrench, MAX_EFFECTORS,
};
use std::fmt;

/// The three guidance planes, in the order of [`ChainInput::modes`].
pub const PLANES: [&str; 3] = ["frontal", "vertical", "horizontal"];

/// One effector: its geometry (with the input bounds its model reports) and its model.
pub struct EffectorSlot {
    pub name: String,
    pub geometry: EffectorGeometry,
    pub model: Slot<CheckedEffector>,
}

/// Vehicle-level allocation settings.
#[derive(Debug, Clone, Copy)]
pub struct AllocationConfig {
    /// E_DOF of (22): which of [X, Y, Z, K, M, N] are allocated.
    pub dof_selected: [bool; 6],
    /// Diagonal of W in (20), per effector.
    pub weights: [f64; MAX_EFFECTORS],
    /// Diagonal of Q in (19), per DOF.
    pub dof_priority: [f64; 6],
    /// Water density ρ, kg/m³, for the control-surface models.
    pub density_kgpm3: f64,
}

/// Everything the chain is built from.
pub struct ChainParts {
    /// Every guidance mode the mission may select, in the helm's mode-table order; the helm
    /// picks one per plane by index.
    pub modes: Vec<Slot<CheckedGuidance>>,
    pub velocity: Slot<CheckedRegulator>,
    pub orientation: Slot<CheckedRegulator>,
    pub reactive: Vec<Slot<CheckedAvoidance>>,
    pub deliberative: Vec<Slot<CheckedAvoidance>>,
    pub allocator: Slot<CheckedAllocator>,
    pub effectors: Vec<EffectorSlot>,
    pub allocation: AllocationConfig,
}

/// What the helm and navigation give the chain each tick.
#[derive(Debug, Clone, Copy)]
pub struct ChainInput {
    pub nav: NavState,
    pub goal: Goal,
    pub constraints: Constraints,
    /// Index into the mode table of the active mode of each plane (frontal, vertical,
    /// horizontal).
    pub modes: [usize; 3],
    /// Availability ε_i of each effector from the fault detection, gnc/fdi.rs (Sec. 4.5).
    pub available: [bool; MAX_EFFECTORS],
    /// Input (rad, rad/s) at which an isolated effector is known to be stuck, NaN for none:
    /// its force is subtracted from τ_d before allocating ([`super::fdi`]).
    pub fixed_inputs: [f64; MAX_EFFECTORS],
    /// Control period, s.
    pub dt_s: f64,
}

/// What one tick produces, for the actuators, the helm and telemetry.
#[derive(Debug, Clone, Copy)]
pub struct ChainOutput {
    /// Goal and constraints after reactive avoidance.
    pub goal: Goal,
    pub constraints: Constraints,
    pub avoidance: AvoidanceStatus,
    /// A deliberative strategy's path, for the helm to accept or reject (Sec. 4.2).
    pub recommendation: Option<Path>,
    pub setpoints: Setpoints,
    pub feedback: GuidanceFeedback,
    /// τ_d from the regulators.
    pub demand: Wrench,
    /// The allocation algorithm's result, in force space.
    pub allocation: AllocationResult,
    /// Wrench T·h(u*) of the commands actually sent, (18).
    pub allocated: Wrench,
    /// Wrench τ_f of the stuck effectors, subtracted from τ_d before allocating (fdi.rs).
    pub fixed: Wrench,
    /// Actuator commands u* after h⁻¹ and the clamp of (21); 0 for unavailable effectors.
    pub commands: [f64; MAX_EFFECTORS],
    /// A stage needed on this tick has no working plugin left (its safe output was used):
    /// the helm's `plugin` health check trips on it, and without one the helm's default
    /// countermeasure is the emergency.
    pub plugin_failed: bool,
}

pub struct Chain {
    parts: ChainParts,
    problem: AllocationProblem,
    active_modes: [usize; 3],
    pub events: EventLog,
}

impl Chain {
    /// Builds the chain and the static part of the allocation problem: the TCM columns
    /// (17)–(18) of every effector, E_DOF and the weights.
    pub fn new(parts: ChainParts) -> Chain {
        let mut problem = AllocationProblem::EMPTY;
        problem.n = parts.effectors.len().min(MAX_EFFECTORS) as u32;
        for (i, e) in parts.effectors.iter().take(MAX_EFFECTORS).enumerate() {
            problem.tcm_columns[i] = seahelm_gnc::tcm::tcm_column(&e.geometry);
            problem.available[i] = true;
        }
        problem.dof_selected = parts.allocation.dof_selected;
        problem.weights = parts.allocation.weights;
        problem.dof_priority = parts.allocation.dof_priority;
        problem.configuration_epoch = 1;
        Chain {
            parts,
            problem,
            active_modes: [usize::MAX; 3],
            events: EventLog::with_capacity(256),
        }
    }

    /// Ids of the modes in the mode table, in index order.
    pub fn mode_ids(&self) -> impl Iterator<Item = &str> {
        self.parts.modes.iter().map(|s| s.active_id())
    }

    /// Every slot as `(role, plugin id)`, the primary plugin, in chain order.
    pub fn plugins(&self) -> Vec<(String, String)> {
        let p = &self.parts;
        let mut out: Vec<(String, String)> = Vec::new();
        let mut add = |role: &str, id: &str| out.push((role.to_string(), id.to_string()));
        for s in p.reactive.iter().chain(&p.deliberative) {
            add(&s.role, s.primary_id());
        }
        for s in &p.modes {
            add(&s.role, s.primary_id());
        }
        add(&p.velocity.role, p.velocity.primary_id());
        add(&p.orientation.role, p.orientation.primary_id());
        add(&p.allocator.role, p.allocator.primary_id());
        for e in &p.effectors {
            add(&e.model.role, e.model.primary_id());
        }
        out
    }

    /// Every isolated plugin instance (primaries and fallbacks) as `(role, plugin id, its
    /// host's status and time watch)`, in chain order.
    pub fn isolated(&self) -> Vec<(&str, &str, &HostStatus)> {
        let p = &self.parts;
        let mut out = Vec::new();
        fn add<'a, B>(
            out: &mut Vec<(&'a str, &'a str, &'a HostStatus)>,
            slot: &'a Slot<B>,
            host: impl Fn(&'a B) -> Option<&'a HostStatus>,
        ) {
            for (id, b) in slot.instances() {
                if let Some(h) = host(b) {
                    out.push((slot.role.as_str(), id, h));
                }
            }
        }
        for s in p.reactive.iter().chain(&p.deliberative) {
            add(&mut out, s, CheckedAvoidance::host);
        }
        for s in &p.modes {
            add(&mut out, s, CheckedGuidance::host);
        }
        add(&mut out, &p.velocity, CheckedRegulator::host);
        add(&mut out, &p.orientation, CheckedRegulator::host);
        add(&mut out, &p.allocator, CheckedAllocator::host);
        for e in &p.effectors {
            add(&mut out, &e.model, CheckedEffector::host);
        }
        out
    }

    /// Sets the time watch of every isolated call of the chain: its rule, and the limit of
    /// [`seahelm_host::isolate::OVERRUN_FACTOR`] × the call's time budget
    /// (docs/PLUGIN_API.md, "The tick watch").
    pub fn watch_time(&self, rule: TimeWatch) {
        let limit = seahelm_host::isolate::CALL_TIME_BUDGET * seahelm_host::isolate::OVERRUN_FACTOR;
        for (_, _, h) in self.isolated() {
            h.watch(rule, limit);
        }
    }

    /// Sets the time limit of every isolated call of the chain to `factor` × the call's time
    /// budget, keeping each host's rule (docs/PLUGIN_API.md, "The tick watch").
    pub fn limit_calls(&self, factor: u32) {
        let limit = seahelm_host::isolate::CALL_TIME_BUDGET * factor;
        for (_, _, h) in self.isolated() {
            let (rule, _) = h.watched();
            h.watch(rule, limit);
        }
    }

    /// The slot `id` names, as the names of its events.
    fn slot(&self, id: SlotId) -> Option<&dyn EventNames> {
        let p = &self.parts;
        let s: &dyn EventNames = match id {
            SlotId::Mode(i) => p.modes.get(i)?,
            SlotId::VelocityRegulator => &p.velocity,
            SlotId::OrientationRegulator => &p.orientation,
            SlotId::Reactive(i) => p.reactive.get(i)?,
            SlotId::Deliberative(i) => p.deliberative.get(i)?,
            SlotId::Allocation => &p.allocator,
            SlotId::Effector(i) => &p.effectors.get(i)?.model,
        };
        Some(s)
    }

    /// Emergency bypass: pass the vehicle's emergency commands straight to the actuators.
    /// Nothing else runs (paper Sec. 1, "direct access to actuators by-passing the control
    /// chain").
    pub fn emergency_output(
        &self,
        commands: [f64; MAX_EFFECTORS],
        input: &ChainInput,
    ) -> ChainOutput {
        ChainOutput {
            goal: input.goal,
            constraints: input.constraints,
            avoidance: AvoidanceStatus::Clear,
            recommendation: None,
            setpoints: Setpoints::INACTIVE,
            feedback: GuidanceFeedback::NONE,
            demand: Wrench::ZERO,
            allocation: AllocationResult::ZERO,
            allocated: Wrench::ZERO,
            fixed: Wrench::ZERO,
            commands,
            plugin_failed: false,
        }
    }

    /// Guidance `reset` is called only when a mode becomes active in its plane, before its `step`.
    pub fn tick(&mut self, input: &ChainInput) -> ChainOutput {
        let t = input.nav.time_s;
        let events = &mut self.events;
        let mut failed = false;

        // Avoidance (Sec. 4.2): reactive strategies in order, each on the previous one's
        // output; deliberative ones only when a reactive one signals failure.
        let mut av = AvoidanceOutput {
            goal: input.goal,
            constraints: input.constraints,
            status: AvoidanceStatus::Clear,
        };
        for s in self.parts.reactive.iter_mut() {
            let ain = AvoidanceInput {
                nav: input.nav,
                goal: av.goal,
                constraints: av.constraints,
            };
            let r = s.call(t, events, |b| {
                let mut out = AvoidanceOutput {
                    status: AvoidanceStatus::Clear,
                    ..av
                };
                b.react(&ain, &mut out)?;
                Ok(out)
            });
            match r {
                Some(out) => {
                    av = AvoidanceOutput {
                        status: worst(av.status, out.status),
                        ..out
                    }
                }
                None => failed = true,
            }
        }
        let mut recommendation = None;
        if av.status == AvoidanceStatus::Failure {
            let ain = AvoidanceInput {
                nav: input.nav,
                goal: av.goal,
                constraints: av.constraints,
            };
            for s in self.parts.deliberative.iter_mut() {
                let r = s.call(t, events, |b| {
                    let mut path = Path::EMPTY;
                    let has = b.propose(&ain, &mut path)?;
                    Ok(has.then_some(path))
                });
                match r {
                    Some(Some(path)) => {
                        recommendation = Some(path);
                        break;
                    }
                    Some(None) => {}
                    None => failed = true,
                }
            }
        }

        // Guidance (Sec. 4.3): one mode per plane. A mode is reset when it becomes active, so
        // no state leaks from an earlier use. Track changes are the mode's own business: the
        // integral of (9) belongs to one track, and the standard modes clear it when S or D
        // changes while keeping whatever smooths the heading demand across the switch.
        let gin = GuidanceInput {
            nav: input.nav,
            goal: av.goal,
            constraints: av.constraints,
            dt_s: input.dt_s,
        };
        let mut setpoints = Setpoints::INACTIVE;
        let mut feedback = GuidanceFeedback::NONE;
        for p in 0..PLANES.len() {
            let Some(slot) = self.parts.modes.get_mut(input.modes[p]) else {
                continue;
            };
            let reset = input.modes[p] != self.active_modes[p];
            self.active_modes[p] = input.modes[p];
            let r = slot.call(t, events, |b| {
                if reset {
                    b.reset()?;
                }
                let mut out = PlaneOutput::INACTIVE;
                b.step(&gin, &mut out)?;
                Ok(out)
            });
            match r {
                Some(out) => merge_plane(p, &out, &mut setpoints, &mut feedback),
                None => failed = true,
            }
        }

        // Regulators (Sec. 4.4): forces from velocity errors (13), moments from attitude (14).
        let rin = RegulatorInput {
            nav: input.nav,
            setpoints,
            dt_s: input.dt_s,
        };
        let mut demand = Wrench::ZERO;
        for (slot, dst) in [
            (&mut self.parts.velocity, &mut demand.force_n),
            (&mut self.parts.orientation, &mut demand.moment_nm),
        ] {
            let r = slot.call(t, events, |b| {
                let mut out = [0.0; 3];
                b.step(&rin, &mut out)?;
                Ok(out)
            });
            match r {
                Some(v) => *dst = v,
                None => failed = true,
            }
        }

        // Allocation (Sec. 4.5): the TCM keeps only the available effectors (18); the force
        // bounds come from the effector models at the current flow, so control-surface
        // authority is scheduled on speed.
        let flow = FlowState {
            speed_mps: input.nav.velocity_body_mps[0],
            density_kgpm3: self.parts.allocation.density_kgpm3,
        };
        let n = self.problem.n as usize;
        if self.problem.available[..n] != input.available[..n] {
            self.problem.available[..n].copy_from_slice(&input.available[..n]);
            self.problem.configuration_epoch += 1;
        }
        for (i, e) in self.parts.effectors.iter_mut().enumerate().take(n) {
            let g = e.geometry;
            let r = e.model.call(t, events, |b| {
                let lo = b.force(g.input_min, &flow)?;
                let hi = b.force(g.input_max, &flow)?;
                Ok((lo.min(hi), lo.max(hi)))
            });
            let (lo, hi) = r.unwrap_or((0.0, 0.0));
            self.problem.force_min_n[i] = lo;
            self.problem.force_max_n[i] = hi;
            // A failed model stays failed: the flag is raised on every tick, like any other
            // stage that has no working plugin left.
            if e.model.state() == SlotState::Failed {
                failed = true;
                if self.problem.available[i] {
                    self.problem.available[i] = false;
                    self.problem.configuration_epoch += 1;
                }
            }
        }
        // A stuck effector still pushes: the others are asked for τ_d − τ_f (fdi.rs).
        let fixed = super::fdi::fixed_wrench(
            &mut self.parts.effectors,
            &self.problem.tcm_columns,
            &input.fixed_inputs,
            &flow,
            t,
            events,
        );
        let d = demand.as_array();
        self.problem.demand = [0, 1, 2, 3, 4, 5].map(|k| d[k] - fixed[k]);
        let problem = self.problem;
        let allocation = self
            .parts
            .allocator
            .call(t, events, |b| {
                let mut out = AllocationResult::ZERO;
                b.solve(&problem, &mut out)?;
                Ok(out)
            })
            .unwrap_or_else(|| {
                failed = true;
                AllocationResult::ZERO
            });

        // Effector inverses and the clamp of (21), on actuator commands; the wrench actually
        // commanded is T·h(u*), (18).
        let mut commands = [0.0; MAX_EFFECTORS];
        let mut allocated = [0.0; 6];
        for (i, e) in self.parts.effectors.iter_mut().enumerate().take(n) {
            if !problem.available[i] {
                continue;
            }
            let g = e.geometry;
            let f = allocation.forces_n[i];
            let r = e.model.call(t, events, |b| {
                let u = b.command(f, &flow)?;
                let u = u.clamp(g.input_min, g.input_max);
                let f_real = b.force(u, &flow)?;
                Ok((u, f_real))
            });
            match r {
                Some((u, f_real)) => {
                    commands[i] = u;
                    for (a, c) in allocated.iter_mut().zip(problem.tcm_columns[i]) {
                        *a += c * f_real;
                    }
                }
                None => failed = true,
            }
        }

        ChainOutput {
            goal: av.goal,
            constraints: av.constraints,
            avoidance: av.status,
            recommendation,
            setpoints,
            feedback,
            demand,
            allocation,
            allocated: Wrench::from_array(allocated),
            fixed: Wrench::from_array(fixed),
            commands,
            plugin_failed: failed,
        }
    }
}

/// The chain names its slots, their plugins and its effectors, and tells its slots' faults.
impl EventNames for Chain {
    fn effector_name(&self, effector: usize) -> &str {
        self.parts
            .effectors
            .get(effector)
            .map_or("?", |e| e.name.as_str())
    }

    fn slot_role(&self, slot: SlotId) -> &str {
        self.slot(slot).map_or("", |s| s.slot_role(slot))
    }

    fn plugin_id(&self, slot: SlotId, instance: Instance) -> &str {
        self.slot(slot).map_or("", |s| s.plugin_id(slot, instance))
    }

    fn write_fault_reason(
        &self,
        slot: SlotId,
        instance: Instance,
        f: &mut fmt::Formatter<'_>,
    ) -> fmt::Result {
        match self.slot(slot) {
            Some(s) => s.write_fault_reason(slot, instance, f),
            None => Ok(()),
        }
    }
}

fn worst(a: AvoidanceStatus, b: AvoidanceStatus) -> AvoidanceStatus {
    let rank = |s| match s {
        AvoidanceStatus::Clear => 0,
        AvoidanceStatus::Modified => 1,
        AvoidanceStatus::Failure => 2,
    };
    if rank(b) > rank(a) {
        b
    } else {
        a
    }
}

/// Copies the DOFs a plane owns: frontal → roll; vertical → heave, pitch; horizontal →
/// surge, sway, yaw. A mode that writes outside its plane is ignored there.
fn merge_plane(plane: usize, out: &PlaneOutput, sp: &mut Setpoints, fb: &mut GuidanceFeedback) {
    let s = &out.setpoints;
    match plane {
        0 => sp.angular[0] = s.angular[0],
        1 => {
            sp.linear[2] = s.linear[2];
            sp.angular[1] = s.angular[1];
            fb.depth_error_m = out.feedback.depth_error_m;
        }
        _ => {
            sp.linear[0] = s.linear[0];
            sp.linear[1] = s.linear[1];
            sp.angular[2] = s.angular[2];
            fb.range_to_go_m = out.feedback.range_to_go_m;
            fb.cross_track_m = out.feedback.cross_track_m;
        }
    }
}
