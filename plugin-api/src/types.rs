//! Plain `#[repr(C)]` values that cross the plugin boundary on the tick path.
//!
//! Conventions, everywhere in this crate:
//! - the navigation frame {n} is local North-East-Down on a tangent plane at the mission origin;
//! - the body frame {b} follows SNAME: x forward, y starboard, z down;
//! - angles are radians, Euler angles are ZYX (roll φ, pitch θ, yaw ψ), yaw measured from North
//!   towards East; distances are metres, speeds m/s, forces N, moments N·m, time s;
//! - depth is positive down, altitude is positive up from the seabed.
//!
//! Nothing here allocates: every value is `Copy` and fixed-size, so a tick-path call passes
//! them by reference or writes them into a buffer the caller owns.

use abi_stable::{std_types::ROption, StableAbi};

/// The largest number of effectors one vehicle may carry. Fixed so that allocation problems
/// are fixed-size values; 16 covers every vehicle in the paper with room to spare.
pub const MAX_EFFECTORS: usize = 16;
/// The largest number of waypoints a deliberative avoidance strategy may propose.
pub const MAX_PATH_POINTS: usize = 32;

/// Where the navigation solution came from (paper Sec. 4.1, the hierarchy).
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NavSource {
    /// Integrated INS solution (e.g. SPRINT-Nav), used directly.
    Ins = 0,
    /// Dead reckoning (4) with DVL bottom-track velocity.
    DeadReckoningDvl = 1,
    /// Dead reckoning (4) with body velocity from the vehicle's steady-state model.
    DeadReckoningModel = 2,
    /// No valid solution: the estimate is held, not propagated.
    Invalid = 3,
}

/// The navigation estimate handed to every plugin.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct NavState {
    /// Simulation or mission time, s, monotonic. Never read from a clock inside a plugin.
    pub time_s: f64,
    /// Geodetic latitude, degrees, WGS-84.
    pub lat_deg: f64,
    /// Geodetic longitude, degrees, WGS-84.
    pub lon_deg: f64,
    /// Position in {n}: north m, east m, depth m (positive down).
    pub position_ned_m: [f64; 3],
    /// ZYX Euler angles of {b} relative to {n}: roll, pitch, yaw, rad. Yaw in (−π, π].
    pub euler_rad: [f64; 3],
    /// Body linear velocity ν₁ = [u, v, w] in {b}, m/s, relative to the ground.
    pub velocity_body_mps: [f64; 3],
    /// Body angular velocity ν₂ = [p, q, r] in {b}, rad/s.
    pub angular_velocity_body_radps: [f64; 3],
    /// Altitude above the seabed, m, when the DVL has bottom lock.
    pub altitude_m: ROption<f64>,
    /// Which level of the navigation hierarchy produced this estimate.
    pub source: NavSource,
}

impl NavState {
    /// A vehicle at rest at the origin, level, heading north, with no altitude.
    pub const AT_ORIGIN: NavState = NavState {
        time_s: 0.0,
        lat_deg: 0.0,
        lon_deg: 0.0,
        position_ned_m: [0.0; 3],
        euler_rad: [0.0; 3],
        velocity_body_mps: [0.0; 3],
        angular_velocity_body_radps: [0.0; 3],
        altitude_m: ROption::RNone,
        source: NavSource::Ins,
    };

    /// Depth, m, positive down.
    pub fn depth_m(&self) -> f64 {
        self.position_ned_m[2]
    }

    /// Horizontal position [north, east], m.
    pub fn ne_m(&self) -> [f64; 2] {
        [self.position_ned_m[0], self.position_ned_m[1]]
    }
}

