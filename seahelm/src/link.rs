//! Flights over the vehicle link (`docs/LINK.md`): the executive against a vehicle on the
//! link (`seahelm run --connect`), and the built-in simulator as that vehicle, in a process of
//! its own (`seahelm sim --listen`).
//!
//! In lockstep the simulator publishes one tick's readings, its true state and `/clock`, then
//! waits for the executive's commands for that tick before it integrates the plant to the next
//! one; the executive ticks on `/clock`. The readings cross the link exactly as the in-process
//! simulator's pass through [`seahelm_link::readings::as_received`], so the two flights are
//! the same flight, bit for bit.

use crate::run::{Flight, FlightLimits, RunError, CONTROL_PERIOD_S, PHYSICS_STEPS};
use seahelm_host::Registry;
use seahelm_link::readings::{Actuation, Effector, Epoch};
use seahelm_mission::Mission;
use seahelm_plugin_api::link::{LinkActuation, LinkEffector, LinkSensors, LinkSetup};
use seahelm_sim::scenario::{self, SimulatedVehicle, LOCKSTEP_EPOCH};
use seahelm_vehicle::STANDARD_LINK;
use seahelm_vehicle::{EffectorPhysics, Vehicle};
use seahelm_vehicle_io::plugin::PluginVehicle;
use seahelm_vehicle_io::VehicleIo;
use seahelm_zenoh_link::{timeout, Clocking, Endpoint, LinkOptions, Role, VehicleEndpoint};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The vehicle's effectors as the link names them: propellers by shaft speed, control
/// surfaces by deflection.
pub fn effectors(vehicle: &Vehicle) -> Vec<Effector> {
    vehicle
        .effectors
        .iter()
        .map(|e| Effector {
            name: e.name.clone(),
            actuation: match e.physics {
                EffectorPhysics::Thruster(_) => Actuation::Velocity,
                EffectorPhysics::ControlSurface(_) => Actuation::Position,
            },
        })
        .collect()
}

/// The sensors a real-time flight needs a fresh reading from before it starts: the depth
/// sensor, the AHRS, the actuator feedback, and the DVL and INS where the vehicle file has
/// them. (A GPS or USBL fix comes only when it can; a lockstep simulator's sensors are the
/// mission's own.)
pub fn required_sensors(vehicle: &Vehicle) -> LinkSensors {
    let s = &vehicle.spec.sensors;
    LinkSensors {
        depth: true,
        ahrs: true,
        actuator_feedback: true,
        dvl: s.dvl.is_some(),
        ins: s.ins.is_some(),
    }
}

/// The vehicle's effectors as a link plugin is told them.
fn link_effectors(vehicle: &Vehicle) -> Vec<LinkEffector> {
    effectors(vehicle)
        .into_iter()
        .map(|e| LinkEffector {
            name: e.name.into(),
            actuation: match e.actuation {
                Actuation::Velocity => LinkActuation::Velocity,
                Actuation::Position => LinkActuation::Position,
            },
        })
        .collect()
}

/// How `seahelm run` reaches a vehicle on the link.
#[derive(Debug, Clone)]
pub struct Connect {
    /// `tcp/HOST:PORT` of the vehicle; `None`: the vehicle file's `link.endpoint`.
    pub endpoint: Option<String>,
    pub lockstep: bool,
    /// How long to wait for the vehicle before giving up (exit 2), s.
    pub startup_timeout_s: f64,
    /// A vehicle silent this long during the flight is lost, s.
    pub link_timeout_s: f64,
}

/// The vehicle file's `link:` section as the standard link's options, for the simulator's
/// side (`seahelm sim --listen`), `endpoint` (from the command line) in place of the file's
/// when given.
fn options(vehicle: &Vehicle, endpoint: Option<&str>) -> Result<LinkOptions, String> {
    let link = &vehicle.spec.link;
    if link.plugin != STANDARD_LINK {
        return Err(format!(
            "seahelm sim serves the standard link, `{STANDARD_LINK}`; the vehicle file `{}` names the link plugin `{}`",
            vehicle_file(vehicle),
            link.plugin
        ));
    }
    let text = endpoint
        .or(link.endpoint.as_deref())
        .ok_or_else(|| no_endpoint(vehicle, "--listen"))?;
    let endpoint = Endpoint::parse(text).map_err(|e| e.to_string())?;
    Ok(LinkOptions {
        domain: link.domain(),
        prefix: link.prefix().to_string(),
        ..LinkOptions::new(endpoint, Role::Listen)
    })
}

