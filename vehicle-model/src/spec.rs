//! The vehicle file, as written by an operator: `vehicles/*.yaml`.
//!
//! Conventions: body frame {b} is SNAME (x forward, y starboard, z down) with its origin at the
//! centre of gravity (CG); effector positions are metres from the CG. SI units everywhere
//! except angles, which are degrees in keys ending `_deg` (`_deg_s` for rates). Every struct
//! denies unknown keys, so a misspelt key is an error with its line and column. Each mapping a
//! later check may point into is read as a [`Keyed`] (the place of each of its keys), each
//! list item a check may name as a `Spanned` value.

use schemars::JsonSchema;
pub use seahelm_common::plugin_slot::Params;
pub use seahelm_common::spans::Keyed;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use serde_saphyr::Spanned;
use std::collections::BTreeMap;

/// One of the six degrees of freedom, named as the wrench component it carries
/// (SNAME: X, Y, Z forces; K, M, N moments).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
pub enum Dof {
    X,
    Y,
    Z,
    K,
    M,
    N,
}

impl Dof {
    /// Index into [X, Y, Z, K, M, N].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A whole vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Short name, e.g. "ALR".
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub dimensions: Keyed<Dimensions>,
    /// Sea-water density ρ, kg/m³.
    #[serde(default = "default_density")]
    pub water_density_kgpm3: f64,
    /// Gravity g, m/s².
    #[serde(default = "default_gravity")]
    pub gravity_mps2: f64,
    pub mass: Keyed<MassProperties>,
    pub added_mass: Keyed<AddedMass>,
    pub damping: Keyed<Damping>,
    /// Hull lift and cross-flow drag of a slender (torpedo) hull; omit for box-shaped hovering
    /// vehicles, whose damping is then entirely `damping`.
    #[serde(default)]
    pub hull: Option<Keyed<HullHydrodynamics>>,
    pub effectors: Vec<Keyed<EffectorSpec>>,
    pub sensors: Keyed<SensorSuite>,
    #[serde(default)]
    pub navigation: Keyed<NavigationSpec>,
    /// DOF selection E_DOF of (22): the wrench components allocated.
    #[schemars(with = "Vec<Dof>")]
    pub e_dof: Vec<Spanned<Dof>>,
    pub guidance: Keyed<GuidanceSlots>,
    pub regulators: Keyed<RegulatorSlots>,
    pub allocation: Keyed<PluginSlot>,
    /// Avoidance strategies, reactive and deliberative, in order.
    #[serde(default)]
    pub avoidance: Vec<Keyed<PluginSlot>>,
    pub emergency: Keyed<Emergency>,
    /// Actuator fault detection and isolation in the executive: a reference
    /// model of each healthy actuator against its measured position. Omitted: on, with the
    /// defaults below.
    #[serde(default)]
    pub fault_detection: Keyed<FaultDetectionSpec>,
    /// Optional SHA-256 pins, plugin id → 64 hex digits of the `.so` file that must provide it.
    #[serde(default)]
    pub plugin_pins: Keyed<BTreeMap<String, String>>,
    /// How the executive reaches this vehicle when it flies it over the link (`run --connect`,
    /// docs/LINK.md), and how `seahelm sim` serves it. Omitted: domain 0, prefix `/seahelm`,
    /// and the endpoint named on the command line.
    #[serde(default)]
    pub link: Keyed<LinkSpec>,
}