/// What the active behaviour wants (paper Sec. 4): a track S→D on the horizontal plane, a
/// target depth valid along it, a cruise speed, an optional heading and a roll demand.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Track start S, [north, east] in {n}, m. Equal to `destination_ne_m` for a waypoint.
    pub start_ne_m: [f64; 2],
    /// Track destination D, [north, east] in {n}, m.
    pub destination_ne_m: [f64; 2],
    /// Target depth d_des, m, positive down.
    pub target_depth_m: f64,
    /// Cruise speed s_cr, m/s: the magnitude of the steady-state velocity.
    pub cruise_speed_mps: f64,
    /// Desired steady-state heading ψ_des, rad from North, when the behaviour sets one.
    pub heading_rad: ROption<f64>,
    /// Roll demand φ_des, rad (normally 0).
    pub roll_rad: f64,
}

impl Goal {
    /// Hold at the origin, at the surface, at rest.
    pub const IDLE: Goal = Goal {
        start_ne_m: [0.0; 2],
        destination_ne_m: [0.0; 2],
        target_depth_m: 0.0,
        cruise_speed_mps: 0.0,
        heading_rad: ROption::RNone,
        roll_rad: 0.0,
    };
}

/// Limits that hold for the whole behaviour (paper Sec. 4).
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct Constraints {
    /// Behaviour timeout, s from its start; `f64::INFINITY` for none.
    pub timeout_s: f64,
    /// Depth tolerance d_tol of (2), m.
    pub depth_tolerance_m: f64,
    /// Acceptance radius R_tol of (3), m.
    pub acceptance_radius_m: f64,
    /// Lowest allowed pitch demand θ_min, rad (negative is nose down).
    pub pitch_min_rad: f64,
    /// Highest allowed pitch demand θ_max, rad.
    pub pitch_max_rad: f64,
    /// Lowest heave demand w_min, m/s (negative is upwards).
    pub heave_min_mps: f64,
    /// Highest heave demand w_max, m/s (positive is downwards).
    pub heave_max_mps: f64,
    /// Minimum altitude h_des of (6), m; 0 disables the altitude constraint.
    pub min_altitude_m: f64,
}

impl Constraints {
    /// Permissive limits: no timeout, ±30° pitch, ±0.5 m/s heave, no altitude constraint.
    pub const DEFAULT: Constraints = Constraints {
        timeout_s: f64::INFINITY,
        depth_tolerance_m: 1.0,
        acceptance_radius_m: 10.0,
        pitch_min_rad: -0.523_598_775_598_298_8,
        pitch_max_rad: 0.523_598_775_598_298_8,
        heave_min_mps: -0.5,
        heave_max_mps: 0.5,
        min_altitude_m: 0.0,
    };
}

/// One set-point with its active flag. An inactive set-point leaves its DOF uncontrolled.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    pub value: f64,
    pub active: bool,
}

impl Setpoint {
    pub const INACTIVE: Setpoint = Setpoint {
        value: 0.0,
        active: false,
    };

    pub const fn active(value: f64) -> Setpoint {
        Setpoint {
            value,
            active: true,
        }
    }
}

/// Guidance output for the motion controller: body linear velocity demands (surge u_d, sway
/// v_d, heave w_d in m/s, {b}) and attitude demands (roll φ_d, pitch θ_d, yaw ψ_d in rad).
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct Setpoints {
    pub linear: [Setpoint; 3],
    pub angular: [Setpoint; 3],
}

impl Setpoints {
    pub const INACTIVE: Setpoints = Setpoints {
        linear: [Setpoint::INACTIVE; 3],
        angular: [Setpoint::INACTIVE; 3],
    };
}

/// Feedback from guidance to the helm, used for completion (1)–(3). `RNone` where the mode
/// producing it is not running (for example no depth error from a disabled vertical plane).
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct GuidanceFeedback {
    /// Depth error d̄ = d_des − d̂, m (positive: the vehicle is above its target).
    pub depth_error_m: ROption<f64>,
    /// Range to go r_togo = ‖p_D − p̂‖ on the horizontal plane, m.
    pub range_to_go_m: ROption<f64>,
    /// Signed cross-track error, m: positive when the vehicle is to starboard (right) of the
    /// track looking from S to D.
    pub cross_track_m: ROption<f64>,
}

