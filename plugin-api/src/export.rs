//! Support for [`export_plugins!`](crate::export_plugins): a plugin file's list of
//! factories, and the constructors the root module dispatches to.

use crate::describe::{ErrorKind, PluginError, PluginInfo, PluginKind};
use crate::host::{Context, HostServices, Logger};
use crate::link::{not_a_link, open_guarded, Link, LinkBox, LinkInfo, LinkSetup};
use crate::params::{schema_json, Params};
use crate::traits::*;
use abi_stable::{
    sabi_trait::TD_Opaque,
    std_types::{RResult, RStr, RString, RVec},
};
use std::marker::PhantomData;

/// One exported plugin, type-erased inside its own file. Not part of the ABI.
pub trait Factory: Sync {
    /// The catalogue entry of a tick-chain plugin; `None` for a link.
    fn info(&self) -> Option<PluginInfo>;
    /// The description of a link; `None` for the other kinds.
    fn link_info(&self) -> Option<LinkInfo> {
        None
    }
    fn id(&self) -> &'static str;
    /// The tick-chain kind; `None` for a link.
    fn kind(&self) -> Option<PluginKind>;
    fn new_guidance(&self, _: &Params, _: &Context) -> Result<GuidanceBox, PluginError> {
        Err(wrong_kind(self, PluginKind::Guidance))
    }
    fn new_regulator(&self, _: &Params, _: &Context) -> Result<RegulatorBox, PluginError> {
        Err(wrong_kind(self, PluginKind::Regulator))
    }
    fn new_avoidance(&self, _: &Params, _: &Context) -> Result<AvoidanceBox, PluginError> {
        Err(wrong_kind(self, PluginKind::Avoidance))
    }
    fn new_allocator(&self, _: &Params, _: &Context) -> Result<AllocatorBox, PluginError> {
        Err(wrong_kind(self, PluginKind::Allocation))
    }
    fn new_effector(&self, _: &Params, _: &Context) -> Result<EffectorBox, PluginError> {
        Err(wrong_kind(self, PluginKind::Effector))
    }
    fn new_link(&self, _: &Params, _: &LinkSetup, _: &Context) -> Result<LinkBox, PluginError> {
        Err(not_a_link(self.id()))
    }
    fn params(&self) -> &'static [crate::ParamSpec];
}

/// Asked to construct a plugin of another kind than it was exported as. When its declared
/// role is of the kind asked for, the file's `export_plugins!` lists it under the wrong kind:
/// the message names both, so the author sees the cause.
fn wrong_kind<F: Factory + ?Sized>(f: &F, asked: PluginKind) -> PluginError {
    let (Some(info), Some(kind)) = (f.info(), f.kind()) else {
        let an = if asked.as_str().starts_with(['a', 'e']) {
            "an"
        } else {
            "a"
        };
        return PluginError::new(
            ErrorKind::UnknownPlugin,
            format!(
                "`{}` is a link plugin, not {an} {} plugin",
                f.id(),
                asked.as_str()
            ),
        );
    };
    let role = info.role;
    let a = |k: PluginKind| {
        let w = k.as_str();
        let an = if w.starts_with(['a', 'e']) { "an" } else { "a" };
        format!("{an} {w}")
    };
    let message = if role.kind() == asked {
        format!(
            "`{}` declares role `{}` ({} plugin) but is exported as {} plugin \
             (`export_plugins! {{ {}: ... }}`): export it as `{}`",
            f.id(),
            role.as_str(),
            a(asked),
            a(kind),
            kind.as_str(),
            asked.as_str()
        )
    } else {
        format!(
            "`{}` is {} plugin (role `{}`), not {} plugin",
            f.id(),
            a(kind),
            role.as_str(),
            a(asked)
        )
    };
    PluginError::new(ErrorKind::UnknownPlugin, message)
}

fn info_of<T: Plugin>() -> PluginInfo {
    PluginInfo {
        id: T::ID.into(),
        role: T::ROLE,
        version: T::VERSION.into(),
        description: T::DESCRIPTION.into(),
        params_schema: schema_json(T::PARAMS).into(),
    }
}

macro_rules! kind_factory {
    ($name:ident, $bound:ident, $kind:expr, $method:ident, $boxty:ty, $to:ident) => {
        #[allow(non_camel_case_types)]
        #[doc(hidden)]
        pub struct $name<T>(PhantomData<fn() -> T>);

        impl<T> $name<T> {
            pub const NEW: Self = $name(PhantomData);
        }

        impl<T: $bound> Factory for $name<T> {
            fn info(&self) -> Option<PluginInfo> {
                Some(info_of::<T>())
            }
            fn id(&self) -> &'static str {
                T::ID
            }
            fn kind(&self) -> Option<PluginKind> {
                Some($kind)
            }
            fn params(&self) -> &'static [crate::ParamSpec] {
                T::PARAMS
            }
            fn $method(&self, params: &Params, ctx: &Context) -> Result<$boxty, PluginError> {
                if T::ROLE.kind() != $kind {
                    return Err(PluginError::new(
                        ErrorKind::Internal,
                        format!(
                            "`{}` declares role {:?} but is exported as {}",
                            T::ID,
                            T::ROLE,
                            $kind.as_str()
                        ),
                    ));
                }
                let p = T::new(params, ctx)?;
                Ok($to::from_value(Guarded::new(p, ctx.log), TD_Opaque))
            }
        }
    };
}

