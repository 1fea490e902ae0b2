//! Everything that can go wrong finding, loading, trusting and constructing a plugin.
//!
//! Every variant names the file (and the plugin id where there is one). A plugin problem is
//! always a configuration problem, never a crash: the command line reports each as bad input
//! (exit status 2).

use seahelm_plugin_api::{PluginError, PluginKind};
use std::path::PathBuf;

/// Why a plugin could not be loaded or constructed.
#[derive(Debug, thiserror::Error)]
pub enum PluginLoadError {
    /// A folder on the search path could not be listed.
    #[error("plugin folder `{}`: {reason}", .dir.display())]
    Folder { dir: PathBuf, reason: String },

    /// The file is a loadable shared library but not a Seahelm plugin.
    #[error("`{}` is not a Seahelm plugin: {reason}", .file.display())]
    NotAPlugin { file: PathBuf, reason: String },

    /// The dynamic loader refused the file (not a shared library, wrong architecture, a
    /// missing dependency).
    #[error("`{}` cannot be loaded as a shared library: {reason}", .file.display())]
    Unloadable { file: PathBuf, reason: String },

    /// The file could not be read, or its verified copy could not be made: an error in
    /// every folder, never a reason to skip the file.
    #[error("`{}` cannot be read: {reason}", .file.display())]
    Unreadable { file: PathBuf, reason: String },

    /// The file was built against another major version of the plugin API.
    #[error(
        "`{}` was built against plugin API {found}, but this executive implements plugin API \
         {host}; a plugin must be rebuilt for a new major version",
        .file.display()
    )]
    MajorMismatch {
        file: PathBuf,
        host: String,
        found: String,
    },

    /// The version matched but the layouts did not. `summary` holds the final `Error:`
    /// lines of abi_stable's report; the full report went to the debug log.
    #[error(
        "`{}` is ABI-incompatible: built against plugin API {found}, this executive implements \
         {host} (the full layout report is in the debug log, -vv)\n{summary}",
        .file.display()
    )]
    AbiIncompatible {
        file: PathBuf,
        host: String,
        found: String,
        summary: String,
    },

    /// Someone other than root or the running user could replace this file with code of
    /// their choosing: the file, a folder on its path or a symlink on its path is owned by
    /// another user, or is group- or world-writable.
    #[error("`{}` is refused: {what} {problem}; {fix}", .file.display())]
    Untrusted {
        file: PathBuf,
        /// "the plugin file", "the folder `...` on its path", "the symlink `...` on its path".
        what: String,
        problem: String,
        fix: String,
    },

    /// The path is not a complete, loadable regular file: a folder, a FIFO, a dangling
    /// link, a symlink loop, a file over the size cap, or a truncated or corrupt ELF image.
    #[error("`{}` is not a loadable plugin file: {reason}", .file.display())]
    BadFile { file: PathBuf, reason: String },

    /// A `panic = "abort"` build cannot be contained inside the executive: a panic in it
    /// would end the whole process.
    #[error(
        "`{}` is refused for loading into the executive: it was built with panic = \"abort\" \
         ({build}), so a panic in it would end the whole executive; rebuild it with \
         `panic = \"unwind\"` in the `[profile.release]` (and `[profile.dev]`) section of its \
         Cargo.toml",
        .file.display()
    )]
    PanicAbort { file: PathBuf, build: String },

    /// The file's SHA-256 differs from the one the vehicle file pins.
    #[error(
        "`{}` (plugin `{id}`) does not match the SHA-256 pinned by the vehicle file: expected \
         {expected}, found {actual}",
        .file.display()
    )]
    PinMismatch {
        id: String,
        file: PathBuf,
        expected: String,
        actual: String,
    },

    /// The pin itself is not a SHA-256 in hex.
    #[error("plugin `{id}`: `{pin}` is not a SHA-256 (64 hexadecimal digits)")]
    BadPin { id: String, pin: String },

    /// A pinned id is exported by no file that has its pinned SHA-256, and no other file on
    /// the search path names it either. No file was loaded.
    #[error(
        "plugin `{id}` is pinned by the vehicle file to SHA-256 {expected}, but no plugin \
         file on the search path has that SHA-256 (nothing was loaded)"
    )]
    PinNotFound { id: String, expected: String },

    /// A third-party file whose catalogue was read in a sandboxed child could not be
    /// described there: the child's own message (the same text an in-process load gives).
    #[error("{message}")]
    Described { file: PathBuf, message: String },

    /// The file's self-description could not be read or is malformed.
    #[error("`{}`: bad self-description: {reason}", .file.display())]
    BadCatalogue { file: PathBuf, reason: String },

    /// The same id is exported by two files.
    #[error(
        "plugin `{id}` is exported by two files, `{}` and `{}`; remove one from the search path",
        .first.display(), .second.display()
    )]
    DuplicateId {
        id: String,
        first: PathBuf,
        second: PathBuf,
    },

    /// No loaded file exports this id.
    #[error(
        "no {} plugin `{id}` on the search path{}{}",
        kind_word(*.kind), nearest_text(.nearest), skipped_text(.skipped)
    )]
    UnknownId {
        id: String,
        kind: Option<PluginKind>,
        nearest: Vec<String>,
        /// Why each file of a default folder that could not be loaded was skipped: one of
        /// them may be the file that exports `id`.
        skipped: Vec<String>,
    },

    /// The id exists but is of another kind than the one asked for.
    #[error(
        "plugin `{id}` (`{}`) is a {} plugin, not a {} plugin",
        .file.display(), .actual.as_str(), .asked.as_str()
    )]
    WrongKind {
        id: String,
        file: PathBuf,
        actual: PluginKind,
        asked: PluginKind,
    },

    /// A parameter was rejected, by the schema or by the plugin itself. The message names
    /// the parameter, its unit and its range.
    #[error("plugin `{id}` (`{}`): {message}", .file.display())]
    InvalidParameter {
        id: String,
        file: PathBuf,
        message: String,
        /// The parameter it is about, where the schema names one (`None` for the plugin's
        /// own refusals, whose text alone names it).
        parameter: Option<String>,
    },

    /// The plugin's constructor failed for another reason (including a caught panic).
    #[error("plugin `{id}` (`{}`) could not be constructed: {error}", .file.display())]
    Construction {
        id: String,
        file: PathBuf,
        error: PluginError,
    },

    /// No loaded file exports a link of this id.
    #[error(
        "no link plugin `{id}` on the search path{}{}",
        nearest_text(.nearest), skipped_text(.skipped)
    )]
    UnknownLink {
        id: String,
        nearest: Vec<String>,
        skipped: Vec<String>,
    },

    /// A third-party link the vehicle file did not agree to run in the executive's process.
    #[error(
        "link plugin `{id}` comes from `{}`, outside the install's own plugin folders, and a \
         link runs in the executive's process: write `isolation: in_process` in the vehicle \
         file's `link:` section to run it there",
        .file.display()
    )]
    LinkNotInProcess { id: String, file: PathBuf },
}

