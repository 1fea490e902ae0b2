//! The five plugin kinds behind one interface, so that the generic checks (determinism,
//! finite sweep, non-finite inputs, time budget, allocations) are written once. Runs in the
//! conformance child only.
//!
//! Inputs are generated in physically sensible ranges (docs/CONFORMANCE.md, "Sweeps"): a
//! valid input is one an executive could really pass, so an error on it is a failure.

use abi_stable::std_types::{ROption, RResult};
use seahelm_common::rng::Rng;
use seahelm_host::{finite, LoadedModule};
use seahelm_plugin_api::*;
use seahelm_vehicle::Vehicle;
use std::f64::consts::PI;

/// Records a caught panic for `no_panic`, and converts the result.
pub fn rr<T>(r: RResult<T, PluginError>) -> Result<T, PluginError> {
    recorded(r.into_result())
}

/// `r`, with a panic it reports recorded for the report.
fn recorded<T>(r: Result<T, PluginError>) -> Result<T, PluginError> {
    if let Err(e) = &r {
        if e.kind == ErrorKind::Panic {
            super::child::record_panic(e.message.as_str());
        }
    }
    r
}

/// A plugin instance of one kind, as the generic checks see it.
pub trait Subject: Sized {
    type In: Copy + std::fmt::Debug;
    type Out: Copy + std::fmt::Debug;
    fn construct(m: &LoadedModule, id: &str, params: &str) -> Result<Self, PluginError>;
    /// An output buffer before the call.
    fn blank() -> Self::Out;
    /// The tick-path call.
    fn call(&mut self, input: &Self::In, out: &mut Self::Out) -> Result<(), PluginError>;
    fn reset(&mut self) -> Result<(), PluginError>;
    /// The tick-path call for a check that reads its output: a non-finite output (what the
    /// executive faults on, [`Subject::non_finite`]) is an error, so that no check can pass
    /// on NaN — a NaN compares false with every bound and would "settle" any comparison.
    fn call_finite(&mut self, input: &Self::In, out: &mut Self::Out) -> Result<(), PluginError> {
        self.call(input, out)?;
        match Self::non_finite(out) {
            None => Ok(()),
            Some(what) => Err(PluginError::new(
                seahelm_plugin_api::ErrorKind::Internal,
                format!("non-finite {what} in the output (a fault in the executive)"),
            )),
        }
    }
    /// `n` valid, finite inputs, in the order a run would pass them.
    fn inputs(
        &mut self,
        rng: &mut Rng,
        role: PluginRole,
        n: usize,
    ) -> Result<Vec<Self::In>, PluginError>;
    /// What is non-finite in `out`, if anything: exactly what the executive faults on
    /// ([`seahelm_host::finite`]).
    fn non_finite(out: &Self::Out) -> Option<&'static str>;
    /// The output as bits, for bit-identical comparison.
    fn bits(out: &Self::Out, into: &mut Vec<u64>);
    /// `input` with one field at a time made NaN, +∞ or −∞, each with the field's name.
    fn poisoned(input: &Self::In) -> Vec<(String, Self::In)>;
}

const POISONS: [(&str, f64); 3] = [
    ("NaN", f64::NAN),
    ("+inf", f64::INFINITY),
    ("-inf", f64::NEG_INFINITY),
];

