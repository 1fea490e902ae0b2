//! `seahelm replay VEHICLE --commands COMMANDS.csv --out TRAJECTORY.csv [--dt S]
//! [--initial KEY=VALUE,…]`: the vehicle model open loop, driven by a table of actuator
//! commands through the built-in simulator (`seahelm_sim::replay`), for validating a vehicle
//! file against a sea-trial log or a reference model (docs/VEHICLES.md, "Open-loop replay").
//! Exit 0 when the trajectory was written; 2 for bad input (the vehicle file, the commands
//! file — each error as `FILE:L:C: error: …` — an option, or an output that cannot be
//! written).

use super::{Cli, Status};
use crate::sim::replay::{parse_commands, replay, Initial};
use crate::vehicle::Vehicle;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The vehicle file.
    pub vehicle: PathBuf,
    /// Commands CSV: column `t` (s) and one column per effector, named as in the vehicle
    /// file, in its command unit (rad/s or rad), held until the next row.
    #[arg(long, value_name = "CSV")]
    pub commands: PathBuf,
    /// Trajectory CSV to write.
    #[arg(long, value_name = "CSV")]
    pub out: PathBuf,
    /// Interval of the trajectory's rows, seconds.
    #[arg(long, value_name = "S", default_value_t = 0.1)]
    pub dt: f64,
    /// Initial state, `KEY=VALUE,…` with keys north_m, east_m, depth_m, roll_deg, pitch_deg,
    /// heading_deg, u_mps, v_mps, w_mps, p_degps, q_degps, r_degps (omitted keys are 0: at
    /// rest, level, at the origin, heading north, at the surface).
    #[arg(long, value_name = "STATE", default_value = "")]
    pub initial: String,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    if !(args.dt.is_finite() && (0.001..=3600.0).contains(&args.dt)) {
        eprintln!(
            "error: --dt must be a number of seconds in [0.001, 3600], not {}",
            args.dt
        );
        return Status::BadInput;
    }
    let initial = match Initial::parse(&args.initial) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("error: --initial: {e}");
            return Status::BadInput;
        }
    };
    let vehicle = match Vehicle::load(&args.vehicle) {
        Ok(v) => v,
        Err(e) => {
            let (file, line, column, message) = e.parts();
            if line == 0 {
                eprintln!("{file}: error: {message}");
            } else {
                eprintln!("{file}:{line}:{}: error: {message}", column.max(1));
            }
            return Status::BadInput;
        }
    };
    let shown = args.commands.display();
    let text = match crate::input::read_text(&args.commands, crate::input::COMMANDS_CSV) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{shown}: error: cannot read the commands file: {e}");
            return Status::BadInput;
        }
    };
    let commands = match parse_commands(&text, &vehicle) {
        Ok(c) => c,
        Err(e) => {
            if e.column == 0 {
                eprintln!("{shown}:{}: error: {}", e.line, e.message);
            } else {
                eprintln!("{shown}:{}:{}: error: {}", e.line, e.column, e.message);
            }
            return Status::BadInput;
        }
    };
    let csv = match replay(&vehicle, &commands, &initial, args.dt) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return Status::BadInput;
        }
    };
    if let Err(e) = std::fs::write(&args.out, csv) {
        eprintln!(
            "{}: error: cannot write the trajectory: {e}",
            args.out.display()
        );
        return Status::BadInput;
    }
    Status::Success
}
