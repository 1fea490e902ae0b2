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
//! - 1.1 → checked against `compat::v1_1::SeahelmModule` (before the link fields of 1.2);
//! - 1.2 and later → checked against the current `SeahelmModule` (a newer minor only appends
//!   fields, which abi_stable accepts).
//!
//! Libraries are never unloaded: `lib_header_from_path` leaks them on purpose, because plugin
//! objects and the strings they return point into the library's code.
//!
//! # Verify, then load the verified bytes (docs/PLUGIN_API.md, "Before any code runs")
//!
//! [`verify`] runs before the dynamic loader sees a file: the path and owner checks and the
//! single read of [`super::trust`], the structural ELF check of [`super::elf`] and the
//! SHA-256, all on one in-memory copy, which is then written to a sealed memfd (no write,
//! grow, shrink or further sealing possible). [`LoadedModule::load_verified`] `dlopen`s
//! `/proc/self/fd/N` of that memfd, so the bytes hashed and checked are the bytes mapped:
//! replacing the file on disk afterwards changes nothing. Each memfd stays open for the life
//! of the process, like the library mapped from it, so its descriptor number (the name the
//! dynamic loader knows the library by) is never reused for another file.

use super::elf::{self, ElfProblem};
use super::error::PluginLoadError;
use super::trust;
use abi_stable::library::{lib_header_from_path, LibHeader, LibraryError, RootModule};
use abi_stable::sabi_types::VersionNumber;
use abi_stable::std_types::{RResult, RStr, RVec};
pub use seahelm_common::plugin_slot::Isolation;
use seahelm_plugin_api::compat::{v1_0, v1_1};
use seahelm_plugin_api::{
    AllocatorBox, AvoidanceBox, EffectorBox, GuidanceBox, HostServices, LinkBox, LinkInfo,
    LinkSetup, PluginError, PluginInfo, RegulatorBox, SeahelmModuleRef, API_VERSION,
};
use std::ffi::CString;
use std::io::Write;
use std::os::fd::{AsRawFd, FromRawFd, IntoRawFd, OwnedFd, RawFd};
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};

/// Where a plugin host process finds the code it is to load: the executive's sealed,
/// verified copy of `file`, which the host inherits as descriptor `fd`.
#[derive(Debug, Clone, Copy)]
pub struct Code<'a> {
    /// The file as named on the search path (for messages).
    pub file: &'a Path,
    /// The SHA-256 of the verified bytes.
    pub sha256: &'a str,
    /// The sealed memfd, open in the executive.
    pub fd: RawFd,
}

/// The root module of a file, in the layout of the API version it was built against.
#[derive(Clone, Copy)]
enum Root {
    V1_0(v1_0::SeahelmModuleRef),
    V1_1(v1_1::SeahelmModuleRef),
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
    sha256: String,
    panic: PanicStrategy,
    /// The sealed memfd the library was mapped from, open for the life of the process.
    code_fd: RawFd,
}

/// The panic strategy a plugin file was built with, from its build information.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanicStrategy {
    /// `panic = "unwind"`: panics are caught by the export layer and become errors.
    Unwind,
    /// `panic = "abort"`: a panic ends the process the plugin runs in.
    Abort,
    /// Not recorded (API 1.0, or a build from before the strategy was recorded).
    Unknown,
}

impl PanicStrategy {
    /// The strategy recorded in a build-information line.
    pub fn of_build_info(info: Option<&str>) -> PanicStrategy {
        let has = |word: &str| info.is_some_and(|i| i.split([',', ' ']).any(|w| w == word));
        if has(seahelm_plugin_api::export::PANIC_ABORT) {
            PanicStrategy::Abort
        } else if has(seahelm_plugin_api::export::PANIC_UNWIND) {
            PanicStrategy::Unwind
        } else {
            PanicStrategy::Unknown
        }
    }
}

/// A plugin file that passed every check of [`verify`], held in a sealed memfd, not yet
/// loaded: none of its code has run.
#[derive(Debug)]
pub struct Verified {
    path: PathBuf,
    sha256: String,
    memfd: OwnedFd,
    /// The ids of `mentions` (see [`verify_mentioning`]) that occur in the file's bytes.
    mentioned: Vec<String>,
}

impl Verified {
    /// The file as named on the search path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The SHA-256 of the bytes that will be loaded.
    pub fn sha256(&self) -> &str {
        &self.sha256
    }

    /// Which of the strings asked about in [`verify_mentioning`] occur in the file.
    pub fn mentioned(&self) -> &[String] {
        &self.mentioned
    }