/// A named field setter, for the poisoned inputs.
type Field<T> = (&'static str, fn(&mut T, f64));

fn poison_all<T: Copy>(base: &T, fields: &[Field<T>]) -> Vec<(String, T)> {
    let mut out = Vec::with_capacity(fields.len() * POISONS.len());
    for (name, set) in fields {
        for (pname, v) in POISONS {
            let mut x = *base;
            set(&mut x, v);
            out.push((format!("{name} = {pname}"), x));
        }
    }
    out
}

fn opt_bits(o: &ROption<f64>) -> u64 {
    match o {
        ROption::RSome(v) => v.to_bits(),
        ROption::RNone => 0x7ff8_dead_beef_0001,
    }
}

// ---------------------------------------------------------------------------- inputs

/// A vehicle somewhere in a 4 km box, 0–300 m deep, near level, cruising.
pub fn random_nav(rng: &mut Rng, time_s: f64) -> NavState {
    NavState {
        time_s,
        lat_deg: rng.range(-60.0, 60.0),
        lon_deg: rng.range(-180.0, 180.0),
        position_ned_m: [
            rng.range(-2000.0, 2000.0),
            rng.range(-2000.0, 2000.0),
            rng.range(0.0, 300.0),
        ],
        euler_rad: [
            rng.range(-0.3, 0.3),
            rng.range(-0.4, 0.4),
            rng.range(-PI, PI),
        ],
        velocity_body_mps: [
            rng.range(0.0, 2.5),
            rng.range(-0.3, 0.3),
            rng.range(-0.3, 0.3),
        ],
        angular_velocity_body_radps: [
            rng.range(-0.2, 0.2),
            rng.range(-0.2, 0.2),
            rng.range(-0.3, 0.3),
        ],
        altitude_m: if rng.chance(0.7) {
            ROption::RSome(rng.range(0.5, 150.0))
        } else {
            ROption::RNone
        },
        source: NavSource::Ins,
    }
}

pub fn random_goal(rng: &mut Rng) -> Goal {
    Goal {
        start_ne_m: [rng.range(-2000.0, 2000.0), rng.range(-2000.0, 2000.0)],
        destination_ne_m: [rng.range(-2000.0, 2000.0), rng.range(-2000.0, 2000.0)],
        target_depth_m: rng.range(0.0, 300.0),
        cruise_speed_mps: rng.range(0.2, 2.5),
        heading_rad: if rng.chance(0.3) {
            ROption::RSome(rng.range(-PI, PI))
        } else {
            ROption::RNone
        },
        roll_rad: rng.range(-0.1, 0.1),
    }
}

pub fn random_constraints(rng: &mut Rng) -> Constraints {
    Constraints {
        timeout_s: if rng.chance(0.5) {
            f64::INFINITY
        } else {
            rng.range(60.0, 36_000.0)
        },
        depth_tolerance_m: rng.range(0.5, 5.0),
        acceptance_radius_m: rng.range(2.0, 50.0),
        pitch_min_rad: rng.range(-0.7, -0.05),
        pitch_max_rad: rng.range(0.05, 0.7),
        heave_min_mps: rng.range(-0.8, -0.05),
        heave_max_mps: rng.range(0.05, 0.8),
        min_altitude_m: if rng.chance(0.5) {
            0.0
        } else {
            rng.range(1.0, 30.0)
        },
    }
}

fn random_setpoints(rng: &mut Rng) -> Setpoints {
    let mut s = Setpoints::INACTIVE;
    let lin = [(0.0, 2.5), (-0.3, 0.3), (-0.3, 0.3)];
    let ang = [(-0.2, 0.2), (-0.4, 0.4), (-PI, PI)];
    for (sp, (lo, hi)) in s.linear.iter_mut().zip(lin) {
        if rng.chance(0.8) {
            *sp = Setpoint::active(rng.range(lo, hi));
        }
    }
    for (sp, (lo, hi)) in s.angular.iter_mut().zip(ang) {
        if rng.chance(0.8) {
            *sp = Setpoint::active(rng.range(lo, hi));
        }
    }
    s
}

/// The AH-1 (paper Sec. 2) of `vehicles/ah1.yaml`: three vertical thrusters, one lateral,
/// two forward, as an allocation problem with ±`bound_n` force bounds, every effector
/// available, all DOFs selected.
pub fn ah1_problem(bound_n: f64) -> AllocationProblem {
    static AH1: std::sync::OnceLock<Vehicle> = std::sync::OnceLock::new();
    let vehicle = AH1.get_or_init(|| {
        // The file is compiled in and validated by seahelm-vehicle's tests of every shipped
        // vehicle, so it always loads.
        Vehicle::from_yaml(include_str!("../../vehicles/ah1.yaml"), "vehicles/ah1.yaml")
            .expect("vehicles/ah1.yaml is a valid vehicle")
    });
    let mut p = AllocationProblem::EMPTY;
    p.n = vehicle.effectors.len() as u32;
    p.tcm_columns = vehicle.tcm_columns();
    for i in 0..vehicle.effectors.len() {
        p.available[i] = true;
        p.force_min_n[i] = -bound_n;
        p.force_max_n[i] = bound_n;
    }
    p
}

/// τ = T·f over the available effectors of `p` (17)–(18), [X, Y, Z, K, M, N].
pub fn wrench_of(p: &AllocationProblem, forces: &[f64; MAX_EFFECTORS]) -> [f64; 6] {
    let mut tau = [0.0; 6];
    let n = (p.n as usize).min(MAX_EFFECTORS);
    for ((col, avail), f) in p.tcm_columns.iter().zip(&p.available).zip(forces).take(n) {
        if *avail {
            for (t, c) in tau.iter_mut().zip(col) {
                *t += c * f;
            }
        }
    }
    tau
}

// ---------------------------------------------------------------------------- guidance

pub struct GuidanceSubject(pub GuidanceBox);

impl Subject for GuidanceSubject {
    type In = GuidanceInput;
    type Out = PlaneOutput;

    fn construct(m: &LoadedModule, id: &str, params: &str) -> Result<Self, PluginError> {
        recorded(m.new_guidance(id, params, HostServices::SILENT)).map(GuidanceSubject)
    }
    fn blank() -> PlaneOutput {
        PlaneOutput::INACTIVE
    }
    fn call(&mut self, i: &GuidanceInput, o: &mut PlaneOutput) -> Result<(), PluginError> {
        rr(self.0.step(i, o))
    }
    fn reset(&mut self) -> Result<(), PluginError> {
        rr(self.0.reset())
    }
    fn inputs(
        &mut self,
        rng: &mut Rng,
        _: PluginRole,
        n: usize,
    ) -> Result<Vec<GuidanceInput>, PluginError> {
        let mut t = 0.0;
        Ok((0..n)
            .map(|_| {
                let dt_s = rng.range(0.05, 1.0);
                t += dt_s;
                GuidanceInput {
                    nav: random_nav(rng, t),
                    goal: random_goal(rng),
                    constraints: random_constraints(rng),
                    dt_s,
                }
            })
            .collect())
    }
    fn non_finite(o: &PlaneOutput) -> Option<&'static str> {
        finite::plane_output(o)
    }
    fn bits(o: &PlaneOutput, into: &mut Vec<u64>) {
        for sp in o.setpoints.linear.iter().chain(&o.setpoints.angular) {
            into.push(sp.value.to_bits());
            into.push(u64::from(sp.active));
        }
        into.push(opt_bits(&o.feedback.depth_error_m));
        into.push(opt_bits(&o.feedback.range_to_go_m));
        into.push(opt_bits(&o.feedback.cross_track_m));
    }
    fn poisoned(i: &GuidanceInput) -> Vec<(String, GuidanceInput)> {
        let fields: &[Field<GuidanceInput>] = &[
            ("nav.position_ned_m[0]", |i, v| i.nav.position_ned_m[0] = v),
            ("nav.position_ned_m[1]", |i, v| i.nav.position_ned_m[1] = v),
            ("nav.position_ned_m[2]", |i, v| i.nav.position_ned_m[2] = v),
            ("nav.euler_rad[0]", |i, v| i.nav.euler_rad[0] = v),
            ("nav.euler_rad[1]", |i, v| i.nav.euler_rad[1] = v),
            ("nav.euler_rad[2]", |i, v| i.nav.euler_rad[2] = v),
            ("nav.velocity_body_mps[0]", |i, v| {
                i.nav.velocity_body_mps[0] = v
            }),
            ("nav.velocity_body_mps[2]", |i, v| {
                i.nav.velocity_body_mps[2] = v
            }),
            ("nav.altitude_m", |i, v| {
                i.nav.altitude_m = ROption::RSome(v)
            }),
            ("goal.start_ne_m[0]", |i, v| i.goal.start_ne_m[0] = v),
            ("goal.destination_ne_m[1]", |i, v| {
                i.goal.destination_ne_m[1] = v
            }),
            ("goal.target_depth_m", |i, v| i.goal.target_depth_m = v),
            ("goal.cruise_speed_mps", |i, v| i.goal.cruise_speed_mps = v),
            ("goal.heading_rad", |i, v| {
                i.goal.heading_rad = ROption::RSome(v)
            }),
            ("goal.roll_rad", |i, v| i.goal.roll_rad = v),
            ("constraints.pitch_min_rad", |i, v| {
                i.constraints.pitch_min_rad = v
            }),
            ("constraints.pitch_max_rad", |i, v| {
                i.constraints.pitch_max_rad = v
            }),
            ("constraints.heave_min_mps", |i, v| {
                i.constraints.heave_min_mps = v
            }),
            ("constraints.heave_max_mps", |i, v| {
                i.constraints.heave_max_mps = v
            }),
            ("dt_s", |i, v| i.dt_s = v),
        ];
        poison_all(i, fields)
    }
}

