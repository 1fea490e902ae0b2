//! `seahelm run MISSION [--vehicle FILE] [--out DIR] [--seed N]`: fly the mission in the
//! built-in simulator. Exit 0 when it completed, 1 otherwise, 2 for bad input.

use super::{Cli, Status};
use crate::run::{run as fly, RunError, RunOptions};
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The mission file.
    pub mission: PathBuf,
    /// Vehicle file to use instead of the one the mission names.
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Folder for telemetry.mcap, telemetry.csv and summary.json (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Seed of every random process in the simulator (sensor noise, dropouts).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Telemetry record period, seconds of mission time.
    #[arg(long = "telemetry-period", value_name = "S", default_value_t = 1.0)]
    pub telemetry_period_s: f64,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    if !(args.telemetry_period_s.is_finite() && args.telemetry_period_s > 0.0) {
        eprintln!("error: --telemetry-period must be a positive number of seconds");
        return Status::BadInput;
    }
    let opts = RunOptions {
        mission: args.mission.clone(),
        vehicle: args.vehicle.clone(),
        out: args.out.clone(),
        seed: args.seed,
        plugin_path: cli.plugin_path.clone(),
        telemetry_period_s: args.telemetry_period_s,
        progress: std::io::stderr().is_terminal() && !cli.quiet,
    };
    match fly(&opts) {
        Ok(s) => {
            eprintln!(
                "{}: {} after {:.0} s simulated in {:.2} s ({} ticks); cross-track RMS {:.2} m, max depth {:.1} m",
                s.mission, s.outcome, s.sim_time_s, s.wall_time_s, s.ticks, s.metrics.cross_track_rms_m, s.metrics.max_depth_m
            );
            if let Some(dir) = &args.out {
                eprintln!("wrote {}", dir.join("summary.json").display());
            }
            if s.outcome == "completed" {
                Status::Success
            } else {
                Status::Failed
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            match e {
                RunError::Io { .. } | RunError::Telemetry(_) => Status::Failed,
                _ => Status::BadInput,
            }
        }
    }
}
