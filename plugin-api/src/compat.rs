//! Frozen root-module layouts of earlier minor versions, for the host to check old plugins
//! against. Never edit a module here: it must stay byte-for-byte the layout that version
//! shipped. Add one module per released minor version.

/// API 1.1: the root module before the link fields were appended.
pub mod v1_1 {
    use crate::describe::PluginInfo;
    use crate::host::HostServices;
    use crate::traits::*;
    use crate::PluginError;
    use abi_stable::{
        declare_root_module_statics,
        library::RootModule,
        sabi_types::VersionStrings,
        std_types::{RResult, RStr, RString, RVec},
        StableAbi,
    };

    #[repr(C)]
    #[derive(StableAbi)]
    #[sabi(kind(Prefix(prefix_ref = SeahelmModuleRef)))]
    #[sabi(missing_field(panic))]
    pub struct SeahelmModule {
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
        #[sabi(last_prefix_field)]
        pub build_info: extern "C" fn() -> RString,
    }

    impl RootModule for SeahelmModuleRef {
        declare_root_module_statics! {SeahelmModuleRef}
        const BASE_NAME: &'static str = "seahelm_plugin";
        const NAME: &'static str = "seahelm_plugin";
        const VERSION_STRINGS: VersionStrings = VersionStrings::new("1.1.0");
    }
}

/// API 1.0: the root module before `build_info` was appended.
pub mod v1_0 {
    use crate::describe::PluginInfo;
    use crate::host::HostServices;
    use crate::traits::*;
    use crate::PluginError;
    use abi_stable::{
        declare_root_module_statics,
        library::RootModule,
        sabi_types::VersionStrings,
        std_types::{RResult, RStr, RVec},
        StableAbi,
    };

    #[repr(C)]
    #[derive(StableAbi)]
    #[sabi(kind(Prefix(prefix_ref = SeahelmModuleRef)))]
    #[sabi(missing_field(panic))]
    pub struct SeahelmModule {
        pub catalogue: extern "C" fn() -> RResult<RVec<PluginInfo>, PluginError>,
        pub new_guidance:
            extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<GuidanceBox, PluginError>,
        pub new_regulator:
            extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<RegulatorBox, PluginError>,
        pub new_avoidance:
            extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<AvoidanceBox, PluginError>,
        pub new_allocator:
            extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<AllocatorBox, PluginError>,
        #[sabi(last_prefix_field)]
        pub new_effector:
            extern "C" fn(RStr<'_>, RStr<'_>, HostServices) -> RResult<EffectorBox, PluginError>,
    }

    impl RootModule for SeahelmModuleRef {
        declare_root_module_statics! {SeahelmModuleRef}
        const BASE_NAME: &'static str = "seahelm_plugin";
        const NAME: &'static str = "seahelm_plugin";
        const VERSION_STRINGS: VersionStrings = VersionStrings::new("1.0.0");
    }
}