// --------------------------------------------------------------------------- regulator

pub struct RegulatorSubject(pub RegulatorBox);

impl Subject for RegulatorSubject {
    type In = RegulatorInput;
    type Out = Vec3;

    fn construct(m: &LoadedModule, id: &str, params: &str) -> Result<Self, PluginError> {
        recorded(m.new_regulator(id, params, HostServices::SILENT)).map(RegulatorSubject)
    }
    fn blank() -> Vec3 {
        [0.0; 3]
    }
    fn call(&mut self, i: &RegulatorInput, o: &mut Vec3) -> Result<(), PluginError> {
        rr(self.0.step(i, o))
    }
    fn reset(&mut self) -> Result<(), PluginError> {
        rr(self.0.reset())
    }
    fn inputs(
        &mut self,
        rng: &mut Rng,
        _: PluginRole,
        n: usize,
    ) -> Result<Vec<RegulatorInput>, PluginError> {
        let mut t = 0.0;
        Ok((0..n)
            .map(|_| {
                let dt_s = rng.range(0.05, 1.0);
                t += dt_s;
                RegulatorInput {
                    nav: random_nav(rng, t),
                    setpoints: random_setpoints(rng),
                    dt_s,
                }
            })
            .collect())
    }
    fn non_finite(o: &Vec3) -> Option<&'static str> {
        finite::regulator_output(o)
    }
    fn bits(o: &Vec3, into: &mut Vec<u64>) {
        into.extend(o.iter().map(|x| x.to_bits()));
    }
    fn poisoned(i: &RegulatorInput) -> Vec<(String, RegulatorInput)> {
        let fields: &[Field<RegulatorInput>] = &[
            ("nav.velocity_body_mps[0]", |i, v| {
                i.nav.velocity_body_mps[0] = v
            }),
            ("nav.velocity_body_mps[1]", |i, v| {
                i.nav.velocity_body_mps[1] = v
            }),
            ("nav.velocity_body_mps[2]", |i, v| {
                i.nav.velocity_body_mps[2] = v
            }),
            ("nav.euler_rad[0]", |i, v| i.nav.euler_rad[0] = v),
            ("nav.euler_rad[1]", |i, v| i.nav.euler_rad[1] = v),
            ("nav.euler_rad[2]", |i, v| i.nav.euler_rad[2] = v),
            ("nav.angular_velocity_body_radps[2]", |i, v| {
                i.nav.angular_velocity_body_radps[2] = v
            }),
            ("setpoints.linear[0]", |i, v| {
                i.setpoints.linear[0] = Setpoint::active(v)
            }),
            ("setpoints.linear[2]", |i, v| {
                i.setpoints.linear[2] = Setpoint::active(v)
            }),
            ("setpoints.angular[1]", |i, v| {
                i.setpoints.angular[1] = Setpoint::active(v)
            }),
            ("setpoints.angular[2]", |i, v| {
                i.setpoints.angular[2] = Setpoint::active(v)
            }),
            ("dt_s", |i, v| i.dt_s = v),
        ];
        poison_all(i, fields)
    }
}