    /// The verified bytes, for a plugin host process.
    pub fn code(&self) -> Code<'_> {
        Code {
            file: &self.path,
            sha256: &self.sha256,
            fd: self.memfd.as_raw_fd(),
        }
    }

    /// A second handle on the same sealed bytes (a duplicated descriptor).
    pub fn try_clone(&self) -> Result<Verified, PluginLoadError> {
        Ok(Verified {
            path: self.path.clone(),
            sha256: self.sha256.clone(),
            memfd: self
                .memfd
                .try_clone()
                .map_err(|e| PluginLoadError::Unreadable {
                    file: self.path.clone(),
                    reason: format!("duplicating its verified copy: {e}"),
                })?,
            mentioned: self.mentioned.clone(),
        })
    }

    /// The verified copy a plugin host process inherited as descriptor `fd` from the
    /// executive, which verified `path` and hashed it to `sha256`. The descriptor must be
    /// a memfd sealed against writing, growing and shrinking: anything else is refused.
    pub fn inherited(path: &Path, sha256: &str, fd: RawFd) -> Result<Verified, String> {
        let needed = libc::F_SEAL_SHRINK | libc::F_SEAL_GROW | libc::F_SEAL_WRITE;
        // SAFETY: fcntl on a descriptor number; a bad one is an error result.
        let seals = unsafe { libc::fcntl(fd, libc::F_GET_SEALS) };
        if seals < 0 || seals & needed != needed {
            return Err(format!(
                "descriptor {fd} is not the executive's sealed copy of `{}`",
                path.display()
            ));
        }
        // SAFETY: the executive handed this descriptor to this process for this use only.
        let memfd = unsafe { OwnedFd::from_raw_fd(fd) };
        Ok(Verified {
            path: path.to_path_buf(),
            sha256: sha256.to_string(),
            memfd,
            mentioned: Vec::new(),
        })
    }
}

/// Runs every check that needs none of the file's code, in order: owner and mode of the
/// path and file (symlinks resolved one component at a time), regular file, size cap, one
/// read into memory, ELF structure against the real length, SHA-256; then seals the bytes
/// into a memfd for [`LoadedModule::load_verified`].
pub fn verify(path: &Path) -> Result<Verified, PluginLoadError> {
    verify_mentioning(path, &[])
}

/// [`verify`], also noting which of `mentions` occur as byte strings in the file (how the
/// loader names the file a mismatched pin most likely belongs to, without running it).
pub fn verify_mentioning(path: &Path, mentions: &[&str]) -> Result<Verified, PluginLoadError> {
    let (file, _real) = trust::open_checked(path)?;
    let bytes = trust::read_capped(file, path)?;
    elf::check(&bytes).map_err(|p| match p {
        ElfProblem::Foreign(reason) => PluginLoadError::Unloadable {
            file: path.to_path_buf(),
            reason,
        },
        ElfProblem::Corrupt(reason) => PluginLoadError::BadFile {
            file: path.to_path_buf(),
            reason,
        },
    })?;
    let sha256 = trust::sha256_of(&bytes);
    let mentioned = mentions
        .iter()
        .filter(|m| !m.is_empty() && bytes.windows(m.len()).any(|w| w == m.as_bytes()))
        .map(|m| m.to_string())
        .collect();
    let memfd = sealed_memfd(path, &bytes)?;
    Ok(Verified {
        path: path.to_path_buf(),
        sha256,
        memfd,
        mentioned,
    })
}

