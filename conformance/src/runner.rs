//! The parent side of the suite: finds the `seahelm` executable and the allocation probe,
//! runs one child per plugin (and one to read the catalogue), kills a child that hangs,
//! restarts after a crash to run the remaining checks, and assembles the [`Report`].

use super::describe::self_description_problems;
use super::probe::{PROBE_ENV, PROBE_FILE};
use super::report::{CheckResult, Outcome, PluginReport, Report};
use super::signals;
use super::{Options, CHECKS};
use seahelm_plugin_api::PluginRole;
use serde_json::Value;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Environment variable naming the `seahelm` executable the children run.
pub const SEAHELM_BIN_ENV: &str = "SEAHELM_BIN";
/// At most this many crashed children per plugin before the remaining checks are given up.
const MAX_RESTARTS: usize = 3;

/// The `seahelm` executable that runs the children: `opts.seahelm`, else `$SEAHELM_BIN`,
/// else the running executable if it is `seahelm`, else a `seahelm` beside the running
/// executable or one folder up (a `cargo test` binary sits in `target/<profile>/deps`), else
/// the first `seahelm` on `PATH`.
pub fn locate_seahelm(opts: &Options) -> Result<PathBuf, String> {
    if let Some(p) = &opts.seahelm {
        return Ok(p.clone());
    }
    if let Some(p) = std::env::var_os(SEAHELM_BIN_ENV) {
        return Ok(PathBuf::from(p));
    }
    let exe =
        std::env::current_exe().map_err(|e| format!("cannot find the running executable: {e}"))?;
    if exe.file_name().and_then(|n| n.to_str()) == Some("seahelm") {
        return Ok(exe);
    }
    let near = exe
        .parent()
        .into_iter()
        .chain(exe.parent().and_then(Path::parent));
    let on_path = std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .unwrap_or_default();
    for dir in near.map(Path::to_path_buf).chain(on_path) {
        let c = dir.join("seahelm");
        if c.is_file() {
            return Ok(c);
        }
    }
    Err(format!(
        "cannot find the `seahelm` executable that runs each plugin in a child process; set \
         {SEAHELM_BIN_ENV} or put `seahelm` on PATH"
    ))
}

/// The allocation probe: `$SEAHELM_ALLOC_PROBE`, else beside `seahelm`, else in
/// `../lib/seahelm/` beside it.
fn locate_probe(seahelm: &Path) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(PROBE_ENV) {
        return Some(PathBuf::from(p));
    }
    let dir = seahelm.parent()?;
    [
        dir.join(PROBE_FILE),
        dir.join("../lib/seahelm").join(PROBE_FILE),
    ]
    .into_iter()
    .find(|p| p.is_file())
}

#[derive(Debug, Clone, PartialEq)]
enum Exit {
    Code(i32),
    Signal(i32),
    TimedOut,
}

struct ChildRun {
    lines: Vec<Value>,
    exit: Exit,
    stderr: String,
}

impl ChildRun {
    fn done(&self) -> bool {
        self.lines.iter().any(|l| l["type"] == "done")
    }

    /// What went wrong with the process itself, if anything, with the signal named.
    fn abnormal(&self, timeout: Duration) -> Option<String> {
        let marker = self
            .stderr
            .lines()
            .find_map(|l| l.strip_prefix(signals::MARKER))
            .map(str::to_string);
        match (&self.exit, marker) {
            (Exit::Code(0), _) if self.done() => None,
            (Exit::TimedOut, Some(sig)) => Some(format!("{sig}, then hung reporting it")),
            (Exit::TimedOut, None) => Some(format!(
                "timed out after {:.0} s and was killed",
                timeout.as_secs_f64()
            )),
            (Exit::Signal(s), Some(sig)) if signals::name(*s) == sig => {
                Some(format!("killed by {sig}"))
            }
            (Exit::Signal(s), Some(sig)) => Some(format!("{sig} (then {})", signals::name(*s))),
            (Exit::Signal(s), None) => Some(format!("killed by {}", signals::name(*s))),
            (Exit::Code(c), _) => Some(format!("exited with status {c} before finishing")),
        }
    }

    fn stderr_tail(&self) -> Option<String> {
        let lines: Vec<&str> = self.stderr.lines().collect();
        if lines.is_empty() {
            return None;
        }
        // From the crash report on, when there is one; otherwise the end of the output.
        let kept = match lines.iter().position(|l| l.starts_with(signals::MARKER)) {
            Some(i) => &lines[i..lines.len().min(i + 80)],
            None => &lines[lines.len().saturating_sub(80)..],
        };
        Some(kept.join("\n"))
    }
}

