//! `seahelm sim MISSION --listen tcp/HOST:PORT [--lockstep] [--seed N]`: the built-in
//! simulator as a vehicle in a process of its own, on the link (docs/LINK.md). It simulates the
//! mission's vehicle and its `simulation:` section (current, seabed, sensor faults), publishes
//! the sensors and applies the commands it receives, as a real vehicle would. With no command
//! for `--command-timeout` seconds it zeroes its actuators and says so. It ends when the
//! executive leaves the link (exit 0) or at the simulation's time limit (exit 0); bad input,
//! an endpoint it cannot listen on, or no executive within `--startup-timeout` is exit 2.

use super::{Cli, Status};
use crate::link::{serve, Serve, ServeError, Served};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub files: super::MissionFiles,
    /// Endpoint to listen on, tcp/HOST:PORT; without one, the vehicle file's link.endpoint.
    #[arg(long, value_name = "ENDPOINT", num_args = 0..=1, required = true)]
    pub listen: Option<Option<String>>,
    /// Publish /clock and advance one control period only when the tick's commands arrived.
    #[arg(long)]
    pub lockstep: bool,
    /// Seed of every random process in the simulator (sensor noise, dropouts).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// How long to wait for the executive, seconds.
    #[arg(long = "startup-timeout", value_name = "S", default_value_t = 60.0)]
    pub startup_timeout_s: f64,
    /// No command for this long and the actuators are zeroed, seconds.
    #[arg(long = "command-timeout", value_name = "S", default_value_t = 1.0)]
    pub command_timeout_s: f64,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    if !super::durations_ok(&[
        ("--startup-timeout", args.startup_timeout_s),
        ("--command-timeout", args.command_timeout_s),
    ]) {
        return Status::BadInput;
    }
    let (mission, vehicle) = match crate::run::load(
        &args.files.mission,
        args.files.vehicle.as_deref(),
        &args.files.vehicle_dirs,
    ) {
        Ok(mv) => mv,
        Err(errors) => {
            super::check::print_errors(&args.files.mission, &errors);
            return Status::BadInput;
        }
    };
    let opts = Serve {
        endpoint: args.listen.clone().flatten(),
        lockstep: args.lockstep,
        seed: args.seed,
        startup_timeout_s: args.startup_timeout_s,
        command_timeout_s: args.command_timeout_s,
    };
    match serve(&mission, &vehicle, &opts, &mut |line| eprintln!("{line}")) {
        Ok(Served::ExecutiveLeft { .. } | Served::TimeLimit { .. }) => Status::Success,
        Err(ServeError::Mission(e)) => {
            super::check::print_errors(&args.files.mission, &[e]);
            Status::BadInput
        }
        Err(e) => {
            eprintln!("error: {e}");
            Status::BadInput
        }
    }
}
