//! `seahelm report RUN_DIR`: SVG figures and an offline index.html from a run's telemetry.

use super::{Cli, Status};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A folder written by `seahelm run --out`.
    pub run_dir: PathBuf,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    match crate::report::generate(&args.run_dir) {
        Ok(figs) => {
            super::print_stdout(&format!(
                "wrote {} figures and {}",
                figs.len(),
                args.run_dir.join("index.html").display()
            ));
            Status::Success
        }
        Err(e) => {
            eprintln!("error: {e}");
            Status::BadInput
        }
    }
}
