//! `cargo run --release -p seahelm-gnc-compare -- [--check]`: flies every scenario × variant
//! of docs/gnc-compare.yaml and rewrites the generated tables of docs/GNC.md.
//!
//! Exit status: 0 written (or, with `--check`, up to date); 1 `--check` found the doc out of
//! date; 2 bad configuration, missing plugins or a row that cannot be flown.

use seahelm::host::{Registry, SearchPath};
use seahelm_gnc_compare::{config, config::Loaded, doc, fly, saturation};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

const USAGE: &str = "usage: gnc-compare [--config FILE] [--doc FILE] [--check] [--no-build] \
                     [--plugin-path DIR]...";

struct Args {
    config: PathBuf,
    doc: PathBuf,
    check: bool,
    build: bool,
    plugin_path: Vec<PathBuf>,
}

fn root() -> PathBuf {
    // tools/gnc-compare → the workspace root (as written when it cannot be resolved).
    let r = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    r.canonicalize().unwrap_or(r)
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        config: root().join("docs/gnc-compare.yaml"),
        doc: root().join("docs/GNC.md"),
        check: false,
        build: true,
        plugin_path: Vec::new(),
    };
    let mut it = std::env::args_os().skip(1);
    while let Some(arg) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .map(PathBuf::from)
                .ok_or_else(|| format!("{name} needs a value\n{USAGE}"))
        };
        match arg.to_str() {
            Some("--config") => a.config = value("--config")?,
            Some("--doc") => a.doc = value("--doc")?,
            Some("--plugin-path") => a.plugin_path.push(value("--plugin-path")?),
            Some("--check") => a.check = true,
            Some("--no-build") => a.build = false,
            Some("-h" | "--help") => return Err(USAGE.to_string()),
            _ => return Err(format!("unknown argument {arg:?}\n{USAGE}")),
        }
    }
    Ok(a)
}

/// Builds the plugin `.so` files this binary loads (beside it, in the same profile), so
/// that one `cargo run` regenerates everything.
fn build_plugins() -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.arg("build")
        .arg("--quiet")
        .arg("--workspace")
        .arg("--lib")
        .arg("--manifest-path")
        .arg(root().join("Cargo.toml"));
    if !cfg!(debug_assertions) {
        cmd.arg("--release");
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run cargo to build the plugins: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("building the plugins failed ({status})"))
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("gnc-compare: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<ExitCode, String> {
    let started = Instant::now();
    let a = args()?;
    let cfg = Loaded::load(&a.config).map_err(|e| e.to_string())?;
    let doc_text = seahelm::input::read_text(&a.doc, config::DOC)
        .map_err(|e| format!("{}: cannot read: {e}", a.doc.display()))?;
    let loc = |e: String| format!("{}: {e}", a.doc.display());
    doc::section(&doc_text, doc::FLIGHTS).map_err(loc)?;
    doc::section(&doc_text, doc::ALLOCATION).map_err(loc)?;
    // Every row loads (patches apply, files parse) before anything is built or flown.
    let mut loaded = Vec::new();
    for (s, v) in cfg.rows() {
        let (m, veh) = fly::load(&cfg, s, v).map_err(|e| e.0)?;
        loaded.push((s.name.clone(), v.name.clone(), m, veh));
    }
    if a.build {
        build_plugins()?;
    }
    let registry =
        Registry::load(&SearchPath::standard(&a.plugin_path)).map_err(|e| e.to_string())?;
    let mut rows = Vec::new();
    for (s, v, m, veh) in &loaded {
        let t0 = Instant::now();
        let f = fly::fly(m, veh, &registry, cfg.config.seed).map_err(|e| e.0)?;
        eprintln!(
            "{s} × {v}: {} after {:.0} s simulated ({:.1} s)",
            f.outcome,
            f.sim_time_s,
            t0.elapsed().as_secs_f64()
        );
        rows.push((s.clone(), v.clone(), f));
    }
    let sat = match &cfg.config.allocation_saturation {
        Some(c) => saturation::run(c, &registry).map_err(|e| e.0)?,
        None => Vec::new(),
    };
    let new_doc = doc::splice(&doc_text, doc::FLIGHTS, &doc::render_flights(&cfg, &rows))
        .and_then(|d| doc::splice(&d, doc::ALLOCATION, &doc::render_allocation(&cfg, &sat)))
        .map_err(loc)?;
    let wall = started.elapsed().as_secs_f64();
    if a.check {
        if new_doc == doc_text {
            eprintln!("{} is up to date ({wall:.1} s)", a.doc.display());
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{} is out of date: run `cargo run --release -p seahelm-gnc-compare` ({wall:.1} s)",
            a.doc.display()
        );
        return Ok(ExitCode::from(1));
    }
    std::fs::write(&a.doc, new_doc)
        .map_err(|e| format!("{}: cannot write: {e}", a.doc.display()))?;
    eprintln!("wrote {} ({wall:.1} s)", a.doc.display());
    Ok(ExitCode::SUCCESS)
}
