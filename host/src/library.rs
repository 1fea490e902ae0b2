//! Opening one plugin file and checking it against the root-module layout of the API
//! version it was built with.
//!
//! # Why not `RootModule::load_from_file`
//!
//! It caches per module *type*: a second file returns the first file's module. Each file is
//! opened on its own with [`lib_header_from_path`] instead.
//!
//! # Versioning (docs/PLUGIN_API.md)
//!
//! abi_stable 0.11 refuses a library whose root module has fewer prefix fields than the
//! host's type (upstream issue #118), so a host that appended `build_info` in 1.1 would refuse
//! every 1.0 plugin. The loader therefore reads the version the file was built against from
//! its header *before* checking layouts and picks the frozen root module of that minor
//! version from [`seahelm_plugin_api::compat`]:
//!
//! - major ≠ host major → refused, naming both versions;
//! - 1.0 → checked against `compat::v1_0::SeahelmModule`;
//! - 1.1 and later → checked against the current `SeahelmModule` (a newer minor only appends
//!   fields, which abi_stable accepts).
//!
//! Libraries are never unloaded: `lib_header_from_path` leaks them on purpose, because plugin
//! objects and the strings they return point into the library's code.

use super::error::PluginLoadError;
use super::trust;
use abi_stable::library::{lib_header_from_path, LibHeader, LibraryError, RootModule};
use abi_stable::sabi_types::VersionNumber;
use abi_stable::std_types::{RResult, RStr, RVec};
use seahelm_plugin_api::compat::v1_0;
use seahelm_plugin_api::{
    AllocatorBox, AvoidanceBox, EffectorBox, GuidanceBox, HostServices, PluginError, PluginInfo,
    RegulatorBox, SeahelmModuleRef, API_VERSION,
};
use std::path::{Path, PathBuf};

/// The root module of a file, in the layout of the API version it was built against.
#[derive(Clone, Copy)]
enum Root {
    V1_0(v1_0::SeahelmModuleRef),
    Current(SeahelmModuleRef),
}

/// Which root-module layout to check a file against.
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// The layout of the version the file declares (what the loader always does).
    ByVersion,
    /// The current layout whatever the file declares: reproduces upstream issue #118 in a
    /// test, to show why [`Layout::ByVersion`] is needed.
    ForceCurrent,
}

/// One plugin file, loaded and checked. Cheap to clone; the library itself stays loaded for
/// the life of the process.
#[derive(Clone)]
pub struct LoadedModule {
    path: PathBuf,
    api_version: (u32, u32, u32),
    root: Root,
}

impl std::fmt::Debug for LoadedModule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LoadedModule")
            .field("path", &self.path)
            .field("api_version", &self.api_version)
            .finish_non_exhaustive()
    }
}

/// The host's plugin API version, as text.
pub fn host_api_version() -> String {
    let (a, b, c) = API_VERSION;
    format!("{a}.{b}.{c}")
}

impl LoadedModule {
    /// Opens `path` after checking it is not world-writable, and checks its root module.
    pub fn load(path: &Path) -> Result<LoadedModule, PluginLoadError> {
        LoadedModule::load_with(path, Layout::ByVersion)
    }

    #[doc(hidden)]
    pub fn load_with(path: &Path, layout: Layout) -> Result<LoadedModule, PluginLoadError> {
        trust::refuse_world_writable(path)?;
        let file = path.to_path_buf();
        let header = lib_header_from_path(path).map_err(|e| open_error(&file, e))?;
        let consts = header.root_mod_consts();
        if consts.name().as_str() != <SeahelmModuleRef as RootModule>::NAME {
            return Err(PluginLoadError::NotAPlugin {
                file,
                reason: format!(
                    "it is an abi_stable library of another application (root module `{}`)",
                    consts.name()
                ),
            });
        }
        let version = VersionNumber::new(header.version_strings()).map_err(|e| {
            PluginLoadError::NotAPlugin {
                file: file.clone(),
                reason: format!("its plugin API version cannot be read: {e}"),
            }
        })?;
        let found = (version.major, version.minor, version.patch);
        let found_text = format!("{}.{}.{}", found.0, found.1, found.2);
        if found.0 != API_VERSION.0 {
            return Err(PluginLoadError::MajorMismatch {
                file,
                host: host_api_version(),
                found: found_text,
            });
        }
        let root = if found.1 == 0 && layout == Layout::ByVersion {
            init::<v1_0::SeahelmModuleRef>(header, &file, &found_text).map(Root::V1_0)?
        } else {
            init::<SeahelmModuleRef>(header, &file, &found_text).map(Root::Current)?
        };
        if found.1 > API_VERSION.1 {
            tracing::info!(
                file = %file.display(),
                "plugin built against newer plugin API {found_text} (host {}); only the {} \
                 features are used",
                host_api_version(),
                host_api_version()
            );
        }
        Ok(LoadedModule {
            path: file,
            api_version: found,
            root,
        })
    }

