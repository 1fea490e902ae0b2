//! Where plugins are looked for, in order (as docs/PLUGIN_API.md documents it):
//!
//! 1. each `--plugin-path DIR`, in the order given;
//! 2. each folder of `SEAHELM_PLUGIN_PATH` (colon-separated; empty entries ignored);
//! 3. the folder of the running executable (where `cargo build --release` puts the standard
//!    plugins beside `seahelm`);
//! 4. `../lib/seahelm/plugins` beside the executable (an installed layout).
//!
//! Folders 1–2 are *explicit*: a missing folder, or a `.so` in it that is not a Seahelm
//! plugin, is an error — including an entry named `*.so` that is not a regular file (a
//! folder, a FIFO, a dangling symlink, a symlink loop): it is listed here and refused by the
//! loader, never skipped. Folders 3–4 are *defaults*: missing is fine, entries that are not
//! regular files (after following symlinks) are not listed, and foreign libraries are
//! skipped with a debug log line. Only files directly in a folder are considered, never
//! sub-folders (so `target/release/deps` is never scanned).

use super::error::PluginLoadError;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// The environment variable holding extra plugin folders, colon-separated.
pub const PLUGIN_PATH_ENV: &str = "SEAHELM_PLUGIN_PATH";

/// Why a folder is on the search path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DirOrigin {
    CommandLine,
    Environment,
    ExecutableFolder,
    InstalledLib,
}

impl DirOrigin {
    /// Whether the operator named this folder, so that problems in it are errors.
    pub fn is_explicit(self) -> bool {
        matches!(self, DirOrigin::CommandLine | DirOrigin::Environment)
    }

    pub fn as_str(self) -> &'static str {
        match self {
            DirOrigin::CommandLine => "--plugin-path",
            DirOrigin::Environment => PLUGIN_PATH_ENV,
            DirOrigin::ExecutableFolder => "executable folder",
            DirOrigin::InstalledLib => "../lib/seahelm/plugins",
        }
    }
}

/// One folder of the search path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SearchDir {
    pub path: PathBuf,
    pub origin: DirOrigin,
}

/// One candidate plugin file, with the folder it was found in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Candidate {
    pub path: PathBuf,
    pub origin: DirOrigin,
}

/// The ordered list of plugin folders.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SearchPath {
    dirs: Vec<SearchDir>,
}

impl SearchPath {
    /// The standard search path: `cli_dirs`, then `SEAHELM_PLUGIN_PATH`, then the folders of
    /// the running executable.
    ///
    /// A relative folder is taken from the working folder, once, here: an isolated plugin's
    /// host process starts in a scratch folder of its own, where the same relative path
    /// would name nothing.
    pub fn standard(cli_dirs: &[PathBuf]) -> SearchPath {
        let env = std::env::var_os(PLUGIN_PATH_ENV);
        let exe = std::env::current_exe().ok();
        let mut search = SearchPath::from_parts(cli_dirs, env.as_deref(), exe.as_deref());
        if let Ok(cwd) = std::env::current_dir() {
            for d in &mut search.dirs {
                if d.path.is_relative() {
                    d.path = cwd.join(&d.path);
                }
            }
        }
        search
    }

    /// The standard search path from explicit inputs (for tests and embedding).
    pub fn from_parts(cli_dirs: &[PathBuf], env: Option<&OsStr>, exe: Option<&Path>) -> SearchPath {
        let mut dirs: Vec<SearchDir> = cli_dirs
            .iter()
            .map(|p| SearchDir {
                path: p.clone(),
                origin: DirOrigin::CommandLine,
            })
            .collect();
        if let Some(env) = env {
            dirs.extend(
                std::env::split_paths(env)
                    .filter(|p| !p.as_os_str().is_empty())
                    .map(|path| SearchDir {
                        path,
                        origin: DirOrigin::Environment,
                    }),
            );
        }
        if let Some(folder) = exe.and_then(Path::parent) {
            dirs.push(SearchDir {
                path: folder.to_path_buf(),
                origin: DirOrigin::ExecutableFolder,
            });
            dirs.push(SearchDir {
                path: folder.join("../lib/seahelm/plugins"),
                origin: DirOrigin::InstalledLib,
            });
        }
        SearchPath { dirs }
    }

    /// Only these folders, all explicit: no environment, no executable folder.
    pub fn only(dirs: &[PathBuf]) -> SearchPath {
        SearchPath::from_parts(dirs, None, None)
    }

    pub fn dirs(&self) -> &[SearchDir] {
        &self.dirs
    }

