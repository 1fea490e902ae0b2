//! The built-in 6-DOF simulator: plant dynamics, actuators with
//! position feedback, environment (current, seabed, sea surface), sensors and fault injection.
//!
//! Integration is fixed-step RK4 over x = [η; ν] ([`dynamics`]); actuator positions advance
//! before each step ([`actuators`]) and are held over it. The default physics step is
//! [`DEFAULT_DT_S`]. Runs are deterministic: the same vehicle, environment, faults, seed and
//! command sequence give bit-identical truth and sensor readings. After construction
//! `step` and `sensors` allocate nothing.
//!
//! Boundaries (documented choice):
//! - Sea surface: the CG cannot rise above depth 0. At the surface the depth is clamped to 0
//!   and any upward (NED) velocity is removed; buoyancy keeps pressing the vehicle against
//!   the surface, like a vehicle floating with its reserve buoyancy out of the water. Control
//!   surfaces lose half their authority at the surface ([`dynamics::Plant::surface_factor`]).
//! - Seabed: the vehicle cannot go below it; on contact the depth is clamped and downward
//!   velocity removed (a grounding, visible as zero altitude in the truth).

pub mod actuators;
pub mod dynamics;
pub mod environment;
pub mod faults;
pub mod replay;
pub mod scenario;
pub use seahelm_common::rng;
pub mod sensors;

pub use environment::{
    Bathymetry, Current, CurrentPoint, Environment, EnvironmentSpec, Seabed, SeabedSpec,
};
pub use faults::{Fault, FaultKind, SensorId};
pub use sensors::{AhrsReading, DepthReading, DvlReading, InsReading, PositionFix, SensorReadings};

use actuators::{ActuatorFault, Actuators};
use dynamics::{Inputs, Plant, State, Vec6};
use nalgebra::Vector3;
use seahelm_common::geodesy::TangentPlane;
use seahelm_common::readings::ActuatorHealth;
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::Vehicle;
use sensors::{SensorFault, SensorFaultKind, SensorModels, Snapshot};

/// Default physics step, s.
pub const DEFAULT_DT_S: f64 = 0.01;
/// The smallest step the latency buffer is sized for, s; with smaller steps the longest
/// sensor latencies are clamped to the oldest stored sample.
pub const MIN_DT_S: f64 = 0.001;

/// Why a simulator could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error("simulation: faults[{index}]: {message}")]
    Fault { index: usize, message: String },
    #[error("simulation: {0}")]
    Vehicle(String),
}

pub use seahelm_vehicle_io::Truth;

#[derive(Debug, Clone, PartialEq)]
enum Action {
    Dead(usize),
    Stuck(usize, Option<f64>),
    Reduced(usize, f64),
    Current(Current),
}

/// The simulator.
pub struct Simulator {
    vehicle: Vehicle,
    plant: Plant,
    actuators: Actuators,
    x: State,
    time: f64,
    env: Environment,
    current: Current,
    plane: TangentPlane,
    /// Actuator and current faults by start time; `next_action` is the first not yet applied.
    actions: Vec<(f64, Action)>,
    next_action: usize,
    sensor_faults: Vec<SensorFault>,
    sensors: SensorModels,
    surface_time: f64,
    history: Vec<Snapshot>,
    history_head: usize,
    history_len: usize,
    forces: [f64; MAX_EFFECTORS],
    wrench: Vec6,
    /// Actuator position feedback: its own random stream and 1σ per effector (rad, rad/s).
    feedback_rng: rng::Rng,
    feedback_std: [f64; MAX_EFFECTORS],
    /// The health monitors' report delay, s (`None`: the vehicle has none).
    health_delay_s: Option<f64>,
    /// When each effector died or jammed, s (∞: never).
    failed_at_s: [f64; MAX_EFFECTORS],
    /// The monitors' last reports, which a frozen monitor repeats.
    last_health: [ActuatorHealth; MAX_EFFECTORS],
    /// When the leak detector gets wet (a `leak` fault), s.
    leak_at_s: f64,
}