// --------------------------------------------------------------------------- avoidance

pub struct AvoidanceSubject(pub AvoidanceBox);

pub const AVOIDANCE_BLANK: AvoidanceOutput = AvoidanceOutput {
    goal: Goal::IDLE,
    constraints: Constraints::DEFAULT,
    status: AvoidanceStatus::Clear,
};

impl Subject for AvoidanceSubject {
    type In = AvoidanceInput;
    type Out = AvoidanceOutput;

    fn construct(m: &LoadedModule, id: &str, params: &str) -> Result<Self, PluginError> {
        recorded(m.new_avoidance(id, params, HostServices::SILENT)).map(AvoidanceSubject)
    }
    fn blank() -> AvoidanceOutput {
        AVOIDANCE_BLANK
    }
    fn call(&mut self, i: &AvoidanceInput, o: &mut AvoidanceOutput) -> Result<(), PluginError> {
        rr(self.0.react(i, o))
    }
    fn reset(&mut self) -> Result<(), PluginError> {
        rr(self.0.reset())
    }
    fn inputs(
        &mut self,
        rng: &mut Rng,
        _: PluginRole,
        n: usize,
    ) -> Result<Vec<AvoidanceInput>, PluginError> {
        let mut t = 0.0;
        Ok((0..n)
            .map(|_| {
                t += 0.1;
                AvoidanceInput {
                    nav: random_nav(rng, t),
                    goal: random_goal(rng),
                    constraints: random_constraints(rng),
                }
            })
            .collect())
    }
    fn non_finite(o: &AvoidanceOutput) -> Option<&'static str> {
        finite::avoidance_output(o)
    }
    fn bits(o: &AvoidanceOutput, into: &mut Vec<u64>) {
        let g = &o.goal;
        into.extend(
            g.start_ne_m
                .iter()
                .chain(&g.destination_ne_m)
                .map(|x| x.to_bits()),
        );
        into.extend([g.target_depth_m, g.cruise_speed_mps, g.roll_rad].map(f64::to_bits));
        into.push(opt_bits(&g.heading_rad));
        let c = &o.constraints;
        into.extend(
            [
                c.timeout_s,
                c.depth_tolerance_m,
                c.acceptance_radius_m,
                c.pitch_min_rad,
                c.pitch_max_rad,
                c.heave_min_mps,
                c.heave_max_mps,
                c.min_altitude_m,
            ]
            .map(f64::to_bits),
        );
        into.push(o.status as u64);
    }
    fn poisoned(i: &AvoidanceInput) -> Vec<(String, AvoidanceInput)> {
        let fields: &[Field<AvoidanceInput>] = &[
            ("nav.position_ned_m[2]", |i, v| i.nav.position_ned_m[2] = v),
            ("nav.altitude_m", |i, v| {
                i.nav.altitude_m = ROption::RSome(v)
            }),
            ("nav.euler_rad[1]", |i, v| i.nav.euler_rad[1] = v),
            ("goal.target_depth_m", |i, v| i.goal.target_depth_m = v),
            ("goal.destination_ne_m[0]", |i, v| {
                i.goal.destination_ne_m[0] = v
            }),
            ("constraints.min_altitude_m", |i, v| {
                i.constraints.min_altitude_m = v
            }),
        ];
        poison_all(i, fields)
    }
}