impl PluginLoadError {
    /// The stable machine code of this kind of error (`seahelm check --json`), one per
    /// variant: `plugin.` and the variant's name in snake_case.
    pub fn code(&self) -> &'static str {
        use PluginLoadError as E;
        match self {
            E::Folder { .. } => "plugin.folder",
            E::NotAPlugin { .. } => "plugin.not_a_plugin",
            E::Unloadable { .. } => "plugin.unloadable",
            E::Unreadable { .. } => "plugin.unreadable",
            E::MajorMismatch { .. } => "plugin.major_mismatch",
            E::AbiIncompatible { .. } => "plugin.abi_incompatible",
            E::Untrusted { .. } => "plugin.untrusted",
            E::BadFile { .. } => "plugin.bad_file",
            E::PanicAbort { .. } => "plugin.panic_abort",
            E::PinMismatch { .. } => "plugin.pin_mismatch",
            E::BadPin { .. } => "plugin.bad_pin",
            E::PinNotFound { .. } => "plugin.pin_not_found",
            E::Described { .. } => "plugin.sandbox_error",
            E::BadCatalogue { .. } => "plugin.bad_catalogue",
            E::DuplicateId { .. } => "plugin.duplicate_id",
            E::UnknownId { .. } => "plugin.unknown_id",
            E::WrongKind { .. } => "plugin.wrong_kind",
            E::InvalidParameter { .. } => "plugin.invalid_parameter",
            E::Construction { .. } => "plugin.construction",
            E::UnknownLink { .. } => "plugin.unknown_link",
            E::LinkNotInProcess { .. } => "plugin.link_not_in_process",
        }
    }

    /// The plugin file (or folder) the error is about, if it is about one.
    pub fn file(&self) -> Option<&std::path::Path> {
        use PluginLoadError as E;
        match self {
            E::Folder { dir: file, .. }
            | E::NotAPlugin { file, .. }
            | E::Unloadable { file, .. }
            | E::Unreadable { file, .. }
            | E::MajorMismatch { file, .. }
            | E::AbiIncompatible { file, .. }
            | E::Untrusted { file, .. }
            | E::BadFile { file, .. }
            | E::PanicAbort { file, .. }
            | E::PinMismatch { file, .. }
            | E::BadCatalogue { file, .. }
            | E::Described { file, .. }
            | E::DuplicateId { second: file, .. }
            | E::WrongKind { file, .. }
            | E::InvalidParameter { file, .. }
            | E::Construction { file, .. }
            | E::LinkNotInProcess { file, .. } => Some(file),
            E::BadPin { .. }
            | E::PinNotFound { .. }
            | E::UnknownId { .. }
            | E::UnknownLink { .. } => None,
        }
    }

    /// The plugin id of a vehicle file's `plugin_pins` entry the error is about.
    pub fn pinned_id(&self) -> Option<&str> {
        use PluginLoadError as E;
        match self {
            E::PinMismatch { id, .. } | E::BadPin { id, .. } | E::PinNotFound { id, .. } => {
                Some(id)
            }
            _ => None,
        }
    }
}

fn kind_word(kind: Option<PluginKind>) -> &'static str {
    kind.map_or("such", PluginKind::as_str)
}

fn skipped_text(skipped: &[String]) -> String {
    if skipped.is_empty() {
        String::new()
    } else {
        format!(" (files skipped as not loadable: {})", skipped.join("; "))
    }
}

fn nearest_text(nearest: &[String]) -> String {
    if nearest.is_empty() {
        "; `seahelm plugins` lists what is available".to_string()
    } else {
        seahelm_common::suggest::did_you_mean_of(nearest)
    }
}