/// The vehicle file as messages name it: its path, else the vehicle's name.
fn vehicle_file(vehicle: &Vehicle) -> String {
    vehicle
        .path
        .as_deref()
        .map_or_else(|| vehicle.spec.name.clone(), |p| p.display().to_string())
}

/// The link has no endpoint: the file gives none, and `flag` would.
fn no_endpoint(vehicle: &Vehicle, flag: &str) -> String {
    format!(
        "no endpoint for the link: the vehicle file `{}` has no link.endpoint; name one with {flag} tcp/HOST:PORT",
        vehicle_file(vehicle)
    )
}

/// A flight of `mission` on the vehicle at `connect`. In lockstep the vehicle is a simulator,
/// so the mission's `simulation.max_time` applies as it does in-process; in real time the
/// mission's own end and the flight's hard limit do. The mission's simulated plugin faults are
/// not scheduled: they belong to an in-process simulation.
pub fn linked(
    mission: &Mission,
    vehicle: &Vehicle,
    registry: &Registry,
    connect: &Connect,
) -> Result<Flight, RunError> {
    let link = &vehicle.spec.link;
    let params = link.plugin_params(connect.endpoint.as_deref());
    if params.get("endpoint").is_none()
        && registry
            .link(&link.plugin)
            .is_some_and(|l| l.params.iter().any(|p| p.name == "endpoint"))
    {
        return Err(RunError::Config(no_endpoint(vehicle, "--connect")));
    }
    // The link's id, placement and parameters are checked before any plugin is built, and
    // an error is shown at the vehicle file's line it is about.
    registry
        .check_link_placement(&link.plugin, link.isolation)
        .and_then(|()| registry.validate_link_params(&link.plugin, &params))
        .map_err(|e| link_error(vehicle, e))?;
    if !connect.lockstep {
        // In real time the mission's `link` check is what acts on a silent vehicle; the
        // link timeout then ends the flight. A check that cannot trip first protects nothing.
        let silent_after_s = mission.plan.link_silent_after_s();
        if silent_after_s >= connect.link_timeout_s {
            return Err(RunError::Config(format!(
                "the mission's link check trips after {silent_after_s} s of silence, but \
                 --link-timeout ends the flight after {} s: make --link-timeout longer than \
                 the check's silent_after",
                connect.link_timeout_s
            )));
        }
    }
    let world = scenario::world(mission, vehicle)?;
    // The chain is built (its plugins constructed) before the link waits for the vehicle. A
    // simulated plugin fault of the mission's `simulation:` section is an in-process
    // simulation's only: over the link the plugins fly as they would at sea.
    let chain = seahelm_chain::build::chain(vehicle, &mission.plan, registry)?;
    let clocking = if connect.lockstep {
        Clocking::Lockstep
    } else {
        // A real-time flight judges an isolated call by the wall clock. In lockstep the
        // default watch stays: the call's CPU time, which does not depend on the machine's
        // load, so the flight replays exactly (docs/PLUGIN_API.md, "The tick watch").
        chain.watch_time(seahelm_host::isolate::TimeWatch::Enforce);
        Clocking::RealTime
    };
    let setup = LinkSetup {
        control_period_s: CONTROL_PERIOD_S,
        lockstep: clocking == Clocking::Lockstep,
        startup_timeout_s: connect.startup_timeout_s,
        link_timeout_s: connect.link_timeout_s,
        effectors: link_effectors(vehicle).into(),
        required: required_sensors(vehicle),
    };
    let io = match registry.new_link(&link.plugin, &params, &setup, link.isolation) {
        Ok(l) => PluginVehicle::new(l),
        // The link could not reach the vehicle: its own words, as a set-up failure.
        Err(seahelm_host::PluginLoadError::Construction { error, .. })
            if error.kind != seahelm_plugin_api::ErrorKind::Panic =>
        {
            return Err(RunError::VehicleSetup(error.message.into_string()))
        }
        Err(e) => return Err(link_error(vehicle, e)),
    };
    let limits = FlightLimits {
        max_time_s: if connect.lockstep {
            world.injections.max_time_s
        } else {
            None
        },
    };
    Ok(Flight::new(
        mission,
        vehicle,
        chain,
        Box::new(io),
        &limits,
        world.environment.origin,
    ))
}