    /// The file this module came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The plugin API version the file was built against.
    pub fn api_version(&self) -> (u32, u32, u32) {
        self.api_version
    }

    /// The self-description of every plugin in the file.
    pub fn catalogue(&self) -> Result<Vec<PluginInfo>, PluginError> {
        let r: RResult<RVec<PluginInfo>, PluginError> = match self.root {
            Root::V1_0(m) => m.catalogue()(),
            Root::Current(m) => m.catalogue()(),
        };
        r.into_result().map(RVec::into_vec)
    }

    /// How the file was built, one line; `None` for files built against API 1.0.
    pub fn build_info(&self) -> Option<String> {
        match self.root {
            Root::V1_0(_) => None,
            Root::Current(m) => Some(m.build_info()().into_string()),
        }
    }
}

macro_rules! constructor {
    ($name:ident, $boxty:ty) => {
        impl LoadedModule {
            /// Calls the file's constructor. `params` is JSON text, already validated by the
            /// caller against the plugin's schema; the plugin validates it again.
            pub fn $name(
                &self,
                id: &str,
                params: &str,
                host: HostServices,
            ) -> Result<$boxty, PluginError> {
                let (id, params) = (RStr::from_str(id), RStr::from_str(params));
                match self.root {
                    Root::V1_0(m) => m.$name()(id, params, host),
                    Root::Current(m) => m.$name()(id, params, host),
                }
                .into_result()
            }
        }
    };
}

constructor!(new_guidance, GuidanceBox);
constructor!(new_regulator, RegulatorBox);
constructor!(new_avoidance, AvoidanceBox);
constructor!(new_allocator, AllocatorBox);
constructor!(new_effector, EffectorBox);

fn init<M: RootModule>(
    header: &'static LibHeader,
    file: &Path,
    found: &str,
) -> Result<M, PluginLoadError> {
    header.init_root_module::<M>().map_err(|e| match e {
        LibraryError::AbiInstability(report) => {
            let full = report.to_string();
            tracing::debug!(file = %file.display(), "abi_stable layout report:\n{full}");
            PluginLoadError::AbiIncompatible {
                file: file.to_path_buf(),
                host: host_api_version(),
                found: found.to_string(),
                summary: error_lines(&full),
            }
        }
        other => PluginLoadError::NotAPlugin {
            file: file.to_path_buf(),
            reason: format!("its root module could not be initialised: {other}"),
        },
    })
}

fn open_error(file: &Path, e: LibraryError) -> PluginLoadError {
    let file = file.to_path_buf();
    match e {
        LibraryError::OpenError { err, .. } => PluginLoadError::Unloadable {
            file,
            reason: err.to_string(),
        },
        LibraryError::GetSymbolError { .. } => PluginLoadError::NotAPlugin {
            file,
            reason: "it exports no abi_stable root module".to_string(),
        },
        LibraryError::InvalidAbiHeader(h) => PluginLoadError::NotAPlugin {
            file,
            reason: format!("it was built with an incompatible abi_stable ({h:?})"),
        },
        other => PluginLoadError::NotAPlugin {
            file,
            reason: other.to_string(),
        },
    }
}

/// The last `Error:` lines of an abi_stable layout report (it runs to about a thousand
/// lines; the operator needs the conclusion). Falls back to the last non-empty line.
pub(crate) fn error_lines(report: &str) -> String {
    const KEEP: usize = 4;
    let errors: Vec<&str> = report
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("Error:"))
        .collect();
    let picked: Vec<&str> = if errors.is_empty() {
        report
            .lines()
            .map(str::trim)
            .rfind(|l| !l.is_empty())
            .into_iter()
            .collect()
    } else {
        errors[errors.len().saturating_sub(KEEP)..].to_vec()
    };
    picked
        .iter()
        .map(|l| format!("  {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_lines_keeps_the_last_error_lines_only() {
        let report = "--- layout of A\n  field x\nError: a\n\n  more\n Error: b\nError: c\nError: d\nError: e\ntrailer\n";
        assert_eq!(
            error_lines(report),
            "  Error: b\n  Error: c\n  Error: d\n  Error: e"
        );
        assert_eq!(error_lines("one\nlast line\n\n"), "  last line");
    }
}
