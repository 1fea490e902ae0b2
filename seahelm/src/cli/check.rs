//! `seahelm check MISSION`: everything that can be checked before launch, by the same
//! function `seahelm run` calls before it flies ([`crate::run::preflight`]). The file is
//! parsed and expanded (schema, units, ranges, subtrees), then checked against the vehicle
//! model and the plugins: depths within the vehicle's rating, waypoints inside the geofence,
//! guidance modes that exist, serve their plane and that the vehicle's effectors can serve
//! (strafe needs sway authority), an abort branch that reaches the surface, every plugin
//! constructed with its parameters, and the simulation section (origin, seabed, faults).
//! Every error is printed as `file:line:column: error: …`; any error gives exit status 2.

use super::{Cli, Status};
use crate::mission::MissionError;
use crate::run::{check, load, plugins, Ready};
use crate::vehicle::Vehicle;
use std::path::Path;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub files: super::MissionFiles,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    // The mission and the vehicle first, then the plugins with the vehicle's pins (a file
    // that does not match its pin is refused before any of its code runs); guidance-mode
    // planes come from the plugins' own self-description. A registry error is itself a
    // configuration error, printed like every other.
    let (mission, vehicle) = match load(
        &args.files.mission,
        args.files.vehicle.as_deref(),
        &args.files.vehicle_dirs,
    ) {
        Ok(loaded) => loaded,
        Err(errors) => {
            print_errors(&args.files.mission, &errors);
            return Status::BadInput;
        }
    };
    let registry = match plugins(&cli.plugin_path, &vehicle) {
        Ok(r) => r,
        Err(e) => {
            print_errors(&args.files.mission, &[e]);
            return Status::BadInput;
        }
    };
    match check(mission, vehicle, &registry) {
        Ok(Ready { mission, vehicle }) => {
            let vpath = vehicle.path.clone().unwrap_or_default();
            for w in unguarded_slots(&vehicle, &mission.plan) {
                eprintln!("{}: warning: {w}", args.files.mission.display());
            }
            let placed = crate::run::build::placements(&vehicle, &mission.plan, &registry);
            super::print_stdout(&format!(
                "{}: mission {} on {} is ready: {} behaviours, {} health checks, every plugin constructed",
                args.files.mission.display(),
                mission.spec.name,
                shown(&vpath).display(),
                mission.plan.behaviours().len(),
                mission.plan.health.len()
            ));
            // Where each plugin instance runs, one line each (docs/PLUGIN_API.md, "Isolation").
            for p in &placed {
                let fallback = if p.fallback { " (fallback)" } else { "" };
                super::print_stdout(&format!(
                    "  {}: {}{fallback} runs {}",
                    p.role,
                    p.id,
                    match p.placement {
                        seahelm_host::Isolation::InProcess => "in-process",
                        seahelm_host::Isolation::Process => "isolated (host process)",
                    }
                ));
            }
            Status::Success
        }
        Err(errors) => {
            print_errors(&args.files.mission, &errors);
            Status::BadInput
        }
    }
}

/// Every error, `FILE:L:C: error: …` with its snippet, then how many there were.
pub fn print_errors(mission: &Path, errors: &[MissionError]) {
    for e in errors {
        eprint!("{}", e.render());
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
