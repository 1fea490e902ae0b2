//! `seahelm tree MISSION [--format dot|btcpp-xml]`: the expanded behaviour tree (subtrees
//! inlined, lawnmowers expanded) and the abort branch, as Graphviz DOT or as a
//! BehaviorTree.CPP v4 XML file (Groot2 opens it) on stdout.

use super::{Cli, Status};
use crate::mission::Mission;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The mission file.
    pub mission: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "dot")]
    pub format: Format,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// Graphviz DOT (`| dot -Tsvg`).
    Dot,
    /// BehaviorTree.CPP v4 XML, with a TreeNodesModel declaring Seahelm's own nodes.
    BtcppXml,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    match Mission::load(&args.mission) {
        Ok(m) => {
            super::print_stdout(&match args.format {
                Format::Dot => crate::helm::dot::to_dot(&m.plan),
                Format::BtcppXml => crate::helm::btcpp::to_xml(&m.plan),
            });
            Status::Success
        }
        Err(e) => {
            eprint!("{}", e.render_styled(super::colour_on_stderr()));
            Status::BadInput
        }
    }
}