    /// Every `*.so` entry directly in each folder, folders in order and entries sorted by
    /// name within a folder. In an explicit folder every such entry is listed whatever its
    /// type, for the loader to refuse what is not a regular file; in a default folder only
    /// entries that are regular files (after following symlinks). A file reached twice (the
    /// same folder named twice, or a symlink) is listed once, at its first place.
    pub fn candidates(&self) -> Result<Vec<Candidate>, PluginLoadError> {
        let mut out: Vec<Candidate> = Vec::new();
        let mut seen: Vec<PathBuf> = Vec::new();
        for dir in &self.dirs {
            let entries = match std::fs::read_dir(&dir.path) {
                Ok(e) => e,
                Err(e) if !dir.origin.is_explicit() => {
                    tracing::debug!(dir = %dir.path.display(), error = %e, "skipping default plugin folder");
                    continue;
                }
                Err(e) => {
                    return Err(PluginLoadError::Folder {
                        dir: dir.path.clone(),
                        reason: format!("cannot be read ({}): {e}", dir.origin.as_str()),
                    })
                }
            };
            let explicit = dir.origin.is_explicit();
            let mut files: Vec<PathBuf> = entries
                .filter_map(|e| e.ok())
                .map(|e| e.path())
                // `is_file` follows links without opening: a FIFO is never opened here.
                .filter(|p| p.extension() == Some(OsStr::new("so")) && (explicit || p.is_file()))
                .collect();
            files.sort();
            for path in files {
                let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
                if seen.contains(&key) {
                    continue;
                }
                seen.push(key);
                out.push(Candidate {
                    path,
                    origin: dir.origin,
                });
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_is_cli_then_env_then_exe_folder_then_lib() {
        let sp = SearchPath::from_parts(
            &[PathBuf::from("/a"), PathBuf::from("/b")],
            Some(OsStr::new("/c::/d")),
            Some(Path::new("/opt/seahelm/bin/seahelm")),
        );
        let got: Vec<(String, DirOrigin)> = sp
            .dirs()
            .iter()
            .map(|d| (d.path.display().to_string(), d.origin))
            .collect();
        assert_eq!(
            got,
            [
                ("/a".to_string(), DirOrigin::CommandLine),
                ("/b".to_string(), DirOrigin::CommandLine),
                ("/c".to_string(), DirOrigin::Environment),
                ("/d".to_string(), DirOrigin::Environment),
                ("/opt/seahelm/bin".to_string(), DirOrigin::ExecutableFolder),
                (
                    "/opt/seahelm/bin/../lib/seahelm/plugins".to_string(),
                    DirOrigin::InstalledLib
                ),
            ]
        );
    }

    #[test]
    fn scans_only_so_files_directly_in_the_folder_once_each() {
        let dir = std::env::temp_dir().join(format!("seahelm-search-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("deps")).unwrap();
        for f in ["b.so", "a.so", "notes.txt", "deps/c.so"] {
            std::fs::write(dir.join(f), b"x").unwrap();
        }
        // The same folder twice must not list its files twice.
        let sp = SearchPath::only(&[dir.clone(), dir.clone()]);
        let names: Vec<String> = sp
            .candidates()
            .unwrap()
            .iter()
            .map(|c| c.path.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["a.so", "b.so"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn non_files_named_so_are_listed_in_an_explicit_folder_only() {
        let dir = std::env::temp_dir().join(format!("seahelm-search-kinds-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("dir.so")).unwrap();
        std::fs::write(dir.join("a.so"), b"x").unwrap();
        std::os::unix::fs::symlink(dir.join("missing"), dir.join("dangling.so")).unwrap();
        let names = |sp: SearchPath| -> Vec<String> {
            sp.candidates()
                .unwrap()
                .iter()
                .filter(|c| c.path.starts_with(&dir))
                .map(|c| c.path.file_name().unwrap().to_string_lossy().into_owned())
                .collect()
        };
        assert_eq!(
            names(SearchPath::only(std::slice::from_ref(&dir))),
            ["a.so", "dangling.so", "dir.so"]
        );
        // As the executable's folder (a default), only the regular file.
        assert_eq!(
            names(SearchPath::from_parts(
                &[],
                None,
                Some(&dir.join("seahelm"))
            )),
            ["a.so"]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_explicit_folder_is_an_error_a_missing_default_is_not() {
        let missing = PathBuf::from("/nonexistent/seahelm/plugins");
        let err = SearchPath::only(std::slice::from_ref(&missing))
            .candidates()
            .unwrap_err();
        assert!(
            err.to_string().contains("/nonexistent/seahelm/plugins"),
            "{err}"
        );
        let defaults = SearchPath::from_parts(&[], None, Some(&missing.join("seahelm")));
        assert_eq!(defaults.candidates().unwrap(), []);
    }
}