fn run_child(
    exe: &Path,
    probe: Option<&Path>,
    args: &[String],
    timeout: Duration,
) -> std::io::Result<ChildRun> {
    let mut cmd = Command::new(exe);
    cmd.arg("__conformance-child")
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .env_remove("RUST_LOG")
        .env("RUST_BACKTRACE", "1");
    if let Some(p) = probe {
        let mut preload = p.as_os_str().to_os_string();
        if let Some(old) = std::env::var_os("LD_PRELOAD").filter(|o| !o.is_empty()) {
            preload.push(":");
            preload.push(old);
        }
        cmd.env("LD_PRELOAD", preload);
    }
    let mut child = cmd.spawn()?;
    let stdout = child.stdout.take();
    let stderr = child.stderr.take();
    let out_thread = std::thread::spawn(move || {
        let mut lines = Vec::new();
        if let Some(s) = stdout {
            for line in BufReader::new(s).lines().map_while(Result::ok) {
                if let Ok(v) = serde_json::from_str::<Value>(&line) {
                    if v.get("type").is_some() {
                        lines.push(v);
                    }
                }
            }
        }
        lines
    });
    let err_thread = std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(mut s) = stderr {
            let mut buf = Vec::new();
            let _ = s.read_to_end(&mut buf);
            text = String::from_utf8_lossy(&buf).into_owned();
        }
        text
    });
    let deadline = Instant::now() + timeout;
    let exit = loop {
        if let Some(status) = child.try_wait()? {
            use std::os::unix::process::ExitStatusExt;
            break match (status.code(), status.signal()) {
                (Some(c), _) => Exit::Code(c),
                (None, Some(s)) => Exit::Signal(s),
                (None, None) => Exit::Code(-1),
            };
        }
        if Instant::now() >= deadline {
            let _ = child.kill();
            let _ = child.wait();
            break Exit::TimedOut;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let lines = out_thread.join().unwrap_or_default();
    let stderr = err_thread.join().unwrap_or_default();
    Ok(ChildRun {
        lines,
        exit,
        stderr,
    })
}

fn random_seed() -> u64 {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0);
    let mut r = seahelm_common::rng::Rng::new(t, u64::from(std::process::id()));
    r.next_u64() % 1_000_000_000
}

/// Runs the suite on every plugin of `path` (or on `opts.plugin`). Never panics and never
/// ends because a plugin crashed: everything that happened is in the [`Report`].
pub fn run_suite(path: &Path, opts: &Options) -> Report {
    let seed = opts.seed.unwrap_or_else(random_seed);
    let strictness = opts.strictness.clamp(1, 10);
    let mut report = Report {
        file: path.to_path_buf(),
        seed,
        strictness,
        api_version: None,
        input_error: None,
        file_checks: Vec::new(),
        plugins: Vec::new(),
    };
    if !path.is_file() {
        report.input_error = Some(format!("`{}`: no such file", path.display()));
        return report;
    }
    let exe = match locate_seahelm(opts) {
        Ok(e) => e,
        Err(e) => {
            report.input_error = Some(e);
            return report;
        }
    };
    let probe = locate_probe(&exe);
    // A path, never a name for the loader's library search: a bare `libfoo.so` is the file
    // in the current folder (checked above), passed to the child as an absolute path.
    let file = std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string();
    let list = match run_child(
        &exe,
        probe.as_deref(),
        &[file.clone(), "--list".into()],
        opts.timeout,
    ) {
        Ok(r) => r,
        Err(e) => {
            report.input_error = Some(format!("cannot run `{}`: {e}", exe.display()));
            return report;
        }
    };
    if let Some(why) = list.abnormal(opts.timeout) {
        let mut c = CheckResult::fail("abi", format!("loading the file {why}"));
        c.details = list.stderr_tail();
        report.file_checks.push(c);
        return report;
    }
    let Some(first) = list.lines.first() else {
        report.input_error = Some("the conformance child reported nothing".into());
        return report;
    };
    if first["type"] == "load_error" {
        let message = first["message"]
            .as_str()
            .unwrap_or("unknown error")
            .to_string();
        if first["abi"].as_bool() == Some(true) {
            report.file_checks.push(CheckResult::fail("abi", message));
        } else {
            report.input_error = Some(message);
        }
        return report;
    }
    let api = first["api_version"].as_str().unwrap_or("?").to_string();
    report.api_version = Some(api.clone());
    report.file_checks.push(CheckResult::pass(
        "abi",
        format!("loaded; built against plugin API {api}, root module layout checked against that version"),
    ));
    let plugins: Vec<Value> = first["plugins"].as_array().cloned().unwrap_or_default();
    let links: Vec<Value> = first["links"].as_array().cloned().unwrap_or_default();
    let every: Vec<Value> = plugins.iter().chain(&links).cloned().collect();
    report
        .file_checks
        .push(unique_ids(&every, &first["installed"]));
    let wanted = |p: &&Value| opts.plugin.as_deref().is_none_or(|id| p["id"] == id);
    let chosen: Vec<&Value> = plugins.iter().filter(wanted).collect();
    let chosen_links: Vec<&Value> = links.iter().filter(wanted).collect();
    if chosen.is_empty() && chosen_links.is_empty() {
        let ids: Vec<&str> = every.iter().filter_map(|p| p["id"].as_str()).collect();
        report.input_error = Some(match &opts.plugin {
            Some(id) => format!(
                "`{}` exports no plugin `{id}`; it exports: {}",
                path.display(),
                ids.join(", ")
            ),
            None => format!("`{}` exports no plugins", path.display()),
        });
        return report;
    }
    for l in chosen_links {
        report.plugins.push(check_link(l));
    }
    for p in chosen {
        report.plugins.push(check_plugin(
            p,
            &file,
            &exe,
            probe.as_deref(),
            seed,
            strictness,
            opts.timeout,
        ));
    }
    report
}

