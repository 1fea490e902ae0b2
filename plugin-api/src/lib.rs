//! `seahelm-plugin-api`: the stable ABI between the Seahelm executive and its plugins.
//!
//! Types and traits only — no GNC math, no I/O. A plugin crate is a `cdylib` (+ `rlib` for
//! its own tests) that depends on this crate alone, implements [`Plugin`] and one kind trait
//! ([`Guidance`], [`Regulator`], [`Avoidance`], [`Allocator`], [`Effector`]) per plugin — or
//! [`Link`], the sixth kind, for a way to a vehicle — and
//! calls [`export_plugins!`] once. The contract for each kind — frames, units, signs, which
//! thread calls what, the time budget and what is forbidden on the tick path — is in
//! `docs/PLUGIN_API.md`.

pub mod compat;
pub mod describe;
pub mod export;
pub mod host;
pub mod link;
pub mod module;
pub mod params;
pub mod traits;
pub mod types;

pub use abi_stable;
pub use describe::{ErrorKind, PluginError, PluginInfo, PluginKind, PluginRole};
pub use host::{Context, HostServices, LogLevel, Logger};
pub use link::{Link, LinkBox, LinkFailure, LinkInfo, LinkReadings, LinkSetup, LinkTruth};
pub use module::{SeahelmModule, SeahelmModuleRef, API_VERSION};
pub use params::{schema_json, ParamSpec, ParamType, Params};
pub use traits::{
    Allocator, AllocatorBox, Avoidance, AvoidanceBox, Effector, EffectorBox, Guidance, GuidanceBox,
    Plugin, Regulator, RegulatorBox,
};
pub use types::*;
