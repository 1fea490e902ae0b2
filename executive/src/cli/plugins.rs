//! `seahelm plugins [--json]`: the catalogue of every plugin on the search path.

use super::{Cli, Status};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print a JSON list of objects (id, kind, role, version, file, description, parameters).
    #[arg(long)]
    pub json: bool,
}

pub fn run(_cli: &Cli, _args: &Args) -> Status {
    Status::BadInput
}