impl GuidanceFeedback {
    pub const NONE: GuidanceFeedback = GuidanceFeedback {
        depth_error_m: ROption::RNone,
        range_to_go_m: ROption::RNone,
        cross_track_m: ROption::RNone,
    };
}

/// Everything a guidance mode reads on one tick.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct GuidanceInput {
    pub nav: NavState,
    pub goal: Goal,
    pub constraints: Constraints,
    /// Time since the previous call, s (> 0).
    pub dt_s: f64,
}

/// What one guidance plane writes. A mode writes only the DOFs of its plane
/// (frontal: roll; vertical: pitch and heave; horizontal: surge, sway, yaw) and leaves the
/// others inactive; the executive merges the three planes.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct PlaneOutput {
    pub setpoints: Setpoints,
    pub feedback: GuidanceFeedback,
}

impl PlaneOutput {
    pub const INACTIVE: PlaneOutput = PlaneOutput {
        setpoints: Setpoints::INACTIVE,
        feedback: GuidanceFeedback::NONE,
    };
}

/// Everything a 3-DOF regulator reads on one tick. A linear-velocity regulator (13) uses
/// `setpoints.linear` and `nav.velocity_body_mps`; an orientation regulator (14) uses
/// `setpoints.angular` and `nav.euler_rad`.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct RegulatorInput {
    pub nav: NavState,
    pub setpoints: Setpoints,
    /// Time since the previous call, s (> 0).
    pub dt_s: f64,
}

/// A 3-vector of the virtual wrench: forces in N or moments in N·m, in {b}.
pub type Vec3 = [f64; 3];

/// Virtual wrench τ = [f; m] in {b}: forces X, Y, Z in N, moments K, M, N in N·m.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force_n: [f64; 3],
    pub moment_nm: [f64; 3],
}

impl Wrench {
    pub const ZERO: Wrench = Wrench {
        force_n: [0.0; 3],
        moment_nm: [0.0; 3],
    };

    /// τ as one 6-vector [X, Y, Z, K, M, N].
    pub fn as_array(&self) -> [f64; 6] {
        let [x, y, z] = self.force_n;
        let [k, m, n] = self.moment_nm;
        [x, y, z, k, m, n]
    }

    pub fn from_array(t: [f64; 6]) -> Wrench {
        Wrench {
            force_n: [t[0], t[1], t[2]],
            moment_nm: [t[3], t[4], t[5]],
        }
    }
}

/// Outcome of a reactive avoidance strategy on one tick.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq)]
pub enum AvoidanceStatus {
    /// The goal is safe as given.
    Clear = 0,
    /// The goal was made safer (for example the depth demand saturated by (6)).
    Modified = 1,
    /// The strategy cannot make the goal safe: deliberative strategies are asked for a path.
    Failure = 2,
}

/// Everything an avoidance strategy reads on one tick.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct AvoidanceInput {
    pub nav: NavState,
    pub goal: Goal,
    pub constraints: Constraints,
}

/// What a reactive strategy writes: a goal and constraints never less safe than its input.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct AvoidanceOutput {
    pub goal: Goal,
    pub constraints: Constraints,
    pub status: AvoidanceStatus,
}

/// A path proposed by a deliberative strategy: waypoints [north, east] in {n}, m, to be
/// flown in order from the vehicle's position; the last one is the original destination.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct Path {
    pub points_ne_m: [[f64; 2]; MAX_PATH_POINTS],
    pub len: u32,
}

impl Path {
    pub const EMPTY: Path = Path {
        points_ne_m: [[0.0; 2]; MAX_PATH_POINTS],
        len: 0,
    };

    pub fn points(&self) -> &[[f64; 2]] {
        &self.points_ne_m[..(self.len as usize).min(MAX_PATH_POINTS)]
    }

    /// Appends a point; returns false (and drops it) when the path is full.
    pub fn push(&mut self, p: [f64; 2]) -> bool {
        let i = self.len as usize;
        if i >= MAX_PATH_POINTS {
            return false;
        }
        self.points_ne_m[i] = p;
        self.len += 1;
        true
    }
}

