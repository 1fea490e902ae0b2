//! How a plugin describes itself, and the error value every call returns.

use abi_stable::{std_types::RString, StableAbi};

/// The five tick-chain plugin kinds (docs/PLUGIN_API.md, "The five tick-chain kinds"); the
/// sixth, a vehicle link, has no role in the chain and is described apart ([`crate::link`]).
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PluginKind {
    Guidance = 0,
    Regulator = 1,
    Avoidance = 2,
    Allocation = 3,
    Effector = 4,
}

impl PluginKind {
    pub const ALL: [PluginKind; 5] = [
        PluginKind::Guidance,
        PluginKind::Regulator,
        PluginKind::Avoidance,
        PluginKind::Allocation,
        PluginKind::Effector,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            PluginKind::Guidance => "guidance",
            PluginKind::Regulator => "regulator",
            PluginKind::Avoidance => "avoidance",
            PluginKind::Allocation => "allocation",
            PluginKind::Effector => "effector",
        }
    }
}

/// What exactly a plugin serves, within its kind.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PluginRole {
    /// Guidance for the frontal plane (roll), Sec. 4.3.1.
    GuidanceFrontal = 0,
    /// Guidance for the vertical plane (pitch, heave), Sec. 4.3.2.
    GuidanceVertical = 1,
    /// Guidance for the horizontal plane (surge, sway, yaw), Sec. 4.3.3.
    GuidanceHorizontal = 2,
    /// 3-DOF linear-velocity regulator: forces from velocity errors, (13).
    RegulatorVelocity = 3,
    /// 3-DOF orientation regulator: moments from attitude errors, (14).
    RegulatorOrientation = 4,
    /// Reactive avoidance: always runs, may only make the goal safer, Sec. 4.2.
    AvoidanceReactive = 5,
    /// Deliberative avoidance: runs when a reactive strategy fails, proposes a path.
    AvoidanceDeliberative = 6,
    /// Control allocation algorithm, Sec. 4.5.
    Allocation = 7,
    /// Effector model f = h(u), (16).
    Effector = 8,
}

impl PluginRole {
    /// Every role, in the order of their discriminants.
    pub const ALL: [PluginRole; 9] = [
        PluginRole::GuidanceFrontal,
        PluginRole::GuidanceVertical,
        PluginRole::GuidanceHorizontal,
        PluginRole::RegulatorVelocity,
        PluginRole::RegulatorOrientation,
        PluginRole::AvoidanceReactive,
        PluginRole::AvoidanceDeliberative,
        PluginRole::Allocation,
        PluginRole::Effector,
    ];

    /// The role [`PluginRole::as_str`] names, if any.
    pub fn from_name(name: &str) -> Option<PluginRole> {
        PluginRole::ALL.into_iter().find(|r| r.as_str() == name)
    }

    pub fn kind(self) -> PluginKind {
        match self {
            PluginRole::GuidanceFrontal
            | PluginRole::GuidanceVertical
            | PluginRole::GuidanceHorizontal => PluginKind::Guidance,
            PluginRole::RegulatorVelocity | PluginRole::RegulatorOrientation => {
                PluginKind::Regulator
            }
            PluginRole::AvoidanceReactive | PluginRole::AvoidanceDeliberative => {
                PluginKind::Avoidance
            }
            PluginRole::Allocation => PluginKind::Allocation,
            PluginRole::Effector => PluginKind::Effector,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            PluginRole::GuidanceFrontal => "frontal",
            PluginRole::GuidanceVertical => "vertical",
            PluginRole::GuidanceHorizontal => "horizontal",
            PluginRole::RegulatorVelocity => "velocity",
            PluginRole::RegulatorOrientation => "orientation",
            PluginRole::AvoidanceReactive => "reactive",
            PluginRole::AvoidanceDeliberative => "deliberative",
            PluginRole::Allocation => "allocation",
            PluginRole::Effector => "effector",
        }
    }
}

/// A plugin's self-description, printed by `seahelm plugins`.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct PluginInfo {
    /// Globally unique id: lowercase dotted words, e.g. `seahelm.guidance.track_following`.
    pub id: RString,
    pub role: PluginRole,
    /// Semantic version of the plugin itself (not of the API).
    pub version: RString,
    /// One line, no trailing period.
    pub description: RString,
    /// JSON Schema (draft-07) of the parameter object, with `default`, `minimum`, `maximum`
    /// and the SI unit as `x-unit` on each property.
    pub params_schema: RString,
}

/// Why a plugin call failed.
#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// A parameter was rejected at construction.
    InvalidParameter = 0,
    /// An input could not be used (for example non-finite).
    InvalidInput = 1,
    /// The plugin panicked; the export layer caught it.
    Panic = 2,
    /// The requested plugin id is not in this file.
    UnknownPlugin = 3,
    /// Anything else.
    Internal = 4,
}

/// The error value of every plugin call. Allocates only on the error path.
#[repr(C)]
#[derive(StableAbi, Debug, Clone, PartialEq)]
pub struct PluginError {
    pub kind: ErrorKind,
    pub message: RString,
}

impl PluginError {
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> PluginError {
        PluginError {
            kind,
            message: RString::from(message.into()),
        }
    }

    pub fn invalid_parameter(message: impl Into<String>) -> PluginError {
        PluginError::new(ErrorKind::InvalidParameter, message)
    }

    pub fn invalid_input(message: impl Into<String>) -> PluginError {
        PluginError::new(ErrorKind::InvalidInput, message)
    }
}

impl std::fmt::Display for PluginError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind {
            ErrorKind::InvalidParameter => "invalid parameter",
            ErrorKind::InvalidInput => "invalid input",
            ErrorKind::Panic => "panic",
            ErrorKind::UnknownPlugin => "unknown plugin",
            ErrorKind::Internal => "internal error",
        };
        write!(f, "{kind}: {}", self.message)
    }
}

impl std::error::Error for PluginError {}