// -------------------------------------------------------------------------- allocation

pub struct AllocatorSubject(pub AllocatorBox);

/// Force bound of every AH-1 thruster in the allocation sweeps, N.
pub const AH1_BOUND_N: f64 = 40.0;

impl Subject for AllocatorSubject {
    type In = AllocationProblem;
    type Out = AllocationResult;

    fn construct(m: &LoadedModule, id: &str, params: &str) -> Result<Self, PluginError> {
        recorded(m.new_allocator(id, params, HostServices::SILENT)).map(AllocatorSubject)
    }
    fn blank() -> AllocationResult {
        AllocationResult::ZERO
    }
    fn call(&mut self, i: &AllocationProblem, o: &mut AllocationResult) -> Result<(), PluginError> {
        rr(self.0.solve(i, o))
    }
    fn reset(&mut self) -> Result<(), PluginError> {
        rr(self.0.reset())
    }
    /// AH-1 problems: the configuration (availability, DOF selection) changes on 0.5 % of
    /// the calls, as after an actuator fault, with the epoch bumped each time as the executive
    /// does (so the p99 of `time_budget` is the steady-state cost, not the refactorisation);
    /// demands are T·f for forces up to 1.5× the bounds, so some are infeasible.
    fn inputs(
        &mut self,
        rng: &mut Rng,
        _: PluginRole,
        n: usize,
    ) -> Result<Vec<AllocationProblem>, PluginError> {
        let mut p = ah1_problem(AH1_BOUND_N);
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            if rng.chance(0.005) {
                p.configuration_epoch += 1;
                for i in 0..p.n as usize {
                    p.available[i] = !rng.chance(0.1);
                }
                p.dof_selected = [true; 6];
                if rng.chance(0.3) {
                    p.dof_selected[3] = false;
                    p.dof_selected[4] = false;
                }
            }
            let mut f = [0.0; MAX_EFFECTORS];
            for x in f.iter_mut().take(p.n as usize) {
                *x = rng.range(-1.5, 1.5) * AH1_BOUND_N;
            }
            p.demand = wrench_of(&p, &f);
            out.push(p);
        }
        Ok(out)
    }
    fn non_finite(o: &AllocationResult) -> Option<&'static str> {
        finite::allocation_result(o)
    }
    fn bits(o: &AllocationResult, into: &mut Vec<u64>) {
        into.extend(o.forces_n.iter().chain(&o.achieved).map(|x| x.to_bits()));
        into.extend(o.dof_lost.iter().map(|b| u64::from(*b)));
        into.push(u64::from(o.saturated));
    }
    fn poisoned(i: &AllocationProblem) -> Vec<(String, AllocationProblem)> {
        let fields: &[Field<AllocationProblem>] = &[
            ("demand[0]", |p, v| p.demand[0] = v),
            ("demand[5]", |p, v| p.demand[5] = v),
            ("tcm_columns[1][2]", |p, v| {
                p.tcm_columns[1][2] = v;
                p.configuration_epoch += 1;
            }),
            ("weights[2]", |p, v| {
                p.weights[2] = v;
                p.configuration_epoch += 1;
            }),
            ("force_max_n[0]", |p, v| p.force_max_n[0] = v),
            ("force_min_n[3]", |p, v| p.force_min_n[3] = v),
        ];
        // Restore the configuration epoch afterwards so the recovery call re-factorises.
        poison_all(i, fields)
    }
}

