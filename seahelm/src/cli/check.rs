//! `seahelm check MISSION`: everything that can be checked before launch, by the same
//! function `seahelm run` calls before it flies ([`crate::run::preflight`]). The file is
//! parsed and expanded (schema, units, ranges, subtrees), then checked against the vehicle
//! model and the plugins: depths within the vehicle's rating, waypoints inside the geofence,
//! guidance modes that exist, serve their plane and that the vehicle's effectors can serve
//! (strafe needs sway authority), an abort branch that reaches the surface, every plugin
//! constructed with its parameters, and the simulation section (origin, seabed, faults).
//! Every error is printed as `file:line:column: error: …`; any error gives exit status 2.

use super::{Cli, Status};
use crate::host::{Registry, SearchPath};
use crate::mission::MissionError;
use crate::run::{preflight, Ready};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The mission file.
    pub mission: PathBuf,
    /// Vehicle file to use instead of the one the mission names.
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Extra folder holding `<name>.yaml` vehicle files, searched first (repeatable).
    #[arg(long = "vehicle-dir", value_name = "DIR")]
    pub vehicle_dirs: Vec<PathBuf>,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    // Guidance-mode planes come from the plugins' own self-description when the registry
    // loads; a registry error is itself a configuration error.
    let registry = match Registry::load(&SearchPath::standard(&cli.plugin_path)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return Status::BadInput;
        }
    };
    match preflight(
        &args.mission,
        args.vehicle.as_deref(),
        &args.vehicle_dirs,
        &registry,
    ) {
        Ok(Ready { mission, vehicle }) => {
            let vpath = vehicle.path.clone().unwrap_or_default();
            super::print_stdout(&format!(
                "{}: mission {} on {} is ready: {} behaviours, {} health checks, every plugin constructed",
                args.mission.display(),
                mission.spec.name,
                shown(&vpath).display(),
                mission.plan.behaviours().len(),
                mission.plan.health.len()
            ));
            Status::Success
        }
        Err(errors) => {
            print_errors(&args.mission, &errors);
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