impl Simulator {
    /// A simulator for `vehicle` at rest at the origin, at the surface, heading north.
    pub fn new(
        vehicle: &Vehicle,
        env: Environment,
        faults: Vec<Fault>,
        seed: u64,
    ) -> Result<Simulator, SimError> {
        let plant = Plant::new(vehicle).map_err(SimError::Vehicle)?;
        let mut actions = Vec::new();
        let mut sensor_faults = Vec::new();
        let mut leak_at_s = f64::INFINITY;
        for (index, f) in faults.iter().enumerate() {
            let err = |message: String| SimError::Fault { index, message };
            if !f.at_s.is_finite() || f.at_s < 0.0 {
                return Err(err(format!("at_s must be ≥ 0 s, got {}", f.at_s)));
            }
            let until = match f.duration_s {
                Some(d) if d.is_finite() && d > 0.0 => f.at_s + d,
                Some(d) => return Err(err(format!("duration_s must be > 0 s, got {d}"))),
                None => f64::INFINITY,
            };
            let find = |name: &str| {
                vehicle
                    .effectors
                    .iter()
                    .position(|e| e.name == name)
                    .ok_or_else(|| {
                        err(format!(
                            "{} has no effector named `{name}`{}",
                            vehicle.spec.name,
                            seahelm_common::suggest::did_you_mean(
                                name,
                                vehicle.effectors.iter().map(|e| e.name.as_str())
                            )
                        ))
                    })
            };
            let sensor = |id: SensorId, kind| -> Result<SensorFault, SimError> {
                let s = &vehicle.spec.sensors;
                let fitted = match id {
                    SensorId::Depth | SensorId::Ahrs => true,
                    SensorId::Dvl => s.dvl.is_some(),
                    SensorId::Ins => s.ins.is_some(),
                    SensorId::Gps => s.gps.is_some(),
                    SensorId::Usbl => s.usbl.is_some(),
                    SensorId::ActuatorHealth => s.actuator_health.is_some(),
                };
                if !fitted && id == SensorId::ActuatorHealth {
                    return Err(err(format!(
                        "{} has no actuator health monitors (`sensors.actuator_health` of its \
                         vehicle file)",
                        vehicle.spec.name
                    )));
                }
                if !fitted {
                    return Err(err(format!("{} has no {id:?} sensor", vehicle.spec.name)));
                }
                Ok(SensorFault {
                    sensor: id,
                    from_s: f.at_s,
                    until_s: until,
                    kind,
                })
            };
            match &f.kind {
                FaultKind::ActuatorDead { effector } => {
                    actions.push((f.at_s, Action::Dead(find(effector)?)))
                }
                FaultKind::ActuatorStuck {
                    effector,
                    value_deg,
                    value_rad_s,
                } => {
                    let i = find(effector)?;
                    let e = &vehicle.effectors[i];
                    let value = match (e.is_thruster(), value_deg, value_rad_s) {
                        (_, None, None) => None,
                        (true, None, Some(v)) => Some(*v),
                        (false, Some(v), None) => Some(v.to_radians()),
                        _ => {
                            return Err(err(format!(
                                "give `value_rad_s` for a thruster or `value_deg` for a control surface (`{effector}`)"
                            )))
                        }
                    };
                    if let Some(v) = value {
                        if !(e.bounds[0]..=e.bounds[1]).contains(&v) {
                            return Err(err(format!(
                                "stuck value is outside the bounds of `{effector}`"
                            )));
                        }
                    }
                    actions.push((f.at_s, Action::Stuck(i, value)));
                }
                FaultKind::ActuatorReduced { effector, factor } => {
                    if !(0.0..=1.0).contains(factor) {
                        return Err(err(format!("factor must be in [0, 1], got {factor}")));
                    }
                    actions.push((f.at_s, Action::Reduced(find(effector)?, *factor)));
                }
                FaultKind::SensorFrozen { sensor: id } => {
                    sensor_faults.push(sensor(*id, SensorFaultKind::Frozen)?)
                }
                FaultKind::SensorNan { sensor: id } => {
                    sensor_faults.push(sensor(*id, SensorFaultKind::Nan)?)
                }
                FaultKind::SensorDropout { sensor: id } => {
                    sensor_faults.push(sensor(*id, SensorFaultKind::Dropout)?)
                }
                FaultKind::SensorJump { sensor: id, offset } => {
                    if *id == SensorId::ActuatorHealth {
                        return Err(err(
                            "a jump does not apply to the actuator health monitors: they \
                             report a flag (use frozen, nan or dropout)"
                                .into(),
                        ));
                    }
                    if offset.iter().any(|x| !x.is_finite()) {
                        return Err(err("offset must be finite".into()));
                    }
                    sensor_faults.push(sensor(*id, SensorFaultKind::Jump(*offset))?)
                }
                FaultKind::CurrentChange { current } => {
                    actions.push((f.at_s, Action::Current(current.clone())))
                }
                FaultKind::Leak => leak_at_s = leak_at_s.min(f.at_s),
            }
        }
        actions.sort_by(|a, b| a.0.total_cmp(&b.0));
        let plane = TangentPlane::new(env.origin);
        let sensors = SensorModels::new(vehicle, plane, seed);
        let capacity = (sensors.max_latency() / MIN_DT_S).ceil() as usize + 8;
        let fb = &vehicle.spec.sensors.actuator_feedback;
        let mut feedback_std = [0.0; MAX_EFFECTORS];
        for (s, e) in feedback_std.iter_mut().zip(&vehicle.effectors) {
            *s = if e.is_thruster() {
                fb.thruster_noise_std_rad_s
            } else {
                fb.surface_noise_std_deg.to_radians()
            };
        }
        let mut sim = Simulator {
            vehicle: vehicle.clone(),
            plant,
            actuators: Actuators::new(&vehicle.effectors),
            x: State::zeros(),
            time: 0.0,
            current: env.current.clone(),
            env,
            plane,
            actions,
            next_action: 0,
            sensor_faults,
            sensors,
            surface_time: 0.0,
            history: vec![Snapshot::default(); capacity],
            history_head: 0,
            history_len: 0,
            forces: [0.0; MAX_EFFECTORS],
            wrench: Vec6::zeros(),
            // stream after the six navigation sensors' (0x5E50 + index)
            feedback_rng: rng::Rng::new(seed, 0x5E50 + SensorId::ALL.len() as u64),
            health_delay_s: vehicle
                .spec
                .sensors
                .actuator_health
                .as_ref()
                .map(|h| h.delay_s),
            failed_at_s: [f64::INFINITY; MAX_EFFECTORS],
            last_health: [ActuatorHealth::Unreported; MAX_EFFECTORS],
            feedback_std,
            leak_at_s,
        };
        sim.record();
        Ok(sim)
    }