/// The vehicle's link: which link plugin reaches the vehicle, and its settings. The standard
/// link, `seahelm.link.ros2`, is ROS 2 over Zenoh with `rmw_zenoh`'s conventions
/// (docs/LINK.md); a vehicle team's own bus is a link plugin of its own (docs/PLUGIN_API.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// The link plugin's id.
    #[serde(default = "default_link_plugin")]
    pub plugin: String,
    /// Where the link plugin runs: a link owns the vehicle's I/O, so always in the executive's
    /// process. A link from outside the install's own plugin folders runs only where this
    /// says `in_process`, the operator's explicit consent; `process` is refused.
    #[serde(default)]
    pub isolation: Option<seahelm_common::plugin_slot::Isolation>,
    /// Where the vehicle's link is, in the link's words (`tcp/HOST:PORT` for the standard
    /// link): the executive connects to it, `seahelm sim` listens on it. `run --connect
    /// ENDPOINT` and `sim --listen ENDPOINT` override it. Passed to the plugin as its
    /// `endpoint` parameter.
    #[serde(default)]
    pub endpoint: Option<String>,
    /// The standard link's ROS domain id (as `ROS_DOMAIN_ID`), 0–232, default 0: the first
    /// part of every key on the link. Passed to the plugin as its `domain` parameter.
    #[serde(default)]
    pub domain: Option<u32>,
    /// The standard link's prefix of every topic but `/clock`, a fully qualified ROS name,
    /// default `/seahelm`: `/auv1` gives `/auv1/imu`, `/auv1/effectors/command`, ….
    /// Passed to the plugin as its `prefix` parameter.
    #[serde(default)]
    pub prefix: Option<String>,
    /// Any further parameters of the link plugin, by name.
    #[serde(default)]
    pub params: Map<String, Value>,
}

impl Default for LinkSpec {
    fn default() -> LinkSpec {
        LinkSpec {
            plugin: default_link_plugin(),
            isolation: None,
            endpoint: None,
            domain: None,
            prefix: None,
            params: Map::new(),
        }
    }
}

impl LinkSpec {
    /// The ROS domain id, 0 unless given.
    pub fn domain(&self) -> u32 {
        self.domain.unwrap_or(0)
    }

    /// The topic prefix, `/seahelm` unless given.
    pub fn prefix(&self) -> &str {
        self.prefix.as_deref().unwrap_or(DEFAULT_LINK_PREFIX)
    }

    /// The link plugin's parameters: `params`, with `endpoint` (`endpoint` in place of the
    /// file's when given, as `--connect` says), `domain` and `prefix` where given.
    pub fn plugin_params(&self, endpoint: Option<&str>) -> Value {
        let mut p = self.params.clone();
        if let Some(e) = endpoint.or(self.endpoint.as_deref()) {
            p.insert("endpoint".into(), Value::from(e));
        }
        if let Some(d) = self.domain {
            p.insert("domain".into(), Value::from(d));
        }
        if let Some(x) = &self.prefix {
            p.insert("prefix".into(), Value::from(x.as_str()));
        }
        Value::Object(p)
    }
}

/// The id of the standard link plugin, ROS 2 over Zenoh.
pub const STANDARD_LINK: &str = "seahelm.link.ros2";

/// The standard link's topic prefix when the vehicle file names none.
pub const DEFAULT_LINK_PREFIX: &str = "/seahelm";

fn default_link_plugin() -> String {
    STANDARD_LINK.to_string()
}

/// The highest ROS domain id (ROS 2's own limit for its default middleware's port mapping).
pub const MAX_ROS_DOMAIN: u32 = 232;

fn default_density() -> f64 {
    1025.0
}
fn default_gravity() -> f64 {
    9.81
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Dimensions {
    /// Overall length, m.
    pub length_m: f64,
    /// Hull diameter (or height for a box hull), m.
    pub diameter_m: f64,
    /// Displaced volume V, m³. Buoyancy is B = ρ·g·V.
    pub displacement_m3: f64,
    /// Depth rating, m.
    pub depth_rating_m: f64,
}

/// Rigid-body mass properties. The CG and CB are given from the hull's geometric centre (CO)
/// in {b} axes; the dynamics use the CG as origin, so only r_b = CB − CG enters g(η).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// Dry mass m including entrained water, kg.
    pub mass_kg: f64,
    /// Principal moments of inertia about the CG [I_x, I_y, I_z], kg·m².
    pub inertia_kgm2: [f64; 3],
    /// Centre of gravity from the CO, m, {b}.
    pub cg_m: [f64; 3],
    /// Centre of buoyancy from the CO, m, {b}. Below-CB means cg_m[2] > cb_m[2].
    pub cb_m: [f64; 3],
}

