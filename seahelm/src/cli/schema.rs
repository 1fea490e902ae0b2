//! `seahelm schema mission|vehicle|campaign`: the JSON Schema (draft-07) of mission, vehicle
//! and campaign files, for editor completion (yaml-language-server). `schemas/*.schema.json` are this output.

use super::{Cli, Status};

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Which {
    /// Mission files.
    Mission,
    /// Vehicle files.
    Vehicle,
    /// Campaign files (docs/CAMPAIGNS.md).
    Campaign,
}

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which schema to print.
    pub which: Which,
}

/// The schema text, pretty-printed with a final newline.
pub fn text(which: Which) -> String {
    let v = match which {
        Which::Mission => crate::mission::schema(),
        Which::Vehicle => crate::vehicle::schema(),
        Which::Campaign => crate::campaign::schema(),
    };
    let mut s = serde_json::to_string_pretty(&v).unwrap_or_default();
    s.push('\n');
    s
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    super::print_stdout(&text(args.which));
    Status::Success
}
