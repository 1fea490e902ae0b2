//! The vehicle I/O boundary: everything a flight knows of the vehicle it flies passes through
//! [`VehicleIo`]. Sensor readings and time come in; actuator commands go out.
//!
//! The built-in simulator is one implementation (`seahelm-sim`); a link to a real vehicle or
//! a hardware-in-the-loop rig is another. The flight loop is written against this trait only, so
//! it cannot tell them apart, and it is built for the harder of the two:
//! - readings arrive asynchronously, so [`VehicleIo::sense`] returns what arrived since the
//!   previous tick, and a sensor that said nothing is `None` (the navigation and the health
//!   checks then see it as missing, exactly as they see a dropout);
//! - commands can be refused ([`VehicleIoError::Refused`]) and the vehicle can be lost
//!   ([`VehicleIoError::Lost`]); the flight reports either and stops safely;
//! - time is the vehicle's: [`VehicleIo::advance`] returns when the next control tick is due,
//!   at once in simulation, on the monotonic or the vehicle's clock in real time. The flight
//!   never reads a clock itself.
//!
//! Units: mission time in s from the start of the flight; commands per effector in its command
//! unit (propeller shaft speed rad/s, surface deflection rad), in the vehicle file's order.

pub mod plugin;

pub use seahelm_common::readings::SensorReadings;
use seahelm_plugin_api::MAX_EFFECTORS;

/// The true state of a simulated vehicle: what no real vehicle can report, kept for telemetry,
/// metrics and tests. Frames as in [`seahelm_common::readings`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    pub time_s: f64,
    /// [north, east, depth] in {n}, m.
    pub position_ned_m: [f64; 3],
    /// ZYX Euler angles [φ, θ, ψ], rad, ψ in (−π, π].
    pub euler_rad: [f64; 3],
    /// Over ground, {b}, m/s.
    pub velocity_body_mps: [f64; 3],
    /// Through the water ν_r, {b}, m/s.
    pub velocity_water_body_mps: [f64; 3],
    /// [p, q, r], rad/s.
    pub angular_velocity_body_radps: [f64; 3],
    pub lat_deg: f64,
    pub lon_deg: f64,
    /// Seabed depth under the vehicle, m.
    pub seabed_depth_m: f64,
    /// Seabed depth − vehicle depth, m.
    pub altitude_m: f64,
    /// Actuator positions (rad/s, rad) by effector index.
    pub actuator_positions: [f64; MAX_EFFECTORS],
    /// Effector forces f_i along f̄_i, N.
    pub effector_forces_n: [f64; MAX_EFFECTORS],
    /// Effector wrench τ = Σ t_i f_i, [X, Y, Z, K, M, N].
    pub effector_wrench: [f64; 6],
    /// Kinetic energy ½νᵀMν (over ground), J.
    pub kinetic_energy_j: f64,
}

impl Truth {
    /// Nothing known: every field NaN (a real vehicle).
    pub const UNKNOWN: Truth = Truth {
        time_s: f64::NAN,
        position_ned_m: [f64::NAN; 3],
        euler_rad: [f64::NAN; 3],
        velocity_body_mps: [f64::NAN; 3],
        velocity_water_body_mps: [f64::NAN; 3],
        angular_velocity_body_radps: [f64::NAN; 3],
        lat_deg: f64::NAN,
        lon_deg: f64::NAN,
        seabed_depth_m: f64::NAN,
        altitude_m: f64::NAN,
        actuator_positions: [f64::NAN; MAX_EFFECTORS],
        effector_forces_n: [f64::NAN; MAX_EFFECTORS],
        effector_wrench: [f64::NAN; 6],
        kinetic_energy_j: f64::NAN,
    };
}

/// Why the boundary could not do what the flight asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleIoError {
    /// The vehicle refused this tick's commands (it names why).
    #[error("the vehicle refused the actuator commands: {0}")]
    Refused(String),
    /// The vehicle is gone: the link is down or the vehicle process ended.
    #[error("the vehicle is lost: {0}")]
    Lost(String),
}

/// The boundary a flight talks through, one control tick at a time: `sense(t)`, then
/// `actuate(t, commands)`, then `advance(t + period)`.
pub trait VehicleIo {
    /// What the vehicle's sensors reported since the previous call, for the tick at mission
    /// time `t_s`; a sensor that reported nothing is `None`.
    fn sense(&mut self, t_s: f64) -> Result<SensorReadings, VehicleIoError>;

    /// Sends the tick's actuator commands, one per effector.
    fn actuate(&mut self, t_s: f64, commands: &[f64]) -> Result<(), VehicleIoError>;

    /// Returns when the tick at mission time `t_s` is due: a simulator integrates the plant up
    /// to it under the last commands; a real vehicle waits for its clock.
    fn advance(&mut self, t_s: f64) -> Result<(), VehicleIoError>;

    /// The true state, where one is known (simulation); `None` on a real vehicle.
    fn truth(&self) -> Option<Truth>;

    /// How long the vehicle had been silent when [`VehicleIo::sense`] last returned: s since
    /// anything at all arrived from it. 0 for a vehicle in this process, which is never
    /// silent, and in lockstep, where a tick starts only when the vehicle's clock has come.
    fn silent_s(&self) -> f64 {
        0.0
    }

    /// What a link to the vehicle measured and refused; `None` for a vehicle in this process.
    fn link_report(&self) -> Option<LinkReport> {
        None
    }

    /// Tells the vehicle's side what the helm is doing, after the tick at mission time
    /// `t_s`: the active behaviour (its node path, `""` when none runs), whether the
    /// emergency is on, and the events of the tick. A link publishes them for the vehicle's
    /// own software and its operators; a vehicle in this process has no use for them.
    fn report(
        &mut self,
        t_s: f64,
        behaviour: &str,
        emergency: bool,
        events: &[seahelm_common::events::EventRecord],
    ) {
        let _ = (t_s, behaviour, emergency, events);
    }
}

/// What a link measured over a flight, for `summary.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkReport {
    /// Where the vehicle is, in the link's own words (`tcp/HOST:PORT` for the standard link).
    pub endpoint: String,
    /// `real_time` or `lockstep`.
    pub clock: String,
    /// Samples received from the vehicle, valid or not.
    pub received: u64,
    /// Samples dropped, by kind (`malformed`, `stamp_in_future`, …), and samples the receive
    /// queue had no room for (`queue_full`); kinds never seen are left out.
    pub dropped: std::collections::BTreeMap<String, u64>,
    /// Real-time ticking, measured on the monotonic clock; `None` in lockstep.
    pub timing: Option<TickTiming>,
    /// Lockstep: from a tick's commands leaving to the vehicle's next tick arriving (its
    /// readings, true state and `/clock`); `None` in real time.
    pub round_trip: Option<Distribution>,
}

/// Real-time tick measurements.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TickTiming {
    pub ticks: u64,
    /// Ticks whose work ran past the next tick's due time.
    pub overruns: u64,
    /// From a tick's start to its commands leaving.
    pub latency: Distribution,
    /// From a tick's due time to its start.
    pub lateness: Distribution,
}

/// A duration's distribution over a flight, ms.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Distribution {
    pub p50_ms: f64,
    pub p99_ms: f64,
    pub max_ms: f64,
}