/// Geometry and limits of one effector (paper (15)–(17)).
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct EffectorGeometry {
    /// Position r_i of the effector relative to the centre of gravity, in {b}, m.
    pub position_m: [f64; 3],
    /// Unit direction f̄_i of positive force, in {b}.
    pub direction: [f64; 3],
    /// Lowest input command u_min (rad/s for a thruster, rad for a control surface).
    pub input_min: f64,
    /// Highest input command u_max.
    pub input_max: f64,
}

/// Speed and fluid state an effector model needs to evaluate f = h(u) (16).
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct FlowState {
    /// Speed of the water past the effector, m/s (for a control surface: surge speed
    /// through the water, U in f = ½ρU²A·C_L·δ).
    pub speed_mps: f64,
    /// Water density ρ, kg/m³.
    pub density_kgpm3: f64,
}

/// A control-allocation problem (paper (17)–(23)), fixed-size so that it crosses the
/// boundary without allocation. Columns beyond `n` are ignored.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct AllocationProblem {
    /// Number of effectors on the vehicle (available or not), ≤ MAX_EFFECTORS.
    pub n: u32,
    /// Columns t_i = [f̄_i; r_i × f̄_i] of (17), one per effector, in {b}.
    pub tcm_columns: [[f64; 6]; MAX_EFFECTORS],
    /// Availability ε_i of each effector (Sec. 4.5). Unavailable columns are left out of T.
    pub available: [bool; MAX_EFFECTORS],
    /// DOF selection E_DOF of (22): which of [X, Y, Z, K, M, N] are allocated.
    pub dof_selected: [bool; 6],
    /// Diagonal of the input weight W of (20), > 0. Larger means "use this effector less".
    pub weights: [f64; MAX_EFFECTORS],
    /// Diagonal of the DOF priority Q of (19), > 0, for algorithms that use it.
    pub dof_priority: [f64; 6],
    /// Force bounds [f_min, f_max] of each effector at the current flow, N: h(u_min), h(u_max).
    pub force_min_n: [f64; MAX_EFFECTORS],
    pub force_max_n: [f64; MAX_EFFECTORS],
    /// Demanded wrench τ_d as [X, Y, Z, K, M, N].
    pub demand: [f64; 6],
    /// Bumped by the executive whenever T, availability, selection or weights change, so an
    /// algorithm may cache factorisations between ticks (the pseudo-inverse of (20)).
    pub configuration_epoch: u64,
}

impl AllocationProblem {
    pub const EMPTY: AllocationProblem = AllocationProblem {
        n: 0,
        tcm_columns: [[0.0; 6]; MAX_EFFECTORS],
        available: [false; MAX_EFFECTORS],
        dof_selected: [true; 6],
        weights: [1.0; MAX_EFFECTORS],
        dof_priority: [1.0; 6],
        force_min_n: [0.0; MAX_EFFECTORS],
        force_max_n: [0.0; MAX_EFFECTORS],
        demand: [0.0; 6],
        configuration_epoch: 0,
    };
}

/// What an allocation algorithm writes.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct AllocationResult {
    /// Force f_i of each effector, N, within [force_min_n, force_max_n]; 0 for unavailable
    /// effectors and beyond `n`.
    pub forces_n: [f64; MAX_EFFECTORS],
    /// Wrench the forces produce, T·f, as [X, Y, Z, K, M, N] (all six DOFs).
    pub achieved: [f64; 6],
    /// Selected DOFs that no available effector can act on: lost authority.
    pub dof_lost: [bool; 6],
    /// True when a bound was active (the demand was not feasible).
    pub saturated: bool,
}

impl AllocationResult {
    pub const ZERO: AllocationResult = AllocationResult {
        forces_n: [0.0; MAX_EFFECTORS],
        achieved: [0.0; 6],
        dof_lost: [false; 6],
        saturated: false,
    };
}
