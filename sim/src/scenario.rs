//! The mission's `simulation:` section mapped onto the simulator's world and faults, and
//! the built-in simulator as a vehicle behind the vehicle I/O boundary ([`SimulatedVehicle`]).
//!
//! Conventions: a current `towards` angle is the direction the water flows to, from North
//! towards East; a slope's `downhill` angle is the direction in which the seabed deepens, and
//! its gradient is metres of depth per metre travelled. A stuck control surface's `value` is
//! in degrees and a stuck thruster's in rad/s, as an operator writes them.

use crate::environment::{
    self as env, Current, CurrentPoint, EnvPart, Environment, EnvironmentSpec,
};
use crate::faults::{Fault, FaultKind, SensorId};
use crate::{SimError, Simulator, Truth};
use seahelm_common::geodesy::GeoPoint;
use seahelm_mission::simulation::{
    self as ms, CurrentSpec, SeabedSpec, SensorName, SimulationSpec,
};
use seahelm_mission::units::{Kind, Q};
use seahelm_mission::{Mission, MissionError};
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::Vehicle;
use seahelm_vehicle_io::{SensorReadings, VehicleIo, VehicleIoError};
use serde_saphyr::{Location, Spanned};
use std::path::Path;

/// What a simulated flight injects on the executive's side of the boundary (the plugins it
/// runs), and when the simulation stops.
#[derive(Debug, Clone, Default)]
pub struct Injections {
    /// Plugin faults: (plugin id or short name, time s), for the harness that builds the
    /// flight's chain to schedule (`seahelm_chain::build::chain_with_faults`).
    pub plugins: Vec<(String, f64)>,
    /// Hard stop of the simulation, s.
    pub max_time_s: Option<f64>,
}

/// The code of every error the simulator's checks find (`seahelm check --json`).
pub const SIMULATION_INVALID: &str = "simulation.invalid";

/// A located error in the mission's `simulation:` section (or its origin).
fn located(mission: &Mission, at: Location, message: String) -> MissionError {
    MissionError::new(&mission.file, at, message)
        .with_code(SIMULATION_INVALID)
        .with_source(&mission.source)
}

/// The SI value of a quantity, which must be finite.
fn si<K: Kind>(mission: &Mission, q: &Q<K>, what: &str) -> Result<f64, MissionError> {
    q.get().filter(|v| v.is_finite()).ok_or_else(|| {
        located(
            mission,
            q.at,
            format!("simulation: `{what}` must be a finite number"),
        )
    })
}

fn current(mission: &Mission, spec: &CurrentSpec) -> Result<Current, MissionError> {
    let vec = |speed: f64, towards: f64| [speed * towards.cos(), speed * towards.sin()];
    Ok(match spec {
        CurrentSpec::Constant(c) => {
            let [n, e] = vec(
                si(mission, &c.speed, "current.speed")?,
                si(mission, &c.towards, "current.towards")?,
            );
            Current::Constant {
                north_m_s: n,
                east_m_s: e,
            }
        }
        CurrentSpec::Profile(layers) => {
            let mut pts = Vec::with_capacity(layers.len());
            for l in layers {
                let [n, e] = vec(
                    si(mission, &l.speed, "current.speed")?,
                    si(mission, &l.towards, "current.towards")?,
                );
                pts.push(CurrentPoint {
                    depth_m: si(mission, &l.depth, "current.depth")?,
                    north_m_s: n,
                    east_m_s: e,
                });
            }
            Current::Profile(pts)
        }
    })
}

fn sensor(s: SensorName) -> SensorId {
    match s {
        SensorName::Depth => SensorId::Depth,
        SensorName::Dvl => SensorId::Dvl,
        SensorName::Gps => SensorId::Gps,
        SensorName::Ahrs => SensorId::Ahrs,
        SensorName::Ins => SensorId::Ins,
        SensorName::ActuatorHealth => SensorId::ActuatorHealth,
    }
}

/// The simulator's world and faults built from the mission, and where each fault was written.
pub struct World {
    pub environment: Environment,
    pub faults: Vec<Fault>,
    /// Where `faults[i]` is written in the mission.
    pub fault_at: Vec<Location>,
    pub injections: Injections,
}

