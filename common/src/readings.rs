//! What a vehicle's sensors report, as the navigation and the helm read it, whatever produced
//! it (the built-in simulator or a real vehicle on a link).
//!
//! Frames and units: NED {n} and SNAME body {b} (x forward, y starboard, z down); angles in
//! radians, ψ from North towards East in (−π, π]; depths positive down, m. Every reading carries
//! the time it describes (`time_s`, mission time, s); a reading that did not arrive is `None`.

use seahelm_plugin_api::MAX_EFFECTORS;

/// Pressure depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthReading {
    pub time_s: f64,
    /// Depth, m, positive down.
    pub depth_m: f64,
}

/// AHRS / compass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AhrsReading {
    pub time_s: f64,
    /// ZYX Euler angles [φ, θ, ψ], rad, ψ in (−π, π] from North.
    pub euler_rad: [f64; 3],
    /// Body rates [p, q, r], rad/s.
    pub rates_radps: [f64; 3],
}

/// DVL bottom track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DvlReading {
    pub time_s: f64,
    /// True when the seabed is within [min_range, max_range]; otherwise the other fields are
    /// NaN (no bottom track).
    pub bottom_lock: bool,
    /// Velocity over ground in {b}, m/s.
    pub velocity_body_mps: [f64; 3],
    /// Altitude above the seabed, m.
    pub altitude_m: f64,
}

/// Integrated INS solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsReading {
    pub time_s: f64,
    /// The INS's own validity flag.
    pub valid: bool,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub depth_m: f64,
    pub euler_rad: [f64; 3],
    /// Over ground, {b}, m/s.
    pub velocity_body_mps: [f64; 3],
    pub rates_radps: [f64; 3],
}

/// A GPS or USBL position fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionFix {
    pub time_s: f64,
    pub lat_deg: f64,
    pub lon_deg: f64,
    /// Depth of the fix, m (0 for GPS).
    pub depth_m: f64,
}

/// What an effector's own health monitor (a thruster driver's fault flag, a fin servo's
/// position-loop alarm) says about it on one read: the availability report of Sec. 4.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ActuatorHealth {
    /// No report: the effector has no health monitor, or its report was lost.
    #[default]
    Unreported,
    /// The monitor reports the effector working.
    Ok,
    /// The monitor reports the effector failed.
    Failed,
}

/// Everything the sensors produced on one call of one read of the vehicle's sensors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorReadings {
    pub time_s: f64,
    pub depth: Option<DepthReading>,
    pub ahrs: Option<AhrsReading>,
    pub dvl: Option<DvlReading>,
    pub ins: Option<InsReading>,
    pub gps: Option<PositionFix>,
    pub usbl: Option<PositionFix>,
    /// Measured actuator positions (shaft speed rad/s, deflection rad), by effector index,
    /// with the noise of `sensors.actuator_feedback`: the propeller speed that the
    /// navigation's steady-state model uses, and what the actuator fault detection checks.
    pub actuator_positions: [f64; MAX_EFFECTORS],
    /// The effectors' own health reports, by effector index (`sensors.actuator_health` of
    /// the vehicle file): a reported failure takes the effector out of the allocation at
    /// once, without waiting for the fault detection to see it in the positions.
    pub actuator_health: [ActuatorHealth; MAX_EFFECTORS],
    /// The leak detector reports water in the hull.
    pub leak: bool,
}

impl SensorReadings {
    pub const EMPTY: SensorReadings = SensorReadings {
        time_s: 0.0,
        depth: None,
        ahrs: None,
        dvl: None,
        ins: None,
        gps: None,
        usbl: None,
        actuator_positions: [0.0; MAX_EFFECTORS],
        actuator_health: [ActuatorHealth::Unreported; MAX_EFFECTORS],
        leak: false,
    };
}