// ---------------------------------------------------------------------------- effector

pub struct EffectorSubject(pub EffectorBox);

/// One effector call: f = h(u) (`inverse` false, `value` = u) or u = h⁻¹(f).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectorCall {
    pub inverse: bool,
    pub value: f64,
    pub flow: FlowState,
}

impl EffectorSubject {
    /// The input bounds, clipped to ±1000 where infinite so that they can be sampled.
    pub fn sample_bounds(&mut self) -> Result<[f64; 2], PluginError> {
        let b = rr(self.0.input_bounds())?;
        if b[0].is_nan() || b[1].is_nan() || b[0] >= b[1] {
            return Err(PluginError::new(
                ErrorKind::Internal,
                format!("input bounds [{}, {}] are not an interval", b[0], b[1]),
            ));
        }
        Ok([b[0].max(-1000.0), b[1].min(1000.0)])
    }
}

impl Subject for EffectorSubject {
    type In = EffectorCall;
    type Out = f64;

    fn construct(m: &LoadedModule, id: &str, params: &str) -> Result<Self, PluginError> {
        recorded(m.new_effector(id, params, HostServices::SILENT)).map(EffectorSubject)
    }
    fn blank() -> f64 {
        0.0
    }
    fn call(&mut self, i: &EffectorCall, o: &mut f64) -> Result<(), PluginError> {
        *o = if i.inverse {
            rr(self.0.command(i.value, &i.flow))?
        } else {
            rr(self.0.force(i.value, &i.flow))?
        };
        Ok(())
    }
    fn reset(&mut self) -> Result<(), PluginError> {
        Ok(())
    }
    /// Half forward calls at commands inside the bounds, half inverse calls at forces
    /// between h(u_min) and h(u_max), at flow speeds 0.3–3 m/s in sea water.
    fn inputs(
        &mut self,
        rng: &mut Rng,
        _: PluginRole,
        n: usize,
    ) -> Result<Vec<EffectorCall>, PluginError> {
        let [lo, hi] = self.sample_bounds()?;
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let flow = FlowState {
                speed_mps: rng.range(0.3, 3.0),
                density_kgpm3: rng.range(1000.0, 1030.0),
            };
            let call = if k % 2 == 0 {
                EffectorCall {
                    inverse: false,
                    value: rng.range(lo, hi),
                    flow,
                }
            } else {
                let f0 = rr(self.0.force(lo, &flow))?;
                let f1 = rr(self.0.force(hi, &flow))?;
                EffectorCall {
                    inverse: true,
                    value: rng.range(f0.min(f1), f0.max(f1)),
                    flow,
                }
            };
            out.push(call);
        }
        Ok(out)
    }
    fn non_finite(o: &f64) -> Option<&'static str> {
        finite::effector_output(*o, "result")
    }
    fn bits(o: &f64, into: &mut Vec<u64>) {
        into.push(o.to_bits());
    }
    fn poisoned(i: &EffectorCall) -> Vec<(String, EffectorCall)> {
        let fields: &[Field<EffectorCall>] = &[
            ("command or force", |c, v| c.value = v),
            ("flow.speed_mps", |c, v| c.flow.speed_mps = v),
            ("flow.density_kgpm3", |c, v| c.flow.density_kgpm3 = v),
        ];
        let mut out = poison_all(i, fields);
        // Both directions, whatever `i` was.
        let mut other = *i;
        other.inverse = !i.inverse;
        out.extend(poison_all(&other, fields));
        out
    }
}

// ---------------------------------------------------------------------------- isolated

/// A subject whose instance a plugin host process serves, as in a flight with
/// `isolation: process` (the `survives_isolation` check).
pub trait Hosted: Subject {
    const KIND: PluginKind;
    /// The subject over the host's proxy (the same `*Ffi` box as in-process).
    fn hosted(host: seahelm_host::isolate::Isolated) -> Self;
}

macro_rules! hosted {
    ($subject:ident, $kind:ident, $to:ident) => {
        impl Hosted for $subject {
            const KIND: PluginKind = PluginKind::$kind;
            fn hosted(host: seahelm_host::isolate::Isolated) -> Self {
                $subject(traits::$to::from_value(
                    host,
                    abi_stable::sabi_trait::TD_Opaque,
                ))
            }
        }
    };
}

hosted!(GuidanceSubject, Guidance, GuidanceFfi_TO);
hosted!(RegulatorSubject, Regulator, RegulatorFfi_TO);
hosted!(AvoidanceSubject, Avoidance, AvoidanceFfi_TO);
hosted!(AllocatorSubject, Allocation, AllocatorFfi_TO);
hosted!(EffectorSubject, Effector, EffectorFfi_TO);
