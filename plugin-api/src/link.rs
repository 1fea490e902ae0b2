// `#[sabi_trait]` expands to impls inside a const block, which rustc flags as non-local.
#![allow(non_local_definitions)]

//! The sixth kind, since API 1.2: a **vehicle link**, the executive's way to a vehicle that is
//! not in its process (a vehicle's own bus, a hardware-in-the-loop rig, another simulator).
//!
//! A link is the plugin form of the vehicle I/O boundary (`docs/ARCHITECTURE.md`): once a
//! control period the flight asks it for what the sensors said since the last tick
//! ([`Link::sense`]), hands it the tick's commands ([`Link::actuate`]), and asks it to return
//! when the next tick is due ([`Link::advance`]). A link owns its I/O: it runs in the
//! executive's process, never in a plugin host, and its calls are not on the deterministic
//! tick chain — a link waits for a clock, a socket or a bus by nature.
//!
//! Everything here is new in 1.2 and reached only through the root module's fields appended
//! in 1.2, so a file built against 1.0 or 1.1 loads unchanged (docs/PLUGIN_API.md,
//! "Versioning").
//!
//! Frames and units are the executive's, whatever the vehicle speaks: NED {n} and SNAME body
//! {b} (x forward, y starboard, z down), radians, metres, seconds of mission time; a link
//! converts from its vehicle's conventions (ROS's ENU/FLU, say) once, on its side.

use crate::describe::{ErrorKind, PluginError};
use crate::host::{Context, Logger};
use crate::params::{ParamSpec, Params};
use crate::traits::{contain, panic_message};
use crate::types::MAX_EFFECTORS;
use abi_stable::{
    sabi_trait,
    std_types::{RBox, ROption, RResult, RSlice, RStr, RString, RVec},
    StableAbi,
};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A link plugin's self-description, printed by `seahelm plugins`.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct LinkInfo {
    /// Globally unique id: lowercase dotted words, e.g. `seahelm.link.zenoh_ros2`.
    pub id: RString,
    /// Semantic version of the plugin itself.
    pub version: RString,
    /// One line, no trailing period.
    pub description: RString,
    /// JSON Schema (draft-07) of the parameter object, as for the other kinds.
    pub params_schema: RString,
}

/// How the executive wants an effector driven.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkActuation {
    /// A propeller or thruster, commanded by shaft speed, rad/s.
    Velocity = 0,
    /// A control surface, commanded by deflection, rad.
    Position = 1,
}

/// One effector, in the vehicle file's order: the order of every command and feedback array.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct LinkEffector {
    /// The vehicle file's name of the effector.
    pub name: RString,
    pub actuation: LinkActuation,
}

/// The sensors a real-time flight must hear from before it starts (the pre-dive check).
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LinkSensors {
    pub depth: bool,
    pub ahrs: bool,
    pub dvl: bool,
    pub ins: bool,
    pub actuator_feedback: bool,
}

/// What the executive tells a link when it opens it, besides its parameters.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct LinkSetup {
    /// The control period the flight ticks at, s.
    pub control_period_s: f64,
    /// Tick on the vehicle's clock (a simulator in lockstep) instead of the executive's
    /// monotonic clock.
    pub lockstep: bool,
    /// How long to wait for the vehicle when opening, s; no vehicle by then is an error.
    pub startup_timeout_s: f64,
    /// A vehicle silent this long during the flight is lost, s.
    pub link_timeout_s: f64,
    pub effectors: RVec<LinkEffector>,
    /// In real time, the sensors that must have reported before [`Link::open`] returns.
    pub required: LinkSensors,
}

/// Pressure depth, m, positive down.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkDepth {
    pub time_s: f64,
    pub depth_m: f64,
}

/// AHRS: ZYX Euler angles [φ, θ, ψ], rad, ψ from North in (−π, π]; body rates, rad/s.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkAhrs {
    pub time_s: f64,
    pub euler_rad: [f64; 3],
    pub rates_radps: [f64; 3],
}

/// DVL bottom track: velocity over ground in {b}, m/s, and altitude, m; NaN without lock.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkDvl {
    pub time_s: f64,
    pub bottom_lock: bool,
    pub velocity_body_mps: [f64; 3],
    pub altitude_m: f64,
}

/// An INS solution, with the INS's own validity flag.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkIns {
    pub time_s: f64,
    pub valid: bool,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub depth_m: f64,
    pub euler_rad: [f64; 3],
    pub velocity_body_mps: [f64; 3],
    pub rates_radps: [f64; 3],
}

/// A GPS or USBL fix; depth 0 for GPS.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkFix {
    pub time_s: f64,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub depth_m: f64,
}

/// An effector's own health report.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkHealth {
    Unreported = 0,
    Ok = 1,
    Failed = 2,
}