kind_factory!(
    guidance,
    Guidance,
    PluginKind::Guidance,
    new_guidance,
    GuidanceBox,
    GuidanceFfi_TO
);
kind_factory!(
    regulator,
    Regulator,
    PluginKind::Regulator,
    new_regulator,
    RegulatorBox,
    RegulatorFfi_TO
);
kind_factory!(
    avoidance,
    Avoidance,
    PluginKind::Avoidance,
    new_avoidance,
    AvoidanceBox,
    AvoidanceFfi_TO
);
kind_factory!(
    allocation,
    Allocator,
    PluginKind::Allocation,
    new_allocator,
    AllocatorBox,
    AllocatorFfi_TO
);
kind_factory!(
    effector,
    Effector,
    PluginKind::Effector,
    new_effector,
    EffectorBox,
    EffectorFfi_TO
);

/// The factory of a link plugin.
#[allow(non_camel_case_types)]
#[doc(hidden)]
pub struct link<T>(PhantomData<fn() -> T>);

impl<T> link<T> {
    pub const NEW: Self = link(PhantomData);
}

impl<T: Link> Factory for link<T> {
    fn info(&self) -> Option<PluginInfo> {
        None
    }
    fn link_info(&self) -> Option<LinkInfo> {
        Some(LinkInfo {
            id: T::ID.into(),
            version: T::VERSION.into(),
            description: T::DESCRIPTION.into(),
            params_schema: schema_json(T::PARAMS).into(),
        })
    }
    fn id(&self) -> &'static str {
        T::ID
    }
    fn kind(&self) -> Option<PluginKind> {
        None
    }
    fn params(&self) -> &'static [crate::ParamSpec] {
        T::PARAMS
    }
    fn new_link(
        &self,
        params: &Params,
        setup: &LinkSetup,
        ctx: &Context,
    ) -> Result<LinkBox, PluginError> {
        open_guarded::<T>(params, setup, ctx)
    }
}

/// The catalogue of a file: its tick-chain plugins.
pub fn catalogue(factories: &[&dyn Factory]) -> RResult<RVec<PluginInfo>, PluginError> {
    guard("catalogue", || {
        Ok(factories.iter().filter_map(|f| f.info()).collect())
    })
}

/// The link plugins of a file.
pub fn links(factories: &[&dyn Factory]) -> RResult<RVec<LinkInfo>, PluginError> {
    guard("catalogue", || {
        Ok(factories.iter().filter_map(|f| f.link_info()).collect())
    })
}

/// Finds `id`, validates `params`, and calls `make` on the factory, all under the panic guard.
pub fn construct<B>(
    factories: &[&dyn Factory],
    id: RStr<'_>,
    params: RStr<'_>,
    host: HostServices,
    make: impl FnOnce(&dyn Factory, &Params, &Context) -> Result<B, PluginError>,
) -> RResult<B, PluginError> {
    guard("construction", || {
        let f = factories
            .iter()
            .find(|f| f.id() == id.as_str())
            .ok_or_else(|| {
                PluginError::new(
                    ErrorKind::UnknownPlugin,
                    format!("no plugin `{id}` in this file"),
                )
            })?;
        let p = Params::parse(params.as_str(), f.params())
            .map_err(|e| PluginError::new(e.kind, format!("{}: {}", f.id(), e.message)))?;
        let ctx = Context {
            log: Logger::new(host, f.id()),
        };
        make(*f, &p, &ctx)
    })
}

/// The word of [`build_info`] that says the file was built with `panic = "abort"`.
pub const PANIC_ABORT: &str = "panic=abort";
/// The word of [`build_info`] that says the file was built with `panic = "unwind"`.
pub const PANIC_UNWIND: &str = "panic=unwind";

/// One line describing how this file was built, as compiled into this crate (the panic
/// strategy as this crate was built; [`export_plugins!`](crate::export_plugins) passes the
/// plugin crate's own to [`build_info_of`] instead).
pub fn build_info() -> RString {
    build_info_of(cfg!(panic = "abort"))
}

/// One line describing how this file was built: API version, profile and panic strategy,
/// e.g. `seahelm-plugin-api 1.2.0, release build, panic=unwind`. `panic_abort` is
/// `cfg!(panic = "abort")` evaluated in the plugin's crate. The host reads the
/// [`PANIC_ABORT`] / [`PANIC_UNWIND`] word: a `panic = "abort"` build cannot be contained
/// inside the executive and is refused there.
pub fn build_info_of(panic_abort: bool) -> RString {
    format!(
        "seahelm-plugin-api {}, {} build, {}",
        env!("CARGO_PKG_VERSION"),
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        if panic_abort {
            PANIC_ABORT
        } else {
            PANIC_UNWIND
        }
    )
    .into()
}

