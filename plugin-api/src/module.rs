//! The root module every plugin `.so` exports: the catalogue of its plugins and one
//! constructor per kind.
//!
//! # Versioning (see docs/PLUGIN_API.md)
//!
//! The crate version is the ABI version. abi_stable 0.11 refuses a library whose root
//! module has *fewer* prefix fields than the host expects (upstream issue #118), so a host
//! cannot simply append fields and hope that old plugins still load. Instead:
//!
//! - within a major version, no existing type ever changes;
//! - a minor version may only append fields to this root module (and add new types reached
//!   only through them);
//! - the host keeps a frozen copy of the root module of every earlier minor version
//!   ([`crate::compat`]), reads the version a library was built against from its header,
//!   and checks the library against the root-module layout *of that version*.
//!
//! Version 1.1 added [`SeahelmModule::build_info`]; 1.2 added the sixth kind, vehicle links
//! ([`SeahelmModule::links`], [`SeahelmModule::new_link`]).

use crate::describe::{PluginError, PluginInfo};
use crate::host::HostServices;
use crate::link::{LinkBox, LinkInfo, LinkSetup};
use crate::traits::*;
use abi_stable::{
    declare_root_module_statics,
    library::RootModule,
    package_version_strings,
    sabi_types::VersionStrings,
    std_types::{RResult, RStr, RString, RVec},
    StableAbi,
};

#[repr(C)]
#[derive(StableAbi)]
#[sabi(kind(Prefix(prefix_ref = SeahelmModuleRef)))]
#[sabi(missing_field(panic))]
/// Constructors take the plugin id, its parameters as JSON text, and the host services.
pub struct SeahelmModule {
    /// Self-description of every plugin in this file.
    pub catalogue: extern "C" fn() -> RResult<RVec<PluginInfo>, PluginError>,
    pub new_guidance:
        extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<GuidanceBox, PluginError>,
    pub new_regulator:
        extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<RegulatorBox, PluginError>,
    pub new_avoidance:
        extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<AvoidanceBox, PluginError>,
    pub new_allocator:
        extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<AllocatorBox, PluginError>,
    pub new_effector:
        extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<EffectorBox, PluginError>,
    /// Since 1.1: how the file was built (API version, rustc, profile), one line.
    #[sabi(last_prefix_field)]
    pub build_info: extern "C" fn() -> RString,
    /// Since 1.2: self-description of every link plugin in this file (not in `catalogue`,
    /// whose roles are the five tick-chain kinds').
    pub links: extern "C" fn() -> RResult<RVec<LinkInfo>, PluginError>,
    /// Since 1.2: opens a link: its id, its parameters as JSON text, what the flight needs of
    /// it, and the host services.
    pub new_link: extern "C" fn(
        RStr<'_>,
        RStr<'_>,
        &LinkSetup,
        HostServices,
    ) -> RResult<LinkBox, PluginError>,
}

impl RootModule for SeahelmModuleRef {
    declare_root_module_statics! {SeahelmModuleRef}
    const BASE_NAME: &'static str = "seahelm_plugin";
    const NAME: &'static str = "seahelm_plugin";
    const VERSION_STRINGS: VersionStrings = package_version_strings!();
}

/// The API version this crate implements, as (major, minor, patch).
pub const API_VERSION: (u32, u32, u32) = parse_version(env!("CARGO_PKG_VERSION"));

const fn parse_version(s: &str) -> (u32, u32, u32) {
    let b = s.as_bytes();
    let mut parts = [0u32; 3];
    let mut i = 0;
    let mut p = 0;
    while i < b.len() && p < 3 {
        let c = b[i];
        if c == b'.' {
            p += 1;
        } else if c.is_ascii_digit() {
            parts[p] = parts[p] * 10 + (c - b'0') as u32;
        } else {
            break;
        }
        i += 1;
    }
    (parts[0], parts[1], parts[2])
}
