//! The mission's `simulation:` section mapped onto the simulator's world and faults, and
//! the built-in simulator as a vehicle behind the vehicle I/O boundary ([`SimulatedVehicle`]).
//!
//! Conventions: a current `towards` angle is the direction the water flows to, from North
//! towards East; a slope's `downhill` angle is the direction in which the seabed deepens, and
//! its gradient is metres of depth per metre travelled. A stuck control surface's `value` is
//! in degrees and a stuck thruster's in rad/s, as an operator writes them.

use crate::environment::{self as env, Current, CurrentPoint, Environment, EnvironmentSpec};
use crate::faults::{Fault, FaultKind, SensorId};
use crate::{Simulator, Truth};
use seahelm_common::geodesy::GeoPoint;
use seahelm_mission::simulation::{
    self as ms, CurrentSpec, SeabedSpec, SensorName, SimulationSpec,
};
use seahelm_mission::Mission;
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::Vehicle;
use seahelm_vehicle_io::{SensorReadings, VehicleIo, VehicleIoError};
use std::path::Path;

/// What a simulated flight injects on the executive's side of the boundary (the plugins it
/// runs), and when the simulation stops.
#[derive(Debug, Clone, Default)]
pub struct Injections {
    /// Plugin faults: (plugin id or short name, time s).
    pub plugins: Vec<(String, f64)>,
    /// Hard stop of the simulation, s.
    pub max_time_s: Option<f64>,
}

fn si(q: Option<f64>, what: &str) -> Result<f64, String> {
    q.filter(|v| v.is_finite())
        .ok_or_else(|| format!("simulation: `{what}` must be a finite number"))
}

fn current(spec: &CurrentSpec) -> Result<Current, String> {
    let vec = |speed: f64, towards: f64| [speed * towards.cos(), speed * towards.sin()];
    Ok(match spec {
        CurrentSpec::Constant(c) => {
            let [n, e] = vec(
                si(c.speed.get(), "current.speed")?,
                si(c.towards.get(), "current.towards")?,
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
                    si(l.speed.get(), "current.speed")?,
                    si(l.towards.get(), "current.towards")?,
                );
                pts.push(CurrentPoint {
                    depth_m: si(l.depth.get(), "current.depth")?,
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
    }
}

/// Builds the simulator's environment and faults from the mission.
pub fn world(
    mission: &Mission,
    vehicle: &Vehicle,
) -> Result<(Environment, Vec<Fault>, Injections), String> {
    let spec = &mission.spec;
    let sim = spec.simulation.clone().unwrap_or_default();
    let SimulationSpec {
        current: cur,
        seabed,
        faults,
        max_time,
    } = sim;
    let origin = GeoPoint {
        lat_deg: si(spec.origin.lat.get(), "origin.lat")?,
        lon_deg: si(spec.origin.lon.get(), "origin.lon")?,
    };
    let seabed = match seabed {
        None => env::SeabedSpec::default(),
        Some(SeabedSpec::Flat(f)) => env::SeabedSpec::Flat {
            depth_m: si(f.depth.get(), "seabed.depth")?,
        },
        Some(SeabedSpec::Slope(s)) => {
            let g = si(s.gradient.get(), "seabed.gradient")?;
            let dir = si(s.downhill.get(), "seabed.downhill")?;
            env::SeabedSpec::Sloping {
                depth_m: si(s.depth.get(), "seabed.depth")?,
                slope_north: g * dir.cos(),
                slope_east: g * dir.sin(),
            }
        }
        Some(SeabedSpec::Grid(g)) => env::SeabedSpec::Grid { file: g.file },
    };
    let env_spec = EnvironmentSpec {
        origin,
        current: cur.as_ref().map(current).transpose()?.unwrap_or_default(),
        seabed,
    };
    let base = mission.file.parent().unwrap_or(Path::new("."));
    let environment = Environment::from_spec(&env_spec, base)?;

    let mut out = Vec::new();
    let mut inj = Injections {
        max_time_s: max_time.and_then(|d| d.get()),
        ..Default::default()
    };
    for (i, f) in faults.iter().enumerate() {
        let at_s = si(f.at.get(), "faults.at")?;
        let effector = |index: u8| {
            vehicle.effectors.get(index as usize).ok_or_else(|| {
                format!(
                    "simulation: faults[{i}]: effector index {index} is out of range: {} has {} effectors (0..{})",
                    vehicle.spec.name,
                    vehicle.effectors.len(),
                    vehicle.effectors.len().saturating_sub(1)
                )
            })
        };
        let kind = match &f.fault {
            ms::FaultKind::ActuatorDead(a) => FaultKind::ActuatorDead {
                effector: effector(a.index)?.name.clone(),
            },
            ms::FaultKind::ActuatorStuck(a) => {
                let e = effector(a.index)?;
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
            ms::FaultKind::ActuatorReduced(a) => FaultKind::ActuatorReduced {
                effector: effector(a.index)?.name.clone(),
                factor: si(a.factor.get(), "faults.factor")?,
            },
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
                let off = si(s.offset.get(), "faults.offset")?;
                FaultKind::SensorJump {
                    sensor: sensor(s.sensor),
                    offset: [off, 0.0, 0.0],
                }
            }
            ms::FaultKind::CurrentChange(c) => FaultKind::CurrentChange {
                current: current(c)?,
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
    }
    Ok((environment, out, inj))
}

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

impl VehicleIo for SimulatedVehicle {
    fn sense(&mut self, t_s: f64) -> Result<SensorReadings, VehicleIoError> {
        Ok(self.sim.sensors(t_s))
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