/// Added mass M_A (positive definite: M_A = −diag(X_u̇, Y_v̇, Z_ẇ, K_ṗ, M_q̇, N_ṙ) plus the
/// symmetric couplings), in the order [X, Y, Z, K, M, N]; kg for forces, kg·m² for moments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AddedMass {
    pub diagonal: [f64; 6],
    /// Off-diagonal terms, each entered once and mirrored (M_A is symmetric).
    #[serde(default)]
    pub coupling: Vec<Keyed<Coupling>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Coupling {
    /// Force/moment row, e.g. Y.
    pub row: Dof,
    /// Velocity column, given as the DOF of that velocity (X=u, Y=v, Z=w, K=p, M=q, N=r).
    pub col: Dof,
    pub value: f64,
}

/// Hydrodynamic damping D(ν_r)ν_r = D_l·ν_r + D_q·|ν_r|∘ν_r (element-wise), [X, Y, Z, K, M, N].
/// Both vectors are ≥ 0 (damping opposes motion). Units: D_l N·s/m or N·m·s/rad,
/// D_q N·s²/m² or N·m·s²/rad².
///
/// The translational part (X, Y, Z) acts at `centre_m`, from the water velocity there
/// (v_r + ω × r_d), and so has a moment r_d × f about the CG; the rotational part (K, M, N)
/// is about the CG. Each linear coefficient fades with the speed through the water U_r as
/// D_l,i·exp(−c_i·U_r), c = `linear_fade_per_mps` (Fossen's low-speed damping, which gives
/// way to the quadratic drag and the lift at cruise speed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    pub linear: [f64; 6],
    pub quadratic: [f64; 6],
    /// Where the damping forces act (the hull's centre of drag), m from the CG, {b}.
    /// Omitted: the CG, so they have no moment. A torpedo hull drags along its axis: its
    /// centre, the negative of `mass.cg_m`.
    #[serde(default)]
    pub centre_m: [f64; 3],
    /// Fade c_i of each linear coefficient with the speed through the water, 1/(m/s);
    /// D_l,i·exp(−c_i·U_r). Omitted: 0 (no fade).
    #[serde(default)]
    pub linear_fade_per_mps: [f64; 6],
}

/// Hull lift and cross-flow drag of a torpedo hull (Fossen 2021, Sec. 8.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HullHydrodynamics {
    /// Reference (planform) area S for hull lift, m².
    pub lift_area_m2: f64,
    /// Hull lift-curve slope C_Lα, 1/rad.
    pub lift_slope_per_rad: f64,
    /// 2-D cross-flow drag coefficient C_dc of the hull section (≈ 1.0–1.2 for a cylinder).
    pub cross_flow_drag_coefficient: f64,
    /// Where the hull lift acts (its centre of pressure) on the hull's axis, x from the CG,
    /// m, negative aft. The lift is computed from the angle of attack at the CG; its moment
    /// opposes the Munk moment of the added mass when the centre is aft of the CG.
    /// Omitted: 0, at the CG (no moment).
    #[serde(default)]
    pub lift_centre_x_m: f64,
    /// Fixed (unactuated) fins: passive lifting surfaces that give the hull its weathervane
    /// stability.
    #[serde(default)]
    pub fixed_fins: Vec<Keyed<FixedFin>>,
}

/// A fixed fin: lift f = −½ρ·A·C_Lα·u_r·v_n along `normal`, with v_n the water-relative
/// velocity of the fin along its normal (the incidence term, as for control surfaces).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FixedFin {
    pub name: String,
    /// Position from the CG, m, {b}.
    pub position_m: [f64; 3],
    /// Unit normal of the fin, {b}.
    pub normal: [f64; 3],
    pub area_m2: f64,
    pub lift_slope_per_rad: f64,
}

