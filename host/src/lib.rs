//! Finding, loading, trusting and constructing plugins.
//!
//! - [`search`]: the search path (`--plugin-path`, `SEAHELM_PLUGIN_PATH`, the executable's
//!   folder, `../lib/seahelm/plugins`);
//! - [`library`]: one `.so` opened and layout-checked against the root module of the API
//!   version it was built with (the versioning policy of docs/PLUGIN_API.md);
//! - [`registry`]: every plugin id of every file; construction by id with parameter
//!   validation;
//! - [`fault`]: instances wrapped so that an error, a caught panic or a non-finite output
//!   becomes a [`Fault`] for the tick chain; [`finite`]: what a finite output is, shared
//!   with the conformance suite;
//! - [`trust`]: owner and mode of the path and file, the single capped read, SHA-256 pins;
//!   [`elf`]: the structural check of the image before the dynamic loader sees it;
//!   [`host`]: the logging callback.
//! - [`isolate`]: a plugin in a sandboxed host process of its own, behind the same boxes.

pub mod elf;
pub mod error;
pub mod fault;
pub mod finite;
pub mod host;
pub mod isolate;
pub mod library;
pub mod params;
pub mod registry;
pub mod search;
pub mod trust;

pub use error::PluginLoadError;
pub use fault::{
    CheckedAllocator, CheckedAvoidance, CheckedEffector, CheckedGuidance, CheckedRegulator, Fault,
    FaultCause,
};
pub use host::host_services;
pub use library::{host_api_version, LoadedModule, PanicStrategy};
pub use params::ParamDescription;
pub use registry::{LinkDescription, LoadOptions, PluginDescription, Registry};
pub use seahelm_common::plugin_slot::Isolation;
pub use seahelm_common::suggest;
pub use search::{DirOrigin, SearchDir, SearchPath, PLUGIN_PATH_ENV};
pub use trust::{sha256_hex, MAX_PLUGIN_BYTES};
