//! `seahelm check MISSION...`: everything that can be checked before launch, by the same
//! function `seahelm run` calls before it flies ([`crate::run::preflight`]). Each file is
//! parsed and expanded (schema, units, ranges, subtrees), then checked against the vehicle
//! model and the plugins: depths within the vehicle's rating, waypoints inside the geofence,
//! guidance modes that exist, serve their plane and that the vehicle's effectors can serve
//! (strafe needs sway authority), an abort branch that reaches the surface, every plugin
//! constructed with its parameters, and the simulation section (origin, seabed, faults).
//! Every file is checked, whatever the ones before it gave. Every error is printed as
//! `file:line:column: error: …` on stderr (or, with `--json`, one JSON document on stdout);
//! any error in any file gives exit status 2.

use super::{Cli, Status};
use crate::mission::MissionError;
use crate::run::{check, load, plugins, Ready};
use crate::vehicle::Vehicle;
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The mission files, each checked on its own (with the same `--vehicle` if given).
    #[arg(required = true, value_name = "MISSION")]
    pub missions: Vec<PathBuf>,
    /// Vehicle file to use instead of the one each mission names.
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Extra folder holding `<name>.yaml` vehicle files, searched first (repeatable).
    #[arg(long = "vehicle-dir", value_name = "DIR")]
    pub vehicle_dirs: Vec<PathBuf>,
    /// Where every plugin runs unless its slot says otherwise, as for `run`.
    #[arg(long, value_enum, value_name = "WHERE")]
    pub isolation: Option<super::Placement>,
    /// Print the verdict as one JSON document on stdout (docs/MISSIONS.md, "Checking in CI")
    /// instead of lines.
    #[arg(long)]
    pub json: bool,
}

/// The verdict on one mission file.
#[derive(Debug)]
pub enum Verdict {
    /// Every check passed.
    Ready {
        ready: Box<Ready>,
        warnings: Vec<String>,
        placed: Vec<crate::run::build::PlacedPlugin>,
    },
    /// The errors, in the order they were found.
    Refused(Vec<MissionError>),
}

/// Every pre-launch check on `mission`, as `seahelm run` would make them before it flies.
pub fn verdict(cli: &Cli, args: &Args, mission: &Path) -> Verdict {
    // The mission and the vehicle first, then the plugins with the vehicle's pins (a file
    // that does not match its pin is refused before any of its code runs); guidance-mode
    // planes come from the plugins' own self-description. A registry error is itself a
    // configuration error, reported like every other.
    let (m, vehicle) = match load(mission, args.vehicle.as_deref(), &args.vehicle_dirs) {
        Ok(loaded) => loaded,
        Err(errors) => return Verdict::Refused(errors),
    };
    let registry = match plugins(
        &cli.plugin_path,
        args.isolation.map(super::Placement::isolation),
        &vehicle,
    ) {
        Ok(r) => r,
        Err(e) => return Verdict::Refused(vec![e]),
    };
    match check(m, vehicle, &registry) {
        Ok(ready) => {
            let warnings = unguarded_slots(&ready.vehicle, &ready.mission.plan);
            let placed =
                crate::run::build::placements(&ready.vehicle, &ready.mission.plan, &registry);
            Verdict::Ready {
                ready: Box::new(ready),
                warnings,
                placed,
            }
        }
        Err(errors) => Verdict::Refused(errors),
    }
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    let verdicts: Vec<(&Path, Verdict)> = args
        .missions
        .iter()
        .map(|m| (m.as_path(), verdict(cli, args, m)))
        .collect();
    if args.json {
        super::print_stdout(&to_json_text(&verdicts));
    } else {
        for (file, v) in &verdicts {
            print_verdict(file, v);
        }
    }
    if verdicts
        .iter()
        .any(|(_, v)| matches!(v, Verdict::Refused(_)))
    {
        Status::BadInput
    } else {
        Status::Success
    }
}

/// The lines of one verdict: the ready line and where each plugin runs on stdout, warnings
/// and errors on stderr.
fn print_verdict(file: &Path, v: &Verdict) {
    match v {
        Verdict::Ready {
            ready,
            warnings,
            placed,
        } => {
            let Ready { mission, vehicle } = ready.as_ref();
            for w in warnings {
                eprintln!("{}: warning: {w}", file.display());
            }
            let vpath = vehicle.path.clone().unwrap_or_default();
            super::print_stdout(&format!(
                "{}: mission {} on {} is ready: {} behaviours, {} health checks, every plugin constructed",
                file.display(),
                mission.spec.name,
                shown(&vpath).display(),
                mission.plan.behaviours().len(),
                mission.plan.health.len()
            ));
            // Where each plugin instance runs, one line each (docs/PLUGIN_API.md, "Isolation").
            for p in placed {
                let fallback = if p.fallback { " (fallback)" } else { "" };
                super::print_stdout(&format!(
                    "  {}: {}{fallback} runs {}",
                    p.role,
                    p.id,
                    placement(p.placement)
                ));
            }
        }
        Verdict::Refused(errors) => print_errors(file, errors),
    }
}

fn placement(p: seahelm_host::Isolation) -> &'static str {
    match p {
        seahelm_host::Isolation::InProcess => "in-process",
        seahelm_host::Isolation::Process => "isolated (host process)",
    }
}