/// Builds the simulator's environment and faults from the mission. Every error names the
/// line and column of the value at fault.
pub fn world(mission: &Mission, vehicle: &Vehicle) -> Result<World, MissionError> {
    let spec = &mission.spec;
    let sim = spec.simulation.clone().unwrap_or_default();
    let SimulationSpec {
        current: cur,
        seabed,
        faults,
        max_time,
    } = sim;
    let origin = GeoPoint {
        lat_deg: si(mission, &spec.origin.lat, "origin.lat")?,
        lon_deg: si(mission, &spec.origin.lon, "origin.lon")?,
    };
    let seabed_at = seabed.as_ref().map_or(Location::UNKNOWN, |s| s.referenced);
    let seabed = match seabed.map(|s| s.value) {
        None => env::SeabedSpec::default(),
        Some(SeabedSpec::Flat(f)) => env::SeabedSpec::Flat {
            depth_m: si(mission, &f.depth, "seabed.depth")?,
        },
        Some(SeabedSpec::Slope(s)) => {
            let g = si(mission, &s.gradient, "seabed.gradient")?;
            let dir = si(mission, &s.downhill, "seabed.downhill")?;
            env::SeabedSpec::Sloping {
                depth_m: si(mission, &s.depth, "seabed.depth")?,
                slope_north: g * dir.cos(),
                slope_east: g * dir.sin(),
            }
        }
        Some(SeabedSpec::Grid(g)) => env::SeabedSpec::Grid {
            file: g.file.value.clone(),
        },
    };
    // A grid's own errors point at its file name; other seabed errors at the seabed.
    let seabed_at = match &spec.simulation {
        Some(SimulationSpec {
            seabed: Some(s), ..
        }) => match &s.value {
            SeabedSpec::Grid(g) => g.file.referenced,
            _ => seabed_at,
        },
        _ => seabed_at,
    };
    let current_at = cur.as_ref().map_or(Location::UNKNOWN, |c| c.referenced);
    let env_spec = EnvironmentSpec {
        origin,
        current: cur
            .as_ref()
            .map(|c| current(mission, &c.value))
            .transpose()?
            .unwrap_or_default(),
        seabed,
    };
    let base = mission.file.parent().unwrap_or(Path::new("."));
    let environment = Environment::from_spec(&env_spec, base).map_err(|e| {
        let at = match e.part {
            EnvPart::Origin
                if origin.lat_deg.abs() > seahelm_common::geodesy::MAX_ORIGIN_LAT_DEG =>
            {
                spec.origin.lat.at
            }
            EnvPart::Origin => spec.origin.lon.at,
            EnvPart::Current => current_at,
            EnvPart::Seabed => seabed_at,
        };
        located(mission, at, e.message)
    })?;

    let mut out = Vec::new();
    let mut fault_at = Vec::new();
    let mut inj = Injections {
        max_time_s: max_time.and_then(|d| d.get()),
        ..Default::default()
    };
    for (i, spanned) in faults.iter().enumerate() {
        let f = &spanned.value;
        let at_s = si(mission, &f.at, "faults.at")?;
        if at_s < 0.0 {
            return Err(located(
                mission,
                f.at.at,
                format!(
                    "simulation: faults[{i}]: `at` must be ≥ 0 s (a mission time), got {at_s} s"
                ),
            ));
        }
        let effector = |index: &Spanned<u8>| {
            vehicle
                .effectors
                .get(index.value as usize)
                .ok_or_else(|| {
                    located(
                        mission,
                        index.referenced,
                        format!(
                            "simulation: faults[{i}]: effector index {} is out of range: {} has {} effectors (0..{})",
                            index.value,
                            vehicle.spec.name,
                            vehicle.effectors.len(),
                            vehicle.effectors.len().saturating_sub(1)
                        ),
                    )
                })
        };
        let kind = match &f.fault {
            ms::FaultKind::ActuatorDead(a) => FaultKind::ActuatorDead {
                effector: effector(&a.index)?.name.clone(),
            },
            ms::FaultKind::ActuatorStuck(a) => {
                let e = effector(&a.index)?;
                let v = a.value.as_ref().and_then(|v| v.get());
                let (value_deg, value_rad_s) = if e.is_thruster() {
                    (None, v)
                } else {
                    (v, None)
                };
                FaultKind::ActuatorStuck {
                    effector: e.name.clone(),
                    value_deg,
                    value_rad_s,
                }
            }
            ms::FaultKind::ActuatorReduced(a) => {
                let e = effector(&a.index)?;
                let factor = si(mission, &a.factor, "faults.factor")?;
                if !(0.0..=1.0).contains(&factor) {
                    return Err(located(
                        mission,
                        a.factor.at,
                        format!("simulation: faults[{i}]: `factor` must be in [0, 1] (the fraction of the force left), got {factor}"),
                    ));
                }
                FaultKind::ActuatorReduced {
                    effector: e.name.clone(),
                    factor,
                }
            }
            ms::FaultKind::SensorFrozen(s) => FaultKind::SensorFrozen {
                sensor: sensor(s.sensor),
            },
            ms::FaultKind::SensorNan(s) => FaultKind::SensorNan {
                sensor: sensor(s.sensor),
            },
            ms::FaultKind::SensorDropout(s) => FaultKind::SensorDropout {
                sensor: sensor(s.sensor),
            },
            ms::FaultKind::SensorJump(s) => {
                let off = si(mission, &s.offset, "faults.offset")?;
                FaultKind::SensorJump {
                    sensor: sensor(s.sensor),
                    offset: [off, 0.0, 0.0],
                }
            }
            ms::FaultKind::CurrentChange(c) => FaultKind::CurrentChange {
                current: current(mission, c)?,
            },
            ms::FaultKind::Leak(_) => FaultKind::Leak,
            ms::FaultKind::PluginFault(p) => {
                inj.plugins.push((p.plugin.clone(), at_s));
                continue;
            }
        };
        out.push(Fault {
            at_s,
            duration_s: None,
            kind,
        });
        fault_at.push(spanned.referenced);
    }
    Ok(World {
        environment,
        faults: out,
        fault_at,
        injections: inj,
    })
}

