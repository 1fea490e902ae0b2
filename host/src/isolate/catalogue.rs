//! A third-party plugin file's catalogue read in a child, so that listing the plugins
//! (and `check` and `run`, for every file whose plugins run isolated) runs none of a third
//! party's code in the executive: the child (`seahelm __plugin-catalogue FILE SHA256 CODE_FD
//! SCRATCH`) inherits the executive's verified copy of the file (a sealed memfd), enters the
//! plugin host's sandbox ([`super::sandbox`], every layer) before the dynamic loader maps it,
//! reads the root module's catalogue and build information and prints them as one JSON line
//! after the marker [`MARKER`]. Anything else on its standard output (a plugin's own prints)
//! is ignored.

use crate::library::{Isolation, Layout, LoadedModule, Verified};
use serde_json::{json, Value};
use std::ffi::OsString;
use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The hidden subcommand of `seahelm` that prints one file's catalogue.
pub const SUBCOMMAND: &str = "__plugin-catalogue";

/// Starts the line that carries the catalogue (or the load error).
pub const MARKER: &str = "seahelm-plugin-catalogue ";

/// How long a child may take to describe one file.
pub const TIMEOUT: Duration = Duration::from_secs(20);

/// One plugin as the child read it from the file's root module.
#[derive(Debug, Clone, PartialEq)]
pub struct DescribedPlugin {
    pub id: String,
    pub role: String,
    pub version: String,
    pub description: String,
    pub params_schema: String,
}

/// A file's catalogue as the child read it.
#[derive(Debug, Clone, PartialEq)]
pub struct Described {
    pub api_version: (u32, u32, u32),
    /// The file's build information line (`None` for API 1.0 files).
    pub build_info: Option<String>,
    pub plugins: Vec<DescribedPlugin>,
    /// The file's link plugins (API 1.2 and later), with role `link`.
    pub links: Vec<DescribedPlugin>,
}

/// Entry point of the hidden subcommand; `args` are the words after it. Never returns.
pub fn main(args: &[OsString]) -> ! {
    let usage = || -> ! {
        eprintln!("{SUBCOMMAND} is started by the executive only: FILE SHA256 CODE_FD SCRATCH");
        std::process::exit(2)
    };
    if args.len() != 4 {
        usage();
    }
    let (Some(sha256), Some(fd)) = (
        args[1].to_str(),
        args[2].to_str().and_then(|t| t.parse::<i32>().ok()),
    ) else {
        usage()
    };
    let (file, scratch) = (PathBuf::from(&args[0]), PathBuf::from(&args[3]));
    let line = match describe_here(&file, sha256, fd, &scratch) {
        Ok(v) => v,
        Err(message) => json!({ "error": message }),
    };
    println!("{MARKER}{line}");
    std::process::exit(0)
}

fn describe_here(file: &Path, sha256: &str, fd: i32, scratch: &Path) -> Result<Value, String> {
    let verified = Verified::inherited(file, sha256, fd)?;
    let _ = super::sandbox::enter(scratch, super::sandbox::Layers::All);
    // Only read here, never flown: a `panic = "abort"` build is described like any other,
    // and refused by the executive where a slot would run it in-process.
    let module = LoadedModule::load_verified(verified, Layout::ByVersion, Isolation::Process)
        .map_err(|e| e.to_string())?;
    let infos = module
        .catalogue()
        .map_err(|e| format!("its catalogue call failed: {e}"))?;
    let (a, b, c) = module.api_version();
    let plugins: Vec<Value> = infos
        .iter()
        .map(|i| {
            json!({
                "id": i.id.as_str(),
                "role": i.role.as_str(),
                "version": i.version.as_str(),
                "description": i.description.as_str(),
                "params_schema": i.params_schema.as_str(),
            })
        })
        .collect();
    let links: Vec<Value> = module
        .links()
        .map_err(|e| format!("its link catalogue call failed: {e}"))?
        .iter()
        .map(|i| {
            json!({
                "id": i.id.as_str(),
                "role": "link",
                "version": i.version.as_str(),
                "description": i.description.as_str(),
                "params_schema": i.params_schema.as_str(),
            })
        })
        .collect();
    Ok(json!({
        "api_version": [a, b, c],
        "build_info": module.build_info(),
        "plugins": plugins,
        "links": links,
    }))
}

