//! `seahelm run`: a mission flown on the built-in simulator, faster than real time. The
//! simulator is the vehicle behind the vehicle I/O boundary; the flight loop
//! ([`seahelm_flight`]) does not know it is simulated.
//!
//! Before a flight, [`preflight`] loads the mission and its vehicle and runs every pre-launch
//! check: those of [`seahelm_flight::preflight`] (vehicle, plugins, geofence, abort path) and
//! the simulator's own (origin, seabed, current, injected faults). `seahelm check` prints its
//! verdict; `seahelm run` flies only what it accepts.
//!
//! Simulated plugin faults are the simulator's too, although they act on the executive's side
//! of the vehicle I/O boundary: here, and only here, the chain is built with the mission's
//! plugin faults as a schedule ([`build::chain_with_faults`]) and handed to the flight, which
//! cannot tell a scheduled fault from a real one.

pub use seahelm_chain::build;
pub use seahelm_flight::*;
pub use seahelm_sim::scenario;

use seahelm_chain::build::ScheduledFault;
use seahelm_host::{LoadOptions, Registry, SearchPath};
use seahelm_mission::simulation::FaultKind;
use seahelm_mission::{Mission, MissionError};
use seahelm_sim::scenario::SimulatedVehicle;
use seahelm_vehicle::Vehicle;
use std::path::{Path, PathBuf};

/// Physics steps per control period (RK4 at 0.01 s).
pub const PHYSICS_STEPS: usize = 10;

/// A mission and its vehicle that passed every pre-launch check.
#[derive(Debug, Clone)]
pub struct Ready {
    pub mission: Mission,
    pub vehicle: Vehicle,
}

/// Loads `mission` and its vehicle (`vehicle` instead of the one the mission names; else
/// looked up in `vehicle_dirs` first) and runs every pre-launch check, the one verdict both
/// `seahelm check` and `seahelm run` act on. The errors come in order: a loading error
/// alone, else the flight's checks, then the simulator's.
pub fn preflight(
    mission: &Path,
    vehicle: Option<&Path>,
    vehicle_dirs: &[PathBuf],
    registry: &Registry,
) -> Result<Ready, Vec<MissionError>> {
    let (mission, vehicle) = load(mission, vehicle, vehicle_dirs)?;
    check(mission, vehicle, registry)
}

/// Loads `mission` and its vehicle, as [`preflight`] does, without any plugin: the vehicle's
/// `plugin_pins` must be known before the first plugin file is opened ([`plugins`]).
pub fn load(
    mission: &Path,
    vehicle: Option<&Path>,
    vehicle_dirs: &[PathBuf],
) -> Result<(Mission, Vehicle), Vec<MissionError>> {
    let mission = Mission::load(mission).map_err(|e| vec![e])?;
    let vehicle_path = match vehicle {
        Some(v) => v.to_path_buf(),
        None => mission.vehicle_path(vehicle_dirs).map_err(|e| vec![e])?,
    };
    let vehicle = Vehicle::load(&vehicle_path).map_err(|e| vec![preflight::vehicle_error(&e)])?;
    Ok((mission, vehicle))
}

/// The plugin registry for `vehicle`: the search path's files, with the vehicle's pins given
/// to the loader, so that a file that does not match its pin is refused before any of its
/// code runs. A loader error is located like every other ([`preflight::registry_error`]).
/// With `placement`, every plugin runs there unless its slot says otherwise.
pub fn plugins(
    plugin_path: &[PathBuf],
    placement: Option<crate::host::Isolation>,
    vehicle: &Vehicle,
) -> Result<Registry, MissionError> {
    let mut registry = Registry::load_with(
        &SearchPath::standard(plugin_path),
        &LoadOptions::pinned(&vehicle.spec.plugin_pins),
    )
    .map_err(|e| preflight::registry_error(&e, vehicle))?;
    if let Some(p) = placement {
        registry.place_every_plugin(p);
    }
    Ok(registry)
}