/// `bytes` in a fresh memfd sealed against writing, growing, shrinking and further sealing.
fn sealed_memfd(path: &Path, bytes: &[u8]) -> Result<OwnedFd, PluginLoadError> {
    let fail = |what: &str, e: std::io::Error| PluginLoadError::Unreadable {
        file: path.to_path_buf(),
        reason: format!("{what}: {e}"),
    };
    // The name shows in /proc/self/maps as `/memfd:seahelm:<file name> (deleted)`.
    let mut name = b"seahelm:".to_vec();
    name.extend(path.file_name().map_or(&b"plugin"[..], |n| n.as_bytes()));
    name.truncate(240);
    name.retain(|&b| b != 0);
    let name = CString::new(name).expect("NUL bytes removed");
    let flags = libc::MFD_CLOEXEC | libc::MFD_ALLOW_SEALING;
    // Ask for an executable memfd explicitly where the kernel knows the flag (6.3+, which
    // may default memfds to non-executable); older kernels refuse the flag and need none.
    // SAFETY: `name` is NUL-terminated; results are checked.
    let mut fd = unsafe { libc::memfd_create(name.as_ptr(), flags | libc::MFD_EXEC) };
    if fd < 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::EINVAL) {
        // SAFETY: as above.
        fd = unsafe { libc::memfd_create(name.as_ptr(), flags) };
    }
    if fd < 0 {
        return Err(fail("memfd_create", std::io::Error::last_os_error()));
    }
    // SAFETY: a fresh descriptor owned by nobody else.
    let fd = unsafe { OwnedFd::from_raw_fd(fd) };
    let mut file = std::fs::File::from(fd);
    file.write_all(bytes)
        .map_err(|e| fail("writing the verified copy", e))?;
    let seals = libc::F_SEAL_SHRINK | libc::F_SEAL_GROW | libc::F_SEAL_WRITE | libc::F_SEAL_SEAL;
    // SAFETY: fcntl on a descriptor we own.
    if unsafe { libc::fcntl(file.as_raw_fd(), libc::F_ADD_SEALS, seals) } != 0 {
        return Err(fail(
            "sealing the verified copy",
            std::io::Error::last_os_error(),
        ));
    }
    Ok(OwnedFd::from(file))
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
    /// Verifies `path` ([`verify`]) and loads the verified bytes, for code in this process.
    pub fn load(path: &Path) -> Result<LoadedModule, PluginLoadError> {
        LoadedModule::load_verified(verify(path)?, Layout::ByVersion, Isolation::InProcess)
    }

    #[doc(hidden)]
    pub fn load_with(path: &Path, layout: Layout) -> Result<LoadedModule, PluginLoadError> {
        LoadedModule::load_verified(verify(path)?, layout, Isolation::InProcess)
    }

    /// Loads a verified file and checks its root module. The first code of the file runs
    /// here (its initialisers, when the dynamic loader maps it). With
    /// [`Isolation::InProcess`] a `panic = "abort"` build is refused.
    pub fn load_verified(
        v: Verified,
        layout: Layout,
        isolation: Isolation,
    ) -> Result<LoadedModule, PluginLoadError> {
        let Verified {
            path,
            sha256,
            memfd,
            ..
        } = v;
        let file = path;
        // Kept open for the life of the process (see the module documentation).
        let fd = memfd.into_raw_fd();
        let proc_path = PathBuf::from(format!("/proc/self/fd/{fd}"));
        let header =
            lib_header_from_path(&proc_path).map_err(|e| open_error(&file, &proc_path, e))?;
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
        } else if found.1 == 1 && layout == Layout::ByVersion {
            init::<v1_1::SeahelmModuleRef>(header, &file, &found_text).map(Root::V1_1)?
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
        let mut module = LoadedModule {
            path: file,
            api_version: found,
            root,
            sha256,
            panic: PanicStrategy::Unknown,
            code_fd: fd,
        };
        let build = module.build_info();
        module.panic = PanicStrategy::of_build_info(build.as_deref());
        if module.panic == PanicStrategy::Abort && isolation == Isolation::InProcess {
            return Err(PluginLoadError::PanicAbort {
                file: module.path,
                build: build.unwrap_or_default(),
            });
        }
        Ok(module)
    }

    /// The file this module came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The SHA-256 of the bytes that were loaded (not of the file on disk now).
    pub fn sha256(&self) -> &str {
        &self.sha256
    }

    /// The sealed bytes the library was mapped from, for a plugin host process.
    pub fn code(&self) -> Code<'_> {
        Code {
            file: &self.path,
            sha256: &self.sha256,
            fd: self.code_fd,
        }
    }

    /// The panic strategy the file records in its build information.
    pub fn panic_strategy(&self) -> PanicStrategy {
        self.panic
    }

    /// The plugin API version the file was built against.
    pub fn api_version(&self) -> (u32, u32, u32) {
        self.api_version
    }

    /// The self-description of every plugin in the file.
    pub fn catalogue(&self) -> Result<Vec<PluginInfo>, PluginError> {
        let r: RResult<RVec<PluginInfo>, PluginError> = match self.root {
            Root::V1_0(m) => m.catalogue()(),
            Root::V1_1(m) => m.catalogue()(),
            Root::Current(m) => m.catalogue()(),
        };
        r.into_result().map(RVec::into_vec)
    }

    /// The self-description of every link plugin in the file (none before API 1.2).
    pub fn links(&self) -> Result<Vec<LinkInfo>, PluginError> {
        match self.root {
            Root::V1_0(_) | Root::V1_1(_) => Ok(Vec::new()),
            Root::Current(m) => m.links()().into_result().map(RVec::into_vec),
        }
    }

    /// Opens link `id` of this file. `params` is JSON text, already validated by the caller
    /// against the link's schema; the link validates it again.
    pub fn new_link(
        &self,
        id: &str,
        params: &str,
        setup: &LinkSetup,
        host: HostServices,
    ) -> Result<LinkBox, PluginError> {
        let open = match self.root {
            Root::Current(m) => Some(m.new_link()),
            Root::V1_0(_) | Root::V1_1(_) => None,
        };
        let Some(open) = open else {
            return Err(PluginError::new(
                seahelm_plugin_api::ErrorKind::UnknownPlugin,
                format!(
                    "{} was built against plugin API {}.{}, which has no link plugins",
                    self.path.display(),
                    self.api_version.0,
                    self.api_version.1
                ),
            ));
        };
        open(RStr::from_str(id), RStr::from_str(params), setup, host).into_result()
    }

    /// How the file was built, one line; `None` for files built against API 1.0.
    pub fn build_info(&self) -> Option<String> {
        match self.root {
            Root::V1_0(_) => None,
            Root::V1_1(m) => Some(m.build_info()().into_string()),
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
                    Root::V1_1(m) => m.$name()(id, params, host),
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

/// `e` from opening `proc_path` (the memfd of `file`), told in terms of `file`.
fn open_error(file: &Path, proc_path: &Path, e: LibraryError) -> PluginLoadError {
    let file = file.to_path_buf();
    let proc_text = proc_path.display().to_string();
    let real_text = file.display().to_string();
    match e {
        LibraryError::OpenError { err, .. } => PluginLoadError::Unloadable {
            reason: err.to_string().replace(&proc_text, &real_text),
            file,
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
            reason: other.to_string().replace(&proc_text, &real_text),
            file,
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
