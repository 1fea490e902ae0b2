//! `seahelm tree MISSION`: the expanded behaviour tree (subtrees inlined, lawnmowers
//! expanded) and the abort branch, as Graphviz DOT on stdout.

use super::{Cli, Status};
use crate::mission::Mission;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The mission file.
    pub mission: PathBuf,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    match Mission::load(&args.mission) {
        Ok(m) => {
            super::print_stdout(&crate::helm::dot::to_dot(&m.plan));
            Status::Success
        }
        Err(e) => {
            eprint!("{}", e.render_styled(super::colour_on_stderr()));
            Status::BadInput
        }
    }
}