/// Every pre-launch check on a loaded mission and vehicle: the flight's, then the simulator's.
pub fn check(
    mission: Mission,
    vehicle: Vehicle,
    registry: &Registry,
) -> Result<Ready, Vec<MissionError>> {
    let mut errors = preflight::check(&mission, &vehicle, registry);
    // Plugin faults name a plugin the chain runs (once the chain is known to build).
    if errors.is_empty() {
        errors.extend(unused_plugin_faults(&mission, &vehicle, registry));
    }
    // The simulator's world and faults, built as the flight will build them (seed 0: the
    // seed changes only the noise, never whether the world can be built).
    if let Err(e) = scenario::simulator(&mission, &vehicle, 0) {
        errors.push(e);
    }
    if errors.is_empty() {
        Ok(Ready { mission, vehicle })
    } else {
        Err(errors)
    }
}

/// A located error for every plugin fault of the mission's `simulation:` section that hits
/// no slot of the chain for `vehicle` ([`ScheduledFault::hits_any`]).
fn unused_plugin_faults(
    mission: &Mission,
    vehicle: &Vehicle,
    registry: &Registry,
) -> Vec<MissionError> {
    let placed = build::placements(vehicle, &mission.plan, registry);
    let faults = mission.spec.simulation.iter().flat_map(|s| &s.faults);
    faults
        .filter_map(|f| match &f.value.fault {
            FaultKind::PluginFault(p) => Some((f.referenced, &p.plugin)),
            _ => None,
        })
        .filter(|(_, plugin)| {
            let fault = ScheduledFault {
                plugin: plugin.to_string(),
                at_s: f64::INFINITY,
            };
            !fault.hits_any(&placed)
        })
        .map(|(at, plugin)| {
            let e = seahelm_chain::BuildError::UnusedFault(plugin.clone());
            // The plugins a fault could hit: each primary (a fallback is never faulted), by
            // its id, or by its last dotted word when the fault names one that way.
            let short = !plugin.contains('.');
            let primaries = placed.iter().filter(|p| !p.fallback).map(|p| match short {
                true => p.id.rsplit('.').next().unwrap_or(&p.id),
                false => p.id.as_str(),
            });
            let mut names: Vec<&str> = primaries.collect();
            names.sort_unstable();
            names.dedup();
            let hint = seahelm_common::suggest::did_you_mean(plugin, names);
            MissionError::new(&mission.file, at, format!("{e}{hint}"))
                .with_code(e.code())
                .with_source(&mission.source)
        })
        .collect()
}

/// A flight of `mission` on the built-in simulator of `vehicle`, with the mission's
/// `simulation:` section (current, seabed, faults, the plugin faults scheduled in the chain)
/// and sensor noise seeded by `seed`.
pub fn simulated(
    mission: &Mission,
    vehicle: &Vehicle,
    registry: &Registry,
    seed: u64,
) -> Result<Flight, RunError> {
    let (sim, inj) = scenario::simulator(mission, vehicle, seed)?;
    let origin = sim.environment().origin;
    let io = SimulatedVehicle::new(sim, CONTROL_PERIOD_S / PHYSICS_STEPS as f64);
    let faults: Vec<ScheduledFault> = inj
        .plugins
        .into_iter()
        .map(|(plugin, at_s)| ScheduledFault { plugin, at_s })
        .collect();
    let chain = build::chain_with_faults(vehicle, &mission.plan, registry, &faults)?;
    let limits = FlightLimits {
        max_time_s: inj.max_time_s,
    };
    Ok(Flight::new(
        mission,
        vehicle,
        chain,
        Box::new(io),
        &limits,
        origin,
    ))
}

/// Everything `seahelm run` does before the first tick: load, check ([`preflight`]) and
/// build the flight on the simulator. Nothing is flown and nothing is written.
pub fn prepare(opts: &RunOptions, registry: &Registry) -> Result<(Ready, Flight), RunError> {
    let (mission, vehicle) = load(&opts.mission, opts.vehicle.as_deref(), &opts.vehicle_dirs)
        .map_err(RunError::Preflight)?;
    checked_flight(opts, mission, vehicle, registry)
}