/// Reads the catalogue of the verified file `v` in a child started from `program` (the
/// `seahelm` executable), which maps the executive's sealed copy. `Err` is the child's
/// message for a file it could not load, or why the child failed.
pub fn describe(program: &Path, v: &Verified) -> Result<Described, String> {
    let code = v.code();
    let code_fd = code.fd;
    let scratch = tempfile::Builder::new()
        .prefix("seahelm-plugin-")
        .tempdir()
        .map_err(|e| format!("cannot make a scratch folder: {e}"))?;
    let mut cmd = Command::new(program);
    cmd.arg(SUBCOMMAND)
        .arg(code.file)
        .arg(code.sha256)
        .arg(code_fd.to_string())
        .arg(scratch.path())
        .current_dir(scratch.path())
        .env_remove("RUST_LOG")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit());
    // SAFETY: prctl is async-signal-safe; the child dies with the executive.
    unsafe {
        cmd.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            super::proxy::clear_cloexec(code_fd)
        });
    }
    let mut child = cmd
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", program.display()))?;
    let mut stdout = child.stdout.take().expect("stdout is piped");
    // Read on a thread, so that a plugin printing more than a pipe holds cannot stall it.
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stdout.read_to_string(&mut text);
        text
    });
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Ok(s),
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                break Err(format!(
                    "reading its catalogue took longer than {} s",
                    TIMEOUT.as_secs()
                ));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(2)),
            Err(e) => break Err(e.to_string()),
        }
    };
    let text = reader.join().unwrap_or_default();
    let status = status?;
    let line = text
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix(MARKER))
        .ok_or_else(|| {
            use std::os::unix::process::ExitStatusExt;
            match status.signal() {
                Some(sig) => format!(
                    "reading its catalogue, the child was killed by {} (signal {sig})",
                    super::signal_name(sig)
                ),
                None => format!("reading its catalogue, the child ended with {status}"),
            }
        })?;
    parse(line)
}

/// The child's line, without its marker.
fn parse(line: &str) -> Result<Described, String> {
    let v: Value =
        serde_json::from_str(line).map_err(|e| format!("unreadable catalogue line: {e}"))?;
    if let Some(m) = v.get("error").and_then(Value::as_str) {
        return Err(m.to_string());
    }
    let n = |i: usize| {
        v["api_version"][i]
            .as_u64()
            .and_then(|x| u32::try_from(x).ok())
            .ok_or_else(|| "catalogue line without an API version".to_string())
    };
    let text = |p: &Value, k: &str| -> Result<String, String> {
        p[k].as_str()
            .map(str::to_string)
            .ok_or_else(|| format!("catalogue entry without `{k}`"))
    };
    let entries = |list: &[Value]| {
        list.iter()
            .map(|p| {
                Ok(DescribedPlugin {
                    id: text(p, "id")?,
                    role: text(p, "role")?,
                    version: text(p, "version")?,
                    description: text(p, "description")?,
                    params_schema: text(p, "params_schema")?,
                })
            })
            .collect::<Result<Vec<_>, String>>()
    };
    let plugins = entries(
        v["plugins"]
            .as_array()
            .ok_or_else(|| "catalogue line without plugins".to_string())?,
    )?;
    // A line without links is a file without link plugins.
    let links = entries(v["links"].as_array().map_or(&[][..], Vec::as_slice))?;
    Ok(Described {
        api_version: (n(0)?, n(1)?, n(2)?),
        build_info: v["build_info"].as_str().map(str::to_string),
        plugins,
        links,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_catalogue_line_parses_and_an_error_line_is_the_childs_message() {
        let d = parse(
            r#"{"api_version":[1,3,0],"plugins":[{"id":"a.b","role":"regulator.velocity","version":"0.1.0","description":"d","params_schema":"{}"}]}"#,
        )
        .unwrap();
        assert_eq!(d.api_version, (1, 3, 0));
        assert_eq!(d.plugins.len(), 1);
        assert_eq!(d.plugins[0].id, "a.b");
        assert_eq!(
            parse(r#"{"error":"`x.so`: built against plugin API 2.0.0"}"#).unwrap_err(),
            "`x.so`: built against plugin API 2.0.0"
        );
        assert!(parse(r#"{"plugins":[]}"#).is_err());
    }
}