    /// Places the vehicle: η = [north, east, depth m, φ, θ, ψ rad], ν = [u, v, w m/s, p, q, r
    /// rad/s] (over ground). Clears the sensor history.
    pub fn set_state(&mut self, eta: [f64; 6], nu: [f64; 6]) {
        for i in 0..6 {
            self.x[i] = eta[i];
            self.x[6 + i] = nu[i];
        }
        self.history_len = 0;
        self.record();
    }

    /// Sets actuator positions directly (to start a run trimmed, e.g. already at cruise rpm).
    pub fn set_actuator_positions(&mut self, positions: &[f64]) {
        for (a, &p) in self.actuators.a[..self.actuators.n]
            .iter_mut()
            .zip(positions)
        {
            a.position = p.clamp(a.law.bounds[0], a.law.bounds[1]);
        }
    }

    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    pub fn environment(&self) -> &Environment {
        &self.env
    }

    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The current in effect now (after any `current_change` fault).
    pub fn current(&self) -> &Current {
        &self.current
    }

    /// Advances the simulation by dt (s, > 0; a non-finite or non-positive dt does nothing)
    /// under actuator commands `commands[i]` for effector i (rad/s or rad, clamped to the
    /// bounds; missing entries command 0).
    pub fn step(&mut self, commands: &[f64], dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.apply_due_faults();
        let n = self.actuators.n;
        let mut positions = [0.0; MAX_EFFECTORS];
        let mut effectiveness = [0.0; MAX_EFFECTORS];
        for i in 0..n {
            let a = &mut self.actuators.a[i];
            a.step(commands.get(i).copied().unwrap_or(0.0), dt);
            positions[i] = a.position;
            effectiveness[i] = a.effectiveness;
        }
        let (current_ne, current_gradient) = self.current.at(self.x[2]);
        let inputs = Inputs {
            positions: &positions[..n],
            effectiveness: &effectiveness[..n],
            current_ne,
            current_gradient,
        };
        let mut forces = [0.0; MAX_EFFECTORS];
        let mut scratch = [0.0; MAX_EFFECTORS];
        let p = &self.plant;
        let x = self.x;
        let k1 = p.derivative(&x, &inputs, &mut forces);
        let k2 = p.derivative(&(x + k1 * (dt / 2.0)), &inputs, &mut scratch);
        let k3 = p.derivative(&(x + k2 * (dt / 2.0)), &inputs, &mut scratch);
        let k4 = p.derivative(&(x + k3 * dt), &inputs, &mut scratch);
        self.x = x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        self.forces = forces;
        let mut wrench = Vec6::zeros();
        for (i, f) in forces.iter().enumerate().take(n) {
            wrench += p.columns[i] * *f;
        }
        self.wrench = wrench;
        self.x[5] = seahelm_gnc::angle::wrap_pi(self.x[5]);
        self.apply_boundaries();
        self.time += dt;
        let gps_depth = self
            .vehicle
            .spec
            .sensors
            .gps
            .as_ref()
            .map_or(0.5, |g| g.max_depth_m);
        if self.x[2] <= gps_depth {
            self.surface_time += dt;
        } else {
            self.surface_time = 0.0;
        }
        self.record();
    }