/// A link plugin's refusal, at the key of the vehicle file's `link:` section it is about: the
/// plugin's id, the isolation, or the parameter it names (a parameter of `params:` at that
/// key); where the file has no such key, at the section.
fn link_error(vehicle: &Vehicle, e: seahelm_host::PluginLoadError) -> RunError {
    use seahelm_host::PluginLoadError as E;
    let link = &vehicle.spec.link;
    let key = match &e {
        E::UnknownLink { .. } => Some("plugin"),
        E::LinkNotInProcess { .. } => Some("isolation"),
        E::InvalidParameter {
            parameter: Some(p), ..
        } if link.params.contains_key(p.as_str()) => Some("params"),
        E::InvalidParameter {
            parameter: Some(p), ..
        } => Some(p.as_str()),
        _ => None,
    };
    let at = key.and_then(|k| link.key(k)).unwrap_or(link.at);
    match seahelm_flight::preflight::in_vehicle(vehicle, at, e.code(), &e.to_string()) {
        Some(located) => RunError::Preflight(vec![located]),
        None => RunError::Plugin(e),
    }
}

/// How `seahelm sim` serves the simulator.
#[derive(Debug, Clone)]
pub struct Serve {
    /// `tcp/HOST:PORT` to listen on; `None`: the vehicle file's `link.endpoint`.
    pub endpoint: Option<String>,
    pub lockstep: bool,
    pub seed: u64,
    /// How long to wait for the executive to join, s.
    pub startup_timeout_s: f64,
    /// No command for this long and the vehicle zeroes its actuators, s.
    pub command_timeout_s: f64,
}

/// How a served simulation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Served {
    /// The executive left the link at this mission time, s; the actuators were zeroed.
    ExecutiveLeft { t_s: f64 },
    /// The simulation reached its time limit, s.
    TimeLimit { t_s: f64 },
}