/// `unique_ids`: the executive refuses a file that exports an id twice, and two files that
/// export the same id; a plugin that takes a standard plugin's id could never fly beside it.
fn unique_ids(plugins: &[Value], installed: &Value) -> CheckResult {
    const C: &str = "unique_ids";
    let ids: Vec<&str> = plugins.iter().filter_map(|p| p["id"].as_str()).collect();
    let mut problems = Vec::new();
    for (i, id) in ids.iter().enumerate() {
        let n = ids.iter().filter(|o| *o == id).count();
        if n > 1 && !ids[..i].contains(id) {
            problems.push(format!(
                "`{id}` is exported {n} times by this file (the executive refuses the file)"
            ));
        }
    }
    let mut seen: Vec<&str> = Vec::new();
    for p in installed.as_array().into_iter().flatten() {
        let (Some(id), Some(f)) = (p["id"].as_str(), p["file"].as_str()) else {
            continue;
        };
        if ids.contains(&id) && !seen.contains(&id) {
            seen.push(id);
            problems.push(format!(
                "`{id}` clashes with the installed plugin of the same id in `{f}` (the executive \
                 refuses two files exporting one id; choose an id in your own namespace, \
                 `vendor.kind.name`)"
            ));
        }
    }
    if !problems.is_empty() {
        return CheckResult::fail(C, problems.join("; "));
    }
    match installed["error"].as_str() {
        Some(e) => CheckResult::pass(
            C,
            format!(
                "{} ids, none exported twice; the installed catalogue could not be read ({e}), so clashes with it were not checked",
                ids.len()
            ),
        ),
        None => CheckResult::pass(
            C,
            format!(
                "{} ids, none exported twice, none clashing with the {} plugins installed beside the executable",
                ids.len(),
                installed.as_array().map_or(0, Vec::len)
            ),
        ),
    }
}

/// A link plugin's checks ([`crate::LINK_CHECKS`]): its self-description, as for every kind.
fn check_link(p: &Value) -> PluginReport {
    let text = |k: &str| p[k].as_str().unwrap_or("").to_string();
    let mut out = PluginReport {
        id: text("id"),
        kind: "link".into(),
        role: "link".into(),
        version: text("version"),
        checks: Vec::new(),
    };
    out.checks.push(self_description(
        &out.id,
        &out.version,
        &text("params_schema"),
    ));
    out
}

/// The `self_description` check of one plugin or link.
fn self_description(id: &str, version: &str, schema: &str) -> CheckResult {
    let problems = self_description_problems(id, version, schema);
    if problems.is_empty() {
        CheckResult::pass("self_description", "id, semantic version and draft-07 parameter schema valid; the defaults satisfy the schema")
    } else {
        CheckResult::fail("self_description", problems.join("; "))
    }
}

