//! `seahelm run`: a mission flown on the built-in simulator, faster than real time. The
//! simulator is the vehicle behind the vehicle I/O boundary; the flight loop
//! ([`seahelm_flight`]) does not know it is simulated.

pub use seahelm_chain::build;
pub use seahelm_flight::*;
pub use seahelm_sim::scenario;

use seahelm_host::{LoadOptions, Registry, SearchPath};
use seahelm_mission::Mission;
use seahelm_sim::scenario::SimulatedVehicle;
use seahelm_sim::Simulator;
use seahelm_vehicle::Vehicle;

/// Physics steps per control period (RK4 at 0.01 s).
pub const PHYSICS_STEPS: usize = 10;

/// A flight of `mission` on the built-in simulator of `vehicle`, with the mission's
/// `simulation:` section (current, seabed, faults) and sensor noise seeded by `seed`.
pub fn simulated(
    mission: &Mission,
    vehicle: &Vehicle,
    registry: &Registry,
    seed: u64,
) -> Result<Flight, RunError> {
    let (environment, faults, inj) = scenario::world(mission, vehicle).map_err(RunError::Config)?;
    let origin = environment.origin;
    let sim = Simulator::new(vehicle, environment, faults, seed)
        .map_err(|e| RunError::VehicleSetup(e.to_string()))?;
    let io = SimulatedVehicle::new(sim, CONTROL_PERIOD_S / PHYSICS_STEPS as f64);
    let limits = FlightLimits {
        plugin_faults: inj.plugins,
        max_time_s: inj.max_time_s,
    };
    Flight::new(mission, vehicle, registry, Box::new(io), &limits, origin)
}

/// Loads everything, flies the mission on the built-in simulator, writes the outputs.
pub fn run(opts: &RunOptions) -> Result<RunSummary, RunError> {
    let mission = Mission::load(&opts.mission)?;
    let vehicle_path = match &opts.vehicle {
        Some(p) => p.clone(),
        None => mission.vehicle_path(&[])?,
    };
    let vehicle = Vehicle::load(&vehicle_path)?;
    // The vehicle's pins are given to the loader, so that a file that does not match its pin
    // is refused before any of its code runs.
    let registry = Registry::load_with(
        &SearchPath::standard(&opts.plugin_path),
        &LoadOptions::pinned(&vehicle.spec.plugin_pins),
    )?;
    let flight = simulated(&mission, &vehicle, &registry, opts.seed)?;
    fly(&mission, &vehicle, flight, opts)
}