/// Exports a set of plugins from a `cdylib`: one invocation per crate.
///
/// ```ignore
/// seahelm_plugin_api::export_plugins! {
///     guidance: TrackFollowing,
///     guidance: Disabled,
///     regulator: VelocityPid,
/// }
/// ```
///
/// Each type implements [`Plugin`](crate::Plugin) and the trait of its kind, or
/// [`Link`](crate::Link) for `link: Type`. Every call into
/// the plugins — catalogue, construction, tick — runs under `catch_unwind` inside this file.
#[macro_export]
macro_rules! export_plugins {
    ($($kind:ident : $ty:ty),+ $(,)?) => {
        #[doc(hidden)]
        pub mod __seahelm_export {
            #[allow(unused_imports)]
            use super::*;
            use $crate::abi_stable::std_types::{RResult, RStr, RString, RVec};
            use $crate::export::Factory;

            pub static FACTORIES: &[&dyn Factory] = &[$(&$crate::export::$kind::<$ty>::NEW),+];

            extern "C" fn catalogue() -> RResult<RVec<$crate::PluginInfo>, $crate::PluginError> {
                $crate::export::catalogue(FACTORIES)
            }
            extern "C" fn new_guidance(id: RStr<'_>, p: RStr<'_>, h: $crate::HostServices)
                -> RResult<$crate::GuidanceBox, $crate::PluginError> {
                $crate::export::construct(FACTORIES, id, p, h, |f, p, c| f.new_guidance(p, c))
            }
            extern "C" fn new_regulator(id: RStr<'_>, p: RStr<'_>, h: $crate::HostServices)
                -> RResult<$crate::RegulatorBox, $crate::PluginError> {
                $crate::export::construct(FACTORIES, id, p, h, |f, p, c| f.new_regulator(p, c))
            }
            extern "C" fn new_avoidance(id: RStr<'_>, p: RStr<'_>, h: $crate::HostServices)
                -> RResult<$crate::AvoidanceBox, $crate::PluginError> {
                $crate::export::construct(FACTORIES, id, p, h, |f, p, c| f.new_avoidance(p, c))
            }
            extern "C" fn new_allocator(id: RStr<'_>, p: RStr<'_>, h: $crate::HostServices)
                -> RResult<$crate::AllocatorBox, $crate::PluginError> {
                $crate::export::construct(FACTORIES, id, p, h, |f, p, c| f.new_allocator(p, c))
            }
            extern "C" fn new_effector(id: RStr<'_>, p: RStr<'_>, h: $crate::HostServices)
                -> RResult<$crate::EffectorBox, $crate::PluginError> {
                $crate::export::construct(FACTORIES, id, p, h, |f, p, c| f.new_effector(p, c))
            }
            extern "C" fn links() -> RResult<RVec<$crate::LinkInfo>, $crate::PluginError> {
                $crate::export::links(FACTORIES)
            }
            extern "C" fn new_link(
                id: RStr<'_>,
                p: RStr<'_>,
                setup: &$crate::LinkSetup,
                h: $crate::HostServices,
            ) -> RResult<$crate::LinkBox, $crate::PluginError> {
                $crate::export::construct(FACTORIES, id, p, h, |f, p, c| f.new_link(p, setup, c))
            }
            extern "C" fn build_info() -> RString {
                // Evaluated here, in the plugin's own crate, with its own profile.
                $crate::export::build_info_of(cfg!(panic = "abort"))
            }

            /// The module value, for in-process tests of this crate.
            pub fn module() -> $crate::SeahelmModuleRef {
                use $crate::abi_stable::prefix_type::PrefixTypeTrait;
                $crate::SeahelmModule {
                    catalogue,
                    new_guidance,
                    new_regulator,
                    new_avoidance,
                    new_allocator,
                    new_effector,
                    build_info,
                    links,
                    new_link,
                }
                .leak_into_prefix()
            }

            pub fn seahelm_root_module() -> $crate::SeahelmModuleRef {
                module()
            }

            // What `#[abi_stable::export_root_module]` generates, spelled with `$crate` paths
            // so that a plugin crate needs no direct dependency on abi_stable. The symbol
            // name is abi_stable 0.11's `ROOT_MODULE_LOADER_NAME` (a test pins it).
            #[no_mangle]
            #[allow(non_upper_case_globals)]
            pub static _1as_0lib_1header_0root_bmodule_bloader: $crate::abi_stable::library::LibHeader = {
                extern "C" fn erased_module() -> $crate::abi_stable::library::RootModuleResult {
                    $crate::abi_stable::library::__call_root_module_loader(seahelm_root_module)
                }
                // SAFETY: the constructor returns exactly the `SeahelmModuleRef` whose layout
                // is recorded here, as the attribute macro would generate.
                unsafe {
                    $crate::abi_stable::library::LibHeader::from_constructor::<$crate::SeahelmModuleRef>(
                        erased_module,
                        $crate::abi_stable::library::CheckTypeLayout::Yes,
                    )
                }
            };
        }
    };
}