/// The built-in simulator of `vehicle` in the mission's world, seeded by `seed`, and what the
/// flight must inject on the executive's side. Every error is located in the mission (a
/// fault's own line when the simulator refuses it).
pub fn simulator(
    mission: &Mission,
    vehicle: &Vehicle,
    seed: u64,
) -> Result<(Simulator, Injections), MissionError> {
    let w = world(mission, vehicle)?;
    let sim = Simulator::new(vehicle, w.environment, w.faults, seed).map_err(|e| {
        let at = match &e {
            SimError::Fault { index, .. } => {
                w.fault_at.get(*index).copied().unwrap_or(Location::UNKNOWN)
            }
            SimError::Vehicle(_) => Location::UNKNOWN,
        };
        match (&e, &vehicle.path) {
            // The plant refuses the vehicle itself: name the vehicle file.
            (SimError::Vehicle(_), Some(p)) => {
                MissionError::new(p, Location::UNKNOWN, e.to_string()).with_code(SIMULATION_INVALID)
            }
            _ => located(mission, at, e.to_string()),
        }
    })?;
    Ok((sim, w.injections))
}

/// A simulator's ROS time of mission time 0: the simulated clock starts at 0.
pub const LOCKSTEP_EPOCH: seahelm_link::readings::Epoch =
    seahelm_link::readings::Epoch { zero_ns: 0 };

/// The built-in simulator as the vehicle of a flight: readings are sampled at each tick, the
/// commands are held while the plant is integrated by fixed RK4 steps up to the next tick.
pub struct SimulatedVehicle {
    sim: Simulator,
    commands: [f64; MAX_EFFECTORS],
    n: usize,
    physics_dt_s: f64,
}

impl SimulatedVehicle {
    /// `sim` advanced by steps of `physics_dt_s` s.
    pub fn new(sim: Simulator, physics_dt_s: f64) -> SimulatedVehicle {
        let n = sim.vehicle().effectors.len().min(MAX_EFFECTORS);
        SimulatedVehicle {
            sim,
            commands: [0.0; MAX_EFFECTORS],
            n,
            physics_dt_s,
        }
    }

    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
}

impl SimulatedVehicle {
    /// The simulator's readings at `t_s` as its sensors produce them, before the link: what a
    /// simulator in its own process publishes.
    pub fn raw_sensors(&mut self, t_s: f64) -> SensorReadings {
        self.sim.sensors(t_s)
    }
}

impl VehicleIo for SimulatedVehicle {
    /// The readings exactly as the executive would receive them over the link
    /// ([`seahelm_link::readings::as_received`]): a flight in-process and one over the link in
    /// lockstep are the same flight.
    fn sense(&mut self, t_s: f64) -> Result<SensorReadings, VehicleIoError> {
        Ok(seahelm_link::readings::as_received(
            &self.sim.sensors(t_s),
            &LOCKSTEP_EPOCH,
        ))
    }

    fn actuate(&mut self, _t_s: f64, commands: &[f64]) -> Result<(), VehicleIoError> {
        for (c, &u) in self.commands[..self.n].iter_mut().zip(commands) {
            *c = u;
        }
        Ok(())
    }

    fn advance(&mut self, t_s: f64) -> Result<(), VehicleIoError> {
        // Whole physics steps to the tick; counted, so that the plant sees exactly the same
        // sequence of steps whatever the tick's time is as a float.
        let steps = ((t_s - self.sim.time()) / self.physics_dt_s).round();
        for _ in 0..steps.max(0.0) as usize {
            self.sim.step(&self.commands[..self.n], self.physics_dt_s);
        }
        Ok(())
    }

    fn truth(&self) -> Option<Truth> {
        Some(self.sim.truth())
    }
}