fn checked_flight(
    opts: &RunOptions,
    mission: Mission,
    vehicle: Vehicle,
    registry: &Registry,
) -> Result<(Ready, Flight), RunError> {
    let ready = check(mission, vehicle, registry).map_err(RunError::Preflight)?;
    let flight = simulated(&ready.mission, &ready.vehicle, registry, opts.seed)?;
    if let Some(f) = opts.overrun_factor {
        flight.chain().limit_calls(f);
    }
    Ok((ready, flight))
}

/// Loads everything, checks it exactly as [`run`] does, and flies the mission on the vehicle
/// at the other end of the link ([`crate::link`]), writing the same outputs.
pub fn run_linked(
    opts: &RunOptions,
    connect: &crate::link::Connect,
) -> Result<RunSummary, RunError> {
    let (mission, vehicle) = load(&opts.mission, opts.vehicle.as_deref(), &opts.vehicle_dirs)
        .map_err(RunError::Preflight)?;
    let registry = plugins(&opts.plugin_path, opts.placement, &vehicle)
        .map_err(|e| RunError::Preflight(vec![e]))?;
    let ready = check(mission, vehicle, &registry).map_err(RunError::Preflight)?;
    let flight = crate::link::linked(&ready.mission, &ready.vehicle, &registry, connect)?;
    if let Some(f) = opts.overrun_factor {
        flight.chain().limit_calls(f);
    }
    fly(&ready.mission, &ready.vehicle, flight, opts)
}

/// Loads everything, checks it, flies the mission on the built-in simulator, writes the
/// outputs. The plugins are loaded after the vehicle, with its pins ([`plugins`]).
pub fn run(opts: &RunOptions) -> Result<RunSummary, RunError> {
    let (mission, vehicle) = load(&opts.mission, opts.vehicle.as_deref(), &opts.vehicle_dirs)
        .map_err(RunError::Preflight)?;
    run_loaded(opts, mission, vehicle)
}

/// [`run`] from a mission and vehicle already loaded (a campaign's patched variant): the
/// plugins with the vehicle's pins, every pre-launch check, the flight, the outputs.
pub fn run_loaded(
    opts: &RunOptions,
    mission: Mission,
    vehicle: Vehicle,
) -> Result<RunSummary, RunError> {
    let registry = plugins(&opts.plugin_path, opts.placement, &vehicle)
        .map_err(|e| RunError::Preflight(vec![e]))?;
    let (ready, flight) = checked_flight(opts, mission, vehicle, &registry)?;
    fly(&ready.mission, &ready.vehicle, flight, opts)
}

/// Run `index` of `campaign` as a mission and a vehicle: the files with the run's patches
/// applied, parsed with their own paths as origin (a seabed grid or a vehicle named by the
/// mission resolves as it does for the file itself), and the run's flight seed.
pub fn variant(
    campaign: &seahelm_campaign::Campaign,
    index: u64,
) -> Result<(Mission, Vehicle, u64), Vec<MissionError>> {
    let v = campaign.variant(index);
    let mut docs = campaign.documents().map_err(|e| vec![e])?;
    campaign.apply(&v, &mut docs).map_err(|e| vec![e])?;
    // JSON is YAML: the mission's own parser reads the patched document.
    let text = serde_json::to_string_pretty(&docs.mission).unwrap_or_default();
    let mission = Mission::from_str(&text, &campaign.mission).map_err(|e| vec![e])?;
    let vehicle = match docs.vehicle {
        Some((path, doc)) => {
            let text = serde_json::to_string_pretty(&doc).unwrap_or_default();
            let origin = format!("{} (patched for run {index})", path.display());
            Vehicle::from_yaml(&text, &origin).map(|mut veh| {
                veh.path = Some(path.clone());
                veh
            })
        }
        None => {
            let path = match &campaign.vehicle {
                Some(p) => p.clone(),
                None => mission.vehicle_path(&[]).map_err(|e| vec![e])?,
            };
            Vehicle::load(&path)
        }
    }
    .map_err(|e| vec![preflight::vehicle_error(&e)])?;
    Ok((mission, vehicle, v.seed))
}