/// The code of the warning for a slot without a fallback or a `plugin` health check.
pub const UNGUARDED_SLOT: &str = "preflight.unguarded_slot";

/// The `--json` document: `{"ok", "files": [{"file", "ok", "mission", "vehicle", "plugins",
/// "diagnostics": [{"file", "line", "column", "severity", "message", "code"}]}]}`; a line or
/// column that is not known is `null`.
pub fn to_json_text(verdicts: &[(&Path, Verdict)]) -> String {
    let files: Vec<serde_json::Value> = verdicts
        .iter()
        .map(|(file, v)| match v {
            Verdict::Ready {
                ready,
                warnings,
                placed,
            } => {
                let diagnostics: Vec<_> = warnings
                    .iter()
                    .map(|w| {
                        json!({
                            "file": file.display().to_string(),
                            "line": null,
                            "column": null,
                            "severity": "warning",
                            "message": w,
                            "code": UNGUARDED_SLOT,
                        })
                    })
                    .collect();
                let plugins: Vec<_> = placed
                    .iter()
                    .map(|p| {
                        json!({
                            "role": p.role,
                            "id": p.id,
                            "fallback": p.fallback,
                            "runs": placement(p.placement),
                        })
                    })
                    .collect();
                let vpath = ready.vehicle.path.clone().unwrap_or_default();
                json!({
                    "file": file.display().to_string(),
                    "ok": true,
                    "mission": ready.mission.spec.name,
                    "vehicle": shown(&vpath).display().to_string(),
                    "behaviours": ready.mission.plan.behaviours().len(),
                    "health_checks": ready.mission.plan.health.len(),
                    "plugins": plugins,
                    "diagnostics": diagnostics,
                })
            }
            Verdict::Refused(errors) => json!({
                "file": file.display().to_string(),
                "ok": false,
                "diagnostics": errors.iter().map(error_json).collect::<Vec<_>>(),
            }),
        })
        .collect();
    let ok = verdicts
        .iter()
        .all(|(_, v)| matches!(v, Verdict::Ready { .. }));
    let doc = json!({ "ok": ok, "files": files });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// One error as a `--json` diagnostic. Its file is the file the error is in, which may be the
/// vehicle file or a plugin file rather than the mission checked.
fn error_json(e: &MissionError) -> serde_json::Value {
    let known = |n: u64| if e.line == 0 { None } else { Some(n.max(1)) };
    json!({
        "file": e.file.display().to_string(),
        "line": known(e.line),
        "column": known(e.column),
        "severity": "error",
        "message": e.message,
        "code": e.code,
    })
}

/// Every error, `FILE:L:C: error: …` with its snippet, then how many there were.
pub fn print_errors(mission: &Path, errors: &[MissionError]) {
    let colour = super::colour_on_stderr();
    for e in errors {
        eprint!("{}", e.render_styled(colour));
    }
    eprintln!("{}: {} error(s)", mission.display(), errors.len());
}

/// One warning for every slot whose plugin is outside the standard catalogue (`seahelm.*`)
/// and has neither a fallback nor a mission `plugin` health check: a fault of it raises the
/// default countermeasure, the emergency. A warning, not an error: that may be intended.
pub fn unguarded_slots(vehicle: &Vehicle, plan: &crate::mission::Plan) -> Vec<String> {
    if plan.declares_plugin_check() {
        return Vec::new();
    }
    let standard = |id: &str| id.starts_with(super::reference::STANDARD_PREFIX);
    let s = &vehicle.spec;
    let mut slots: Vec<(String, &str, bool)> = Vec::new();
    let g = [
        &s.guidance.frontal,
        &s.guidance.vertical,
        &s.guidance.horizontal,
    ];
    for id in &plan.modes {
        let fallback = g.iter().any(|v| &v.plugin == id && v.fallback.is_some());
        slots.push(("guidance".to_string(), id, fallback));
    }
    for (role, v) in [
        ("regulator.velocity", &s.regulators.velocity),
        ("regulator.orientation", &s.regulators.orientation),
        ("allocation", &s.allocation),
    ] {
        slots.push((role.to_string(), &v.plugin, v.fallback.is_some()));
    }
    for v in s.avoidance.iter().chain(&plan.avoidance_strategies) {
        slots.push(("avoidance".to_string(), &v.plugin, v.fallback.is_some()));
    }
    for e in &vehicle.effectors {
        slots.push((format!("effector.{}", e.name), &e.model_id, false));
    }
    slots
        .into_iter()
        .filter(|(_, id, fallback)| !standard(id) && !fallback)
        .map(|(role, id, _)| {
            format!(
                "{role}: `{id}` is outside the standard catalogue and has no fallback, and the \
                 mission declares no `plugin` health check: if it faults, the helm raises the \
                 emergency (add a `fallback` in the vehicle file or a `plugin` health check)"
            )
        })
        .collect()
}

/// `path` relative to the working folder when it lies below it (what the operator typed is
/// usually relative too), else as it is.
fn shown(path: &std::path::Path) -> std::path::PathBuf {
    std::env::current_dir()
        .ok()
        .and_then(|cwd| {
            path.strip_prefix(&cwd)
                .ok()
                .map(std::path::Path::to_path_buf)
        })
        .unwrap_or_else(|| path.to_path_buf())
}
