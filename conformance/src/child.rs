//! The conformance child: `seahelm __conformance-child FILE ...`, started by the suite
//! ([`super::runner`]) once per plugin, so that a plugin that crashes or hangs takes only
//! this process down. It writes one JSON object per line on stdout:
//!
//! - `{"type":"loaded", "api_version", "build_info", "plugins":[...]}` or
//!   `{"type":"load_error", "abi": bool, "message"}` (with `--list`; the `loaded` line lists
//!   the file's `plugins` and its `links`);
//! - `{"type":"start","check"}` before each check, so the parent knows which check a crash
//!   interrupted; `{"type":"result", "check", "outcome", "reason"}` after it;
//! - `{"type":"panic","check","message"}` for each panic the plugin's export layer caught;
//! - `{"type":"done"}` at the end.
//!
//! On SIGSEGV, SIGBUS, SIGILL, SIGFPE and SIGABRT a handler writes
//! `seahelm-conformance-child: fatal signal NAME` and a backtrace to stderr, then re-raises
//! the signal so the parent sees the real cause.

use super::report::CheckResult;
use super::{Run, CHECKS};
use seahelm_host::{LoadedModule, PluginLoadError};
use seahelm_plugin_api::PluginRole;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Mutex;

/// Arguments of the hidden `__conformance-child` subcommand.
#[derive(Debug, clap::Args)]
pub struct ChildArgs {
    /// The plugin file.
    pub file: PathBuf,
    /// Print the file's catalogue and exit.
    #[arg(long)]
    pub list: bool,
    /// The plugin id to check.
    #[arg(long)]
    pub plugin: Option<String>,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long, default_value_t = 5)]
    pub strictness: u8,
    /// Checks to run, in order, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub checks: Vec<String>,
}

/// What a check needs to know about the plugin under test.
pub struct Ctx<'a> {
    pub module: &'a LoadedModule,
    pub id: &'a str,
    pub role: PluginRole,
    pub schema: &'a str,
    pub seed: u64,
    pub strictness: u8,
    /// Sweep size: 50 × strictness calls.
    pub sweep: usize,
}

static PANICS: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Notes a panic the plugin's export layer caught (error path only: allocates).
pub fn record_panic(message: &str) {
    if let Ok(mut p) = PANICS.lock() {
        p.push(message.to_string());
    }
}

fn emit(v: Value) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{v}");
    let _ = out.flush();
}

