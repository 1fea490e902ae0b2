//! `seahelm recover RUN_DIR`: makes a cut-off `telemetry.mcap` whole (a run that was killed,
//! or a machine that lost power), so the official readers' default calls read it.

use super::{Cli, Status};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A folder written by `seahelm run --out`.
    pub run_dir: PathBuf,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    let path = args.run_dir.join("telemetry.mcap");
    match seahelm_telemetry::recover(&path) {
        Ok(seahelm_telemetry::Recovered::AlreadyWhole) => {
            super::print_stdout(&format!(
                "{}: whole already; nothing to recover",
                path.display()
            ));
            Status::Success
        }
        Ok(seahelm_telemetry::Recovered::Rewritten { messages, kept }) => {
            super::print_stdout(&format!(
                "{}: rewritten whole with {messages} messages; the cut-off file is kept as {}",
                path.display(),
                kept.display()
            ));
            Status::Success
        }
        Err(e) => {
            eprintln!("error: {e}");
            Status::BadInput
        }
    }
}