    fn apply_due_faults(&mut self) {
        while let Some((at, action)) = self.actions.get_mut(self.next_action) {
            if *at > self.time + 1e-12 {
                break;
            }
            match action {
                Action::Dead(i) => {
                    self.actuators.a[*i].fault = ActuatorFault::Dead;
                    self.failed_at_s[*i] = self.failed_at_s[*i].min(*at);
                }
                Action::Stuck(i, v) => {
                    let a = &mut self.actuators.a[*i];
                    a.fault = ActuatorFault::Stuck(v.unwrap_or(a.position));
                    self.failed_at_s[*i] = self.failed_at_s[*i].min(*at);
                }
                Action::Reduced(i, f) => self.actuators.a[*i].effectiveness = *f,
                // taken, not cloned: a profile's Vec moves without allocating
                Action::Current(c) => self.current = std::mem::take(c),
            }
            self.next_action += 1;
        }
    }

    /// Sea surface and seabed (see the module doc).
    fn apply_boundaries(&mut self) {
        let seabed = self.env.seabed.depth_at(self.x[0], self.x[1]);
        let (lo, hi) = (0.0, seabed.max(0.0));
        let z = self.x[2];
        if z < lo || z > hi {
            self.x[2] = z.clamp(lo, hi);
            let r = dynamics::rotation(self.x[3], self.x[4], self.x[5]);
            let mut v_n = r * Vector3::new(self.x[6], self.x[7], self.x[8]);
            if z < lo {
                v_n[2] = v_n[2].max(0.0);
            } else {
                v_n[2] = v_n[2].min(0.0);
            }
            let v_b = r.transpose() * v_n;
            self.x[6] = v_b[0];
            self.x[7] = v_b[1];
            self.x[8] = v_b[2];
        }
    }

    fn record(&mut self) {
        let cap = self.history.len();
        let mut s = Snapshot {
            t: self.time,
            seabed_depth: self.env.seabed.depth_at(self.x[0], self.x[1]),
            ..Snapshot::default()
        };
        for i in 0..6 {
            s.eta[i] = self.x[i];
            s.nu[i] = self.x[6 + i];
        }
        self.history_head = (self.history_head + 1) % cap;
        self.history[self.history_head] = s;
        self.history_len = (self.history_len + 1).min(cap);
    }

    /// The newest stored truth at or before time t (the oldest stored if none is).
    fn snapshot_at(history: &[Snapshot], head: usize, len: usize, t: f64) -> Snapshot {
        let cap = history.len();
        let mut best = history[head];
        for k in 0..len {
            let s = history[(head + cap - k) % cap];
            best = s;
            if s.t <= t + 1e-9 {
                break;
            }
        }
        best
    }