/// Runs the child. The results are on stdout; the process exits 0 when it gets to the end.
pub fn run(args: &ChildArgs) {
    super::signals::install();
    // A plugin file is a path: a bare `libfoo.so` is the one in the current folder, never a
    // library of the loader's search path.
    let file = if args.file.is_absolute() || args.file.starts_with(".") {
        args.file.clone()
    } else {
        std::path::Path::new(".").join(&args.file)
    };
    let module = match LoadedModule::load(&file) {
        Ok(m) => m,
        Err(e) => {
            let abi = matches!(
                e,
                PluginLoadError::MajorMismatch { .. } | PluginLoadError::AbiIncompatible { .. }
            );
            emit(json!({"type": "load_error", "abi": abi, "message": e.to_string()}));
            emit(json!({"type": "done"}));
            return;
        }
    };
    let catalogue = match module.catalogue() {
        Ok(c) => c,
        Err(e) => {
            emit(
                json!({"type": "load_error", "abi": true, "message": format!("its catalogue call failed: {e}")}),
            );
            emit(json!({"type": "done"}));
            return;
        }
    };
    let (a, b, c) = module.api_version();
    if args.list {
        let plugins: Vec<Value> = catalogue
            .iter()
            .map(|i| {
                json!({
                    "id": i.id.as_str(),
                    "kind": i.role.kind().as_str(),
                    "role": i.role.as_str(),
                    "version": i.version.as_str(),
                    "description": i.description.as_str(),
                    "params_schema": i.params_schema.as_str(),
                })
            })
            .collect();
        let links: Vec<Value> = match module.links() {
            Ok(l) => l
                .iter()
                .map(|i| {
                    json!({
                        "id": i.id.as_str(),
                        "kind": "link",
                        "role": "link",
                        "version": i.version.as_str(),
                        "description": i.description.as_str(),
                        "params_schema": i.params_schema.as_str(),
                    })
                })
                .collect(),
            Err(e) => {
                emit(
                    json!({"type": "load_error", "abi": true, "message": format!("its link catalogue call failed: {e}")}),
                );
                emit(json!({"type": "done"}));
                return;
            }
        };
        let installed = match installed_plugins(&file) {
            Ok(list) => json!(list
                .iter()
                .map(|(id, file)| json!({"id": id, "file": file.display().to_string()}))
                .collect::<Vec<_>>()),
            Err(e) => json!({"error": e}),
        };
        emit(json!({
            "type": "loaded",
            "api_version": format!("{a}.{b}.{c}"),
            "build_info": module.build_info(),
            "plugins": plugins,
            "links": links,
            "installed": installed,
        }));
        emit(json!({"type": "done"}));
        return;
    }
    let Some(info) = catalogue
        .iter()
        .find(|i| Some(i.id.as_str()) == args.plugin.as_deref())
    else {
        emit(
            json!({"type": "load_error", "abi": false, "message": format!("no plugin {:?} in this file", args.plugin)}),
        );
        emit(json!({"type": "done"}));
        return;
    };
    let strictness = args.strictness.clamp(1, 10);
    let ctx = Ctx {
        module: &module,
        id: info.id.as_str(),
        role: info.role,
        schema: info.params_schema.as_str(),
        seed: args.seed,
        strictness,
        sweep: 50 * usize::from(strictness),
    };
    use std::sync::atomic::Ordering;
    for name in &args.checks {
        emit(json!({"type": "start", "check": name}));
        let result = if super::checks::common::GROSS_OVERRUN_FOUND.load(Ordering::Relaxed) {
            CheckResult::skip(
                name,
                format!(
                    "not run: `time_budget` found the tick-path call more than {}× over its \
                     budget, so this check's sweep would take minutes",
                    super::checks::common::GROSS_OVERRUN
                ),
            )
        } else {
            run_check(name, &ctx)
        };
        let drained: Vec<String> = PANICS
            .lock()
            .map(|mut p| std::mem::take(&mut *p))
            .unwrap_or_default();
        for m in drained {
            emit(json!({"type": "panic", "check": name, "message": m}));
        }
        let mut v = serde_json::to_value(&result).unwrap_or(Value::Null);
        if let Value::Object(o) = &mut v {
            o.insert("type".into(), "result".into());
        }
        emit(v);
    }
    emit(json!({"type": "done"}));
}

/// The plugins installed beside this executable (its folder and `../lib/seahelm/plugins`,
/// the standard catalogue's places), as `(id, file)`, without the file under test itself.
fn installed_plugins(under_test: &std::path::Path) -> Result<Vec<(String, PathBuf)>, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let search = seahelm_host::SearchPath::from_parts(&[], None, Some(&exe));
    let registry = seahelm_host::Registry::load(&search).map_err(|e| e.to_string())?;
    let me = std::fs::canonicalize(under_test).ok();
    Ok(registry
        .catalogue()
        .into_iter()
        .map(|d| (&d.id, &d.file))
        .chain(registry.links().into_iter().map(|l| (&l.id, &l.file)))
        .filter(|(_, f)| std::fs::canonicalize(f).ok() != me)
        .map(|(id, f)| (id.clone(), f.clone()))
        .collect())
}

/// Runs the check `name` by the function [`CHECKS`] lists it with.
fn run_check(name: &str, ctx: &Ctx) -> CheckResult {
    let kind = ctx.role.kind();
    let Some(spec) = CHECKS.iter().find(|c| c.name == name) else {
        return CheckResult::skip(name, "no such check".to_string());
    };
    if !spec.applies_to(ctx.role) {
        return CheckResult::skip(name, format!("not a check for a {} plugin", kind.as_str()));
    }
    match spec.run {
        Run::Parent => CheckResult::skip(name, "run by the parent, not in a child".to_string()),
        Run::EveryKind(f) => f.get(kind)(ctx),
        Run::Own(f) => f(ctx),
    }
}