/// Why the simulator could not be served (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("{}", .0.render())]
    Mission(#[from] seahelm_mission::MissionError),
    #[error("{0}")]
    Link(#[from] seahelm_zenoh_link::LinkError),
    #[error("no executive joined the link on {endpoint} within {timeout_s} s")]
    NoExecutive { endpoint: String, timeout_s: f64 },
    #[error("the link failed: {0}")]
    Publish(String),
    #[error("{0}")]
    Config(String),
}

/// Serves `mission`'s simulation of `vehicle` on the link until the executive leaves. Lines
/// for the operator (the failsafe, the end) go to `say`.
pub fn serve(
    mission: &Mission,
    vehicle: &Vehicle,
    opts: &Serve,
    say: &mut dyn FnMut(String),
) -> Result<Served, ServeError> {
    let options = options(vehicle, opts.endpoint.as_deref()).map_err(ServeError::Config)?;
    let endpoint = options.endpoint.clone();
    let (sim, injections) = scenario::simulator(mission, vehicle, opts.seed)?;
    let max_time_s = injections
        .max_time_s
        .unwrap_or(crate::run::DEFAULT_MAX_TIME_S);
    let epoch = if opts.lockstep {
        LOCKSTEP_EPOCH
    } else {
        Epoch {
            zero_ns: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as i64),
        }
    };
    let mut link = VehicleEndpoint::open(&options, effectors(vehicle), epoch, opts.lockstep)?;
    say(format!(
        "sim: {} listening on {endpoint} ({}); waiting for the executive",
        vehicle.spec.name,
        if opts.lockstep {
            "lockstep"
        } else {
            "real time"
        }
    ));
    if !link.wait_for_executive(timeout(opts.startup_timeout_s)) {
        return Err(ServeError::NoExecutive {
            endpoint: endpoint.to_string(),
            timeout_s: opts.startup_timeout_s,
        });
    }
    let n = vehicle.effectors.len();
    let mut v = SimulatedVehicle::new(sim, CONTROL_PERIOD_S / PHYSICS_STEPS as f64);
    let mut failsafe = Failsafe::new(timeout(opts.command_timeout_s));
    let started = Instant::now();
    let mut k: u64 = 0;
    loop {
        let t = k as f64 * CONTROL_PERIOD_S;
        if t > max_time_s {
            return Ok(Served::TimeLimit { t_s: t });
        }
        let r = v.raw_sensors(t);
        let truth = v.truth();
        link.publish(&r, truth.as_ref())
            .map_err(ServeError::Publish)?;
        if opts.lockstep {
            link.publish_clock(t).map_err(ServeError::Publish)?;
        }
        // The commands for this tick: in lockstep the vehicle waits for them; in real time it
        // takes the newest that came by the next tick's due time.
        let got = if opts.lockstep {
            loop {
                match link.next_command(Duration::from_millis(20)) {
                    Some(c) if (c.t_s - t).abs() < 1e-6 => break Some(c),
                    // A command for another tick: not this tick's.
                    Some(_) => continue,
                    None if link.executive_left() => break None,
                    None => failsafe.watch(t, say),
                }
            }
        } else {
            let due = started + Duration::from_secs_f64(t + CONTROL_PERIOD_S);
            std::thread::sleep(due.saturating_duration_since(Instant::now()));
            link.latest_command()
        };
        match got {
            Some(c) => failsafe.command(c.values, t, say),
            None if link.executive_left() => {
                v.actuate(t, &[0.0; seahelm_link::readings::MAX_EFFECTORS][..n])
                    .map_err(|e| ServeError::Publish(e.to_string()))?;
                say(format!(
                    "sim: the executive left the link at t = {t:.1} s: actuators zeroed"
                ));
                return Ok(Served::ExecutiveLeft { t_s: t });
            }
            None => failsafe.watch(t, say),
        }
        let applied = failsafe.applied();
        v.actuate(t, &applied[..n])
            .and_then(|()| v.advance(t + CONTROL_PERIOD_S))
            .map_err(|e| ServeError::Publish(e.to_string()))?;
        k += 1;
    }
}

/// The vehicle side's failsafe: the commands in force, or zero on every actuator once no
/// command has come for its timeout (wall-clock time), said once on stderr each way.
struct Failsafe {
    commands: [f64; seahelm_link::readings::MAX_EFFECTORS],
    last: Instant,
    timeout: Duration,
    zeroed: bool,
}

impl Failsafe {
    fn new(timeout: Duration) -> Self {
        Self {
            commands: [0.0; seahelm_link::readings::MAX_EFFECTORS],
            last: Instant::now(),
            timeout,
            zeroed: false,
        }
    }

    /// A command arrived for the tick at mission time `t`, s.
    fn command(
        &mut self,
        values: [f64; seahelm_link::readings::MAX_EFFECTORS],
        t: f64,
        say: &mut dyn FnMut(String),
    ) {
        self.commands = values;
        self.last = Instant::now();
        if self.zeroed {
            say(format!("sim: commands again at t = {t:.1} s"));
            self.zeroed = false;
        }
    }

    /// No command yet at mission time `t`, s: zeroes the actuators once the timeout is over.
    fn watch(&mut self, t: f64, say: &mut dyn FnMut(String)) {
        if !self.zeroed && self.last.elapsed() > self.timeout {
            say(format!(
                "sim: no command for {:.1} s at t = {t:.1} s: actuators zeroed",
                self.last.elapsed().as_secs_f64()
            ));
            self.zeroed = true;
        }
    }

    /// What the actuators are given this tick.
    fn applied(&self) -> [f64; seahelm_link::readings::MAX_EFFECTORS] {
        if self.zeroed {
            [0.0; seahelm_link::readings::MAX_EFFECTORS]
        } else {
            self.commands
        }
    }
}