/// Everything the vehicle reported since the last tick; a sensor that said nothing is
/// `RNone`.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkReadings {
    pub time_s: f64,
    pub depth: ROption<LinkDepth>,
    pub ahrs: ROption<LinkAhrs>,
    pub dvl: ROption<LinkDvl>,
    pub ins: ROption<LinkIns>,
    pub gps: ROption<LinkFix>,
    pub usbl: ROption<LinkFix>,
    /// Measured shaft speed (rad/s) or deflection (rad), by effector index.
    pub actuator_positions: [f64; MAX_EFFECTORS],
    pub actuator_health: [LinkHealth; MAX_EFFECTORS],
    pub leak: bool,
}

impl LinkReadings {
    /// Nothing heard.
    pub const EMPTY: LinkReadings = LinkReadings {
        time_s: 0.0,
        depth: ROption::RNone,
        ahrs: ROption::RNone,
        dvl: ROption::RNone,
        ins: ROption::RNone,
        gps: ROption::RNone,
        usbl: ROption::RNone,
        actuator_positions: [0.0; MAX_EFFECTORS],
        actuator_health: [LinkHealth::Unreported; MAX_EFFECTORS],
        leak: false,
    };
}

/// A simulator's true state, where the vehicle on the link is one (telemetry's truth
/// columns). Frames as in the readings; every field NaN when unknown.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq)]
pub struct LinkTruth {
    pub time_s: f64,
    pub position_ned_m: [f64; 3],
    pub euler_rad: [f64; 3],
    pub velocity_body_mps: [f64; 3],
    pub velocity_water_body_mps: [f64; 3],
    pub angular_velocity_body_radps: [f64; 3],
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub seabed_depth_m: f64,
    pub altitude_m: f64,
    pub actuator_positions: [f64; MAX_EFFECTORS],
    pub effector_forces_n: [f64; MAX_EFFECTORS],
    pub effector_wrench: [f64; 6],
    pub kinetic_energy_j: f64,
}

/// How much an event matters to an operator.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkSeverity {
    Info = 0,
    Warning = 1,
    Error = 2,
}

/// One event of the helm's tick, as `summary.json` writes it.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct LinkEvent {
    /// Mission time, s.
    pub t_s: f64,
    /// The event's stable snake_case name.
    pub kind: RString,
    pub severity: LinkSeverity,
    pub detail: RString,
}

/// Why a link call failed.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkFailureKind {
    /// The vehicle refused this tick's commands.
    Refused = 0,
    /// The vehicle is gone: the link is down, or the link plugin can no longer be trusted
    /// (it panicked).
    Lost = 1,
}

/// The error of a link call.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct LinkFailure {
    pub kind: LinkFailureKind,
    pub message: RString,
}

impl LinkFailure {
    pub fn refused(message: impl Into<String>) -> LinkFailure {
        LinkFailure {
            kind: LinkFailureKind::Refused,
            message: RString::from(message.into()),
        }
    }

    pub fn lost(message: impl Into<String>) -> LinkFailure {
        LinkFailure {
            kind: LinkFailureKind::Lost,
            message: RString::from(message.into()),
        }
    }
}

/// A link, as its author writes it.
pub trait Link: Sized + Send + 'static {
    /// Lowercase dotted id, unique across all loaded files (`vendor.link.name`).
    const ID: &'static str;
    const VERSION: &'static str;
    const DESCRIPTION: &'static str;
    /// Every parameter, with unit, default and range. A parameter named `endpoint` (a string)
    /// is the one `seahelm run --connect ENDPOINT` sets.
    const PARAMS: &'static [ParamSpec];

    /// Reaches the vehicle, waiting up to `setup.startup_timeout_s` for it: in lockstep until
    /// its clock is heard, in real time until every sensor of `setup.required` has reported.
    /// An error names what was missing or wrong.
    fn open(params: &Params, setup: &LinkSetup, ctx: &Context) -> Result<Self, PluginError>;

    /// What arrived since the previous call, for the tick at mission time `t_s`. Readings
    /// that are malformed, non-finite, or stamped in the future are the link's to drop.
    fn sense(&mut self, t_s: f64, out: &mut LinkReadings) -> Result<(), LinkFailure>;

    /// Sends the tick's commands, one per effector of [`LinkSetup::effectors`].
    fn actuate(&mut self, t_s: f64, commands: &[f64]) -> Result<(), LinkFailure>;

    /// Returns when the tick at mission time `t_s` is due.
    fn advance(&mut self, t_s: f64) -> Result<(), LinkFailure>;

    /// A simulator's true state, when the vehicle on the link sends one and it is current.
    fn truth(&self) -> Option<LinkTruth> {
        None
    }

    /// How long the vehicle had been silent at the last [`Link::sense`], s (0 in lockstep).
    fn silent_s(&self) -> f64;

    /// The helm's behaviour and emergency after the tick at `t_s`, and the tick's events,
    /// for the vehicle's own software and its operators.
    fn report(&mut self, t_s: f64, behaviour: &str, emergency: bool, events: &[LinkEvent]) {
        let _ = (t_s, behaviour, emergency, events);
    }

    /// What the link measured over the flight, for `summary.json`, as a JSON object with
    /// the fields of `docs/LINK.md`'s `link` entry (`endpoint`, `clock`, `received`,
    /// `dropped`, `timing`, `round_trip`).
    fn measured(&self) -> String;
}