/// One effector: geometry, model and actuator dynamics (paper (15)–(17)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EffectorSpec {
    pub name: String,
    /// Effector-model plugin id: `seahelm.effector.thruster` or
    /// `seahelm.effector.control_surface` (or a third party's).
    pub model: String,
    /// Parameters handed to the model plugin as JSON. For the thruster:
    /// `thrust_coefficient_n_s2` (k of f = k|n|n, N/(rad/s)²) and `dead_zone_rad_s`; for the
    /// control surface: `area_m2`, `lift_slope_per_rad`, `min_speed_m_s`.
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, Value>")]
    pub params: Params,
    /// Where the model plugin runs: `process` or `in_process` (as for a plugin slot).
    /// Omitted: `in_process` for the standard models, `process` for a third party's.
    #[serde(default)]
    pub isolation: Option<seahelm_common::plugin_slot::Isolation>,
    /// Position r_i from the CG, m, {b}.
    pub position_m: [f64; 3],
    /// Positive force direction f̄_i, {b}, unit length.
    pub direction: [f64; 3],
    /// Thruster input bounds, rad/s (give these or the `_deg` ones).
    #[serde(default)]
    pub input_min_rad_s: Option<f64>,
    #[serde(default)]
    pub input_max_rad_s: Option<f64>,
    /// Thruster acceleration limit, rad/s².
    #[serde(default)]
    pub rate_limit_rad_s2: Option<f64>,
    /// Control-surface deflection bounds, degrees.
    #[serde(default)]
    pub input_min_deg: Option<f64>,
    #[serde(default)]
    pub input_max_deg: Option<f64>,
    /// Control-surface slew limit, deg/s.
    #[serde(default)]
    pub rate_limit_deg_s: Option<f64>,
    /// First-order actuator time constant, s (0: no lag).
    pub time_constant_s: f64,
    /// Allocation weight W_ii of (20), > 0.
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// The navigation sensors fitted. Depth and AHRS are mandatory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorSuite {
    pub depth: Keyed<DepthSensorSpec>,
    pub ahrs: Keyed<AhrsSpec>,
    #[serde(default)]
    pub dvl: Option<Keyed<DvlSpec>>,
    #[serde(default)]
    pub ins: Option<Keyed<InsSpec>>,
    #[serde(default)]
    pub gps: Option<Keyed<GpsSpec>>,
    #[serde(default)]
    pub usbl: Option<Keyed<UsblSpec>>,
    /// Actuator position feedback (shaft encoders, fin potentiometers): what the executive's
    /// fault detection compares with its reference model. Omitted: the defaults below.
    #[serde(default)]
    pub actuator_feedback: Keyed<ActuatorFeedbackSpec>,
    /// The effectors' own health monitors (thruster drivers' fault flags, fin servos'
    /// alarms), reporting each effector working or failed every control tick. Omitted: the
    /// vehicle has none, and only the fault detection's residual finds a failed actuator.
    #[serde(default)]
    pub actuator_health: Option<Keyed<ActuatorHealthSpec>>,
}

/// A health monitor on every effector: it reports an effector failed `delay_s` after the
/// effector dies or jams (a driver's overcurrent or a servo's position-loop alarm). It does
/// not see a loss of effectiveness (a fouled propeller or a damaged fin moves normally).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorHealthSpec {
    /// From the failure to the monitor's report, s.
    #[serde(default = "default_health_delay")]
    pub delay_s: f64,
}

fn default_health_delay() -> f64 {
    1.0
}

/// Measured actuator positions, one reading per actuator every control tick, with seeded
/// white noise (its own random stream, like every sensor).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFeedbackSpec {
    /// Control-surface deflection noise, 1σ, degrees.
    #[serde(default = "default_surface_noise")]
    pub surface_noise_std_deg: f64,
    /// Shaft-speed noise, 1σ, rad/s.
    #[serde(default = "default_shaft_noise")]
    pub thruster_noise_std_rad_s: f64,
}

fn default_surface_noise() -> f64 {
    0.1
}
fn default_shaft_noise() -> f64 {
    0.2
}

impl Default for ActuatorFeedbackSpec {
    fn default() -> Self {
        ActuatorFeedbackSpec {
            surface_noise_std_deg: default_surface_noise(),
            thruster_noise_std_rad_s: default_shaft_noise(),
        }
    }
}