    /// Sensor readings due at time t (normally `self.time()`, after a step).
    pub fn sensors(&mut self, t: f64) -> SensorReadings {
        let mut out = SensorReadings::EMPTY;
        let (history, head, len) = (&self.history, self.history_head, self.history_len);
        let lookup = |tq: f64| Simulator::snapshot_at(history, head, len, tq);
        self.sensors
            .sample(t, &lookup, self.surface_time, &self.sensor_faults, &mut out);
        // Position feedback: every actuator, every call, with white noise (the executive's
        // fault detection reads these; availability is its decision, not the simulator's).
        for i in 0..self.actuators.n {
            out.actuator_positions[i] =
                self.actuators.a[i].position + self.feedback_rng.gauss(self.feedback_std[i]);
        }
        self.health_reports(t, &mut out.actuator_health);
        out.leak = t >= self.leak_at_s;
        out
    }

    /// The health monitors' reports at `t`: failed from `delay_s` after an effector died
    /// or jammed, working otherwise (a loss of effectiveness is not seen); under a fault of
    /// the monitors, their last report (frozen) or none (NaN, dropout).
    fn health_reports(&mut self, t: f64, out: &mut [ActuatorHealth; MAX_EFFECTORS]) {
        let Some(delay) = self.health_delay_s else {
            return;
        };
        let (mut frozen, mut silent) = (false, false);
        for f in self
            .sensor_faults
            .iter()
            .filter(|f| f.sensor == SensorId::ActuatorHealth && t >= f.from_s && t < f.until_s)
        {
            match f.kind {
                SensorFaultKind::Frozen => frozen = true,
                SensorFaultKind::Nan | SensorFaultKind::Dropout => silent = true,
                SensorFaultKind::Jump(_) => {} // refused when the fault is set up
            }
        }
        let n = self.actuators.n;
        let reports = out[..n]
            .iter_mut()
            .zip(&mut self.last_health[..n])
            .zip(&self.failed_at_s[..n]);
        for ((out, last), &failed_at) in reports {
            if !frozen {
                *last = if t >= failed_at + delay - 1e-9 {
                    ActuatorHealth::Failed
                } else {
                    ActuatorHealth::Ok
                };
            }
            *out = if silent {
                ActuatorHealth::Unreported
            } else {
                *last
            };
        }
    }

    /// The true state.
    pub fn truth(&self) -> Truth {
        let x = &self.x;
        let r = dynamics::rotation(x[3], x[4], x[5]);
        let (c, _) = self.current.at(x[2]);
        let vc_b = r.transpose() * Vector3::new(c[0], c[1], 0.0);
        let (lat, lon, _) = self.plane.to_geodetic([x[0], x[1], x[2]]);
        let seabed = self.env.seabed.depth_at(x[0], x[1]);
        let nu: Vec6 = x.fixed_rows::<6>(6).into_owned();
        let mut positions = [0.0; MAX_EFFECTORS];
        for (p, a) in positions
            .iter_mut()
            .zip(&self.actuators.a[..self.actuators.n])
        {
            *p = a.position;
        }
        Truth {
            time_s: self.time,
            position_ned_m: [x[0], x[1], x[2]],
            euler_rad: [x[3], x[4], x[5]],
            velocity_body_mps: [x[6], x[7], x[8]],
            velocity_water_body_mps: [x[6] - vc_b[0], x[7] - vc_b[1], x[8] - vc_b[2]],
            angular_velocity_body_radps: [x[9], x[10], x[11]],
            lat_deg: lat,
            lon_deg: lon,
            seabed_depth_m: seabed,
            altitude_m: seabed - x[2],
            actuator_positions: positions,
            effector_forces_n: self.forces,
            effector_wrench: [0, 1, 2, 3, 4, 5].map(|i| self.wrench[i]),
            kinetic_energy_j: self.plant.kinetic_energy(&nu),
        }
    }

    /// Total mechanical energy (kinetic + potential of weight and buoyancy), J.
    pub fn mechanical_energy(&self) -> f64 {
        let nu: Vec6 = self.x.fixed_rows::<6>(6).into_owned();
        self.plant.kinetic_energy(&nu) + self.plant.potential_energy(&self.x)
    }
}

#[cfg(test)]
mod closed_loop_tests;
#[cfg(test)]
pub(crate) mod harness;
#[cfg(test)]
mod sensor_tests;
#[cfg(test)]
pub(crate) mod tests;

/// The navigation flown against the simulator (the navigation crate never imports it).
#[cfg(test)]
mod navigation_tests;