#[sabi_trait]
pub trait LinkFfi: Send {
    fn sense(&mut self, t_s: f64, out: &mut LinkReadings) -> RResult<(), LinkFailure>;
    fn actuate(&mut self, t_s: f64, commands: RSlice<'_, f64>) -> RResult<(), LinkFailure>;
    fn advance(&mut self, t_s: f64) -> RResult<(), LinkFailure>;
    fn truth(&self) -> ROption<LinkTruth>;
    fn silent_s(&self) -> f64;
    fn report(
        &mut self,
        t_s: f64,
        behaviour: RStr<'_>,
        emergency: bool,
        events: RSlice<'_, LinkEvent>,
    );
    #[sabi(last_prefix_field)]
    fn measured(&self) -> RString;
}

/// A link instance owned by the executive.
pub type LinkBox = LinkFfi_TO<'static, RBox<()>>;

/// An author's link behind the panic guard: a panic in any call is caught here, in the
/// plugin, and becomes [`LinkFailureKind::Lost`]; the instance is poisoned after it.
pub struct GuardedLink<T> {
    inner: T,
    log: Logger,
    poisoned: bool,
}

impl<T: Link> GuardedLink<T> {
    pub fn new(inner: T, log: Logger) -> GuardedLink<T> {
        GuardedLink {
            inner,
            log,
            poisoned: false,
        }
    }

    fn call<R>(
        &mut self,
        what: &str,
        f: impl FnOnce(&mut T) -> Result<R, LinkFailure>,
    ) -> RResult<R, LinkFailure> {
        contain(
            T::ID,
            &mut self.poisoned,
            self.log,
            what,
            || f(&mut self.inner),
            LinkFailure::lost,
        )
    }

    /// A read-only call: a panic poisons nothing it could see, so the fallback is returned.
    fn look<R>(&self, what: &str, fallback: R, f: impl FnOnce(&T) -> R) -> R {
        if self.poisoned {
            return fallback;
        }
        catch_unwind(AssertUnwindSafe(|| f(&self.inner))).unwrap_or_else(|payload| {
            self.log.error(&format!(
                "{} panicked in {what}: {}",
                T::ID,
                panic_message(&*payload)
            ));
            fallback
        })
    }
}

impl<T: Link> LinkFfi for GuardedLink<T> {
    fn sense(&mut self, t_s: f64, out: &mut LinkReadings) -> RResult<(), LinkFailure> {
        self.call("sense", |l| l.sense(t_s, out))
    }
    fn actuate(&mut self, t_s: f64, commands: RSlice<'_, f64>) -> RResult<(), LinkFailure> {
        self.call("actuate", |l| l.actuate(t_s, commands.as_slice()))
    }
    fn advance(&mut self, t_s: f64) -> RResult<(), LinkFailure> {
        self.call("advance", |l| l.advance(t_s))
    }
    fn truth(&self) -> ROption<LinkTruth> {
        self.look("truth", None, |l| l.truth()).into()
    }
    fn silent_s(&self) -> f64 {
        // A link that cannot say is taken as silent for ever: the link check then acts.
        self.look("silent_s", f64::INFINITY, |l| l.silent_s())
    }
    fn report(
        &mut self,
        t_s: f64,
        behaviour: RStr<'_>,
        emergency: bool,
        events: RSlice<'_, LinkEvent>,
    ) {
        let _ = self.call("report", |l| {
            l.report(t_s, behaviour.as_str(), emergency, events.as_slice());
            Ok(())
        });
    }
    fn measured(&self) -> RString {
        self.look("measured", String::from("{}"), |l| l.measured())
            .into()
    }
}

/// The error a link's construction returns when the id is not of a link.
pub(crate) fn not_a_link(id: &str) -> PluginError {
    PluginError::new(
        ErrorKind::UnknownPlugin,
        format!("`{id}` is not a link plugin"),
    )
}

/// Parameters and setup checked, the link opened and guarded.
pub(crate) fn open_guarded<T: Link>(
    params: &Params,
    setup: &LinkSetup,
    ctx: &Context,
) -> Result<LinkBox, PluginError> {
    if setup.effectors.len() > MAX_EFFECTORS {
        return Err(PluginError::invalid_input(format!(
            "{} effectors; a vehicle has at most {MAX_EFFECTORS}",
            setup.effectors.len()
        )));
    }
    let link = T::open(params, setup, ctx)?;
    Ok(LinkFfi_TO::from_value(
        GuardedLink::new(link, ctx.log),
        abi_stable::sabi_trait::TD_Opaque,
    ))
}