/// Executive-side actuator fault detection and isolation (docs/VEHICLES.md).
///
/// Each control tick the executive advances a reference model of every healthy actuator
/// (the lag, rate limit and bounds of its `effectors` entry) on the commands it sent, and
/// compares it with the measured position. A residual |u_measured − u_model| above
/// `threshold_fraction` of the actuator's input range for `debounce_s` isolates the
/// actuator: its availability ε_i becomes 0 (latched) and the allocation is rebuilt without
/// it (18). An isolated actuator that holds still is classified `stuck` at the mean measured
/// position (or `dead` at its neutral input); with `compensate_stuck` its force
/// t_i·h(u_stuck) is subtracted from the demanded wrench so that the healthy effectors cancel
/// it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FaultDetectionSpec {
    /// Run the detector. Off: every actuator stays available whatever it does (no fault
    /// management at all; for comparisons).
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Subtract a stuck actuator's wrench from the demand before allocating. Off: a stuck
    /// actuator is only marked unavailable, and its force is an unmodelled disturbance.
    #[serde(default = "yes")]
    pub compensate_stuck: bool,
    /// Residual threshold as a fraction of the input range (u_max − u_min), in (0, 1].
    #[serde(default = "default_threshold_fraction")]
    pub threshold_fraction: f64,
    /// How long the residual must stay above the threshold, s, > 0.
    #[serde(default = "default_debounce")]
    pub debounce_s: f64,
}

fn yes() -> bool {
    true
}
fn default_threshold_fraction() -> f64 {
    0.05
}
fn default_debounce() -> f64 {
    1.0
}

impl Default for FaultDetectionSpec {
    fn default() -> Self {
        FaultDetectionSpec {
            enabled: true,
            compensate_stuck: true,
            threshold_fraction: default_threshold_fraction(),
            debounce_s: default_debounce(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DepthSensorSpec {
    pub model: String,
    pub rate_hz: f64,
    pub noise_std_m: f64,
    #[serde(default)]
    pub bias_m: f64,
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub dropout_probability: f64,
}

/// Attitude and heading reference (compass): roll, pitch, heading and body rates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AhrsSpec {
    pub model: String,
    pub rate_hz: f64,
    /// Roll and pitch noise, 1σ, degrees.
    pub attitude_noise_std_deg: f64,
    /// Heading noise, 1σ, degrees.
    pub heading_noise_std_deg: f64,
    /// Constant heading bias (uncompensated magnetic deviation), degrees.
    #[serde(default)]
    pub heading_bias_deg: f64,
    /// Body-rate noise, 1σ, deg/s.
    pub rate_noise_std_deg_s: f64,
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub dropout_probability: f64,
}

/// Downward-looking DVL: bottom-track velocity and altitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DvlSpec {
    pub model: String,
    pub rate_hz: f64,
    /// No bottom lock beyond this altitude, m.
    pub max_range_m: f64,
    /// No bottom lock below this altitude, m.
    #[serde(default = "half")]
    pub min_range_m: f64,
    /// Velocity noise, 1σ per axis, m/s.
    pub velocity_noise_std_m_s: f64,
    /// Constant velocity bias per body axis, m/s.
    #[serde(default)]
    pub velocity_bias_m_s: [f64; 3],
    pub altitude_noise_std_m: f64,
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub dropout_probability: f64,
}

fn half() -> f64 {
    0.5
}

/// Integrated DVL-aided INS (SPRINT-Nav): position, attitude, body velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InsSpec {
    pub model: String,
    pub rate_hz: f64,
    /// White position noise, 1σ, m.
    pub position_noise_std_m: f64,
    /// Horizontal position random walk, m/√s (the drift between fixes).
    pub position_random_walk_m_sqrt_s: f64,
    /// Constant position bias [north, east], m.
    #[serde(default)]
    pub position_bias_m: [f64; 2],
    pub velocity_noise_std_m_s: f64,
    pub attitude_noise_std_deg: f64,
    pub heading_noise_std_deg: f64,
    pub rate_noise_std_deg_s: f64,
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub dropout_probability: f64,
}

/// GPS receiver: fixes only at the surface, after an acquisition time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GpsSpec {
    pub model: String,
    pub rate_hz: f64,
    /// Time continuously at the surface before the first fix, s.
    pub acquisition_time_s: f64,
    /// Antenna clear of the water while the depth is at most this, m.
    #[serde(default = "half")]
    pub max_depth_m: f64,
    /// Horizontal noise, 1σ per axis, m.
    pub noise_std_m: f64,
    /// Constant horizontal bias [north, east], m.
    #[serde(default)]
    pub bias_m: [f64; 2],
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub dropout_probability: f64,
}