fn check_plugin(
    p: &Value,
    file: &str,
    exe: &Path,
    probe: Option<&Path>,
    seed: u64,
    strictness: u8,
    timeout: Duration,
) -> PluginReport {
    let text = |k: &str| p[k].as_str().unwrap_or("").to_string();
    let (id, role_name) = (text("id"), text("role"));
    let mut out = PluginReport {
        id: id.clone(),
        kind: text("kind"),
        role: role_name.clone(),
        version: text("version"),
        checks: Vec::new(),
    };
    let Some(role) = PluginRole::from_name(&role_name) else {
        out.checks.push(CheckResult::fail(
            "self_description",
            format!("unknown role `{role_name}`"),
        ));
        return out;
    };
    out.checks
        .push(self_description(&id, &out.version, &text("params_schema")));

    // Which child checks run, and which are skipped for strictness.
    let mut pending: Vec<&'static str> = Vec::new();
    for c in CHECKS
        .iter()
        .filter(|c| !c.parent_side() && c.applies_to(role))
    {
        if strictness >= c.min_strictness {
            pending.push(c.name);
        }
    }
    let mut results: Vec<CheckResult> = Vec::new();
    let mut panics: Vec<String> = Vec::new();
    let mut crashes: Vec<(String, Option<String>)> = Vec::new();
    let mut restarts = 0;
    while !pending.is_empty() {
        let args = vec![
            file.to_string(),
            "--plugin".into(),
            id.clone(),
            "--seed".into(),
            seed.to_string(),
            "--strictness".into(),
            strictness.to_string(),
            "--checks".into(),
            pending.join(","),
        ];
        let run = match run_child(exe, probe, &args, timeout) {
            Ok(r) => r,
            Err(e) => {
                crashes.push((format!("could not be started: {e}"), None));
                break;
            }
        };
        let mut started: Option<String> = None;
        for l in &run.lines {
            match l["type"].as_str() {
                Some("start") => started = l["check"].as_str().map(str::to_string),
                Some("result") => {
                    if let Ok(r) = serde_json::from_value::<CheckResult>(l.clone()) {
                        pending.retain(|n| *n != r.check);
                        results.push(r);
                    }
                    started = None;
                }
                Some("panic") => panics.push(format!(
                    "in {}: {}",
                    l["check"].as_str().unwrap_or("?"),
                    l["message"].as_str().unwrap_or("")
                )),
                Some("load_error") => {
                    crashes.push((format!("could not load the plugin: {}", l["message"]), None));
                }
                _ => {}
            }
        }
        let Some(why) = run.abnormal(timeout) else {
            // Finished: anything not reported was not understood by the child.
            for n in pending.drain(..) {
                results.push(CheckResult::fail(
                    n,
                    "the child finished without reporting this check",
                ));
            }
            break;
        };
        let details = run.stderr_tail();
        match started {
            Some(name) => {
                pending.retain(|n| *n != name);
                let mut r = CheckResult::fail(
                    &name,
                    format!("the child process was {why} during this check"),
                );
                r.details = details.clone();
                results.push(r);
                crashes.push((format!("{why} in check `{name}`"), details));
            }
            None => crashes.push((format!("{why} between checks"), details)),
        }
        restarts += 1;
        if run.exit == Exit::TimedOut || restarts >= MAX_RESTARTS {
            for n in pending.drain(..) {
                results.push(CheckResult::skip(n, format!("not run: the child process was {why}, and the suite gives up after a hang or {MAX_RESTARTS} crashes")));
            }
        }
    }
    // Assemble in the order of CHECKS.
    for c in CHECKS
        .iter()
        .filter(|c| c.applies_to(role) && c.name != "self_description")
    {
        let r = match c.name {
            "no_panic" => {
                if panics.is_empty() {
                    CheckResult::pass("no_panic", "no call panicked")
                } else {
                    CheckResult::fail(
                        "no_panic",
                        format!(
                            "{} panic(s) caught by the export layer; first {}",
                            panics.len(),
                            panics[0]
                        ),
                    )
                }
            }
            "no_crash" => match crashes.first() {
                None => CheckResult::pass(
                    "no_crash",
                    "the child process ended normally after every check",
                ),
                Some((why, details)) => CheckResult {
                    check: "no_crash".into(),
                    outcome: Outcome::Fail,
                    reason: format!(
                        "the plugin's child process was {why}{}",
                        if crashes.len() > 1 {
                            format!(" (and {} more)", crashes.len() - 1)
                        } else {
                            String::new()
                        }
                    ),
                    details: details.clone(),
                },
            },
            name => match results.iter().position(|r| r.check == name) {
                Some(i) => results.swap_remove(i),
                None => {
                    CheckResult::skip(name, format!("runs at strictness ≥ {}", c.min_strictness))
                }
            },
        };
        out.checks.push(r);
    }
    out
}