/// Periodic USBL fixes relayed from a support vessel over the acoustic modem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UsblSpec {
    pub model: String,
    pub period_s: f64,
    /// Noise floor, 1σ per horizontal axis, m.
    pub noise_std_m: f64,
    /// Additional noise proportional to slant range from the origin, 1σ as a fraction.
    #[serde(default)]
    pub range_noise_fraction: f64,
    /// Constant bias [north, east, down], m (e.g. a transducer alignment error).
    #[serde(default)]
    pub bias_m: [f64; 3],
    /// Fix age when it arrives (acoustic travel + relay), s.
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub dropout_probability: f64,
}

/// Navigation settings (Sec. 4.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NavigationSpec {
    /// Complementary filter gain α of (5), in [0, 1]: the largest weight the dead-reckoned
    /// position keeps when a fix is fused. The weight actually used is the smaller of this and
    /// the Kalman weight σ_fix² / (σ_dr² + σ_fix²) of the grown dead-reckoning uncertainty.
    #[serde(default = "default_alpha")]
    pub complementary_gain: f64,
    /// A DVL or INS sample older than this is stale, s.
    #[serde(default = "default_timeout")]
    pub sensor_timeout_s: f64,
    /// How fast the horizontal position uncertainty (1σ per axis) grows while dead reckoning
    /// with DVL bottom track, m/s: the drift speed of a heading bias and a velocity bias.
    #[serde(default = "default_drift_dvl")]
    pub drift_rate_dvl_m_s: f64,
    /// How fast it grows while dead reckoning on the vehicle model (or with no valid
    /// attitude), m/s: dominated by the current, which the model does not see.
    #[serde(default = "default_drift_model")]
    pub drift_rate_model_m_s: f64,
}

fn default_drift_dvl() -> f64 {
    0.01
}
fn default_drift_model() -> f64 {
    0.1
}

fn default_alpha() -> f64 {
    0.9
}
fn default_timeout() -> f64 {
    2.0
}

impl Default for NavigationSpec {
    fn default() -> Self {
        NavigationSpec {
            complementary_gain: default_alpha(),
            sensor_timeout_s: default_timeout(),
            drift_rate_dvl_m_s: default_drift_dvl(),
            drift_rate_model_m_s: default_drift_model(),
        }
    }
}

pub use seahelm_common::plugin_slot::PluginSlot;

/// Default guidance mode per plane (Sec. 4.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GuidanceSlots {
    pub frontal: Keyed<PluginSlot>,
    pub vertical: Keyed<PluginSlot>,
    pub horizontal: Keyed<PluginSlot>,
}

/// The two 3-DOF regulators of Sec. 4.4: linear velocity (13) and orientation (14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RegulatorSlots {
    pub velocity: Keyed<PluginSlot>,
    pub orientation: Keyed<PluginSlot>,
}

/// What the helm's emergency drives directly, bypassing the chain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Emergency {
    #[serde(default)]
    pub description: String,
    pub actuators: Vec<Keyed<EmergencyCommand>>,
}

/// One effector's emergency command: `command_rad_s` for thrusters, `command_deg` for surfaces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmergencyCommand {
    pub effector: String,
    #[serde(default)]
    pub command_rad_s: Option<f64>,
    #[serde(default)]
    pub command_deg: Option<f64>,
}
