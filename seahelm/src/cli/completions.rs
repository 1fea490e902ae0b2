//! `seahelm completions SHELL`: the shell completion script, generated from the same argument
//! definitions the binary parses, printed on stdout.

use super::{Cli, Status};
use clap::CommandFactory;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    let mut script = Vec::new();
    clap_complete::generate(
        args.shell,
        &mut visible(Cli::command()),
        "seahelm",
        &mut script,
    );
    super::print_stdout(&String::from_utf8_lossy(&script));
    Status::Success
}

/// `cmd` without its hidden subcommands (the internal child-process entry points), which the
/// generators would otherwise offer: the same options, the visible subcommands.
fn visible(cmd: clap::Command) -> clap::Command {
    let subcommands: Vec<clap::Command> = cmd
        .get_subcommands()
        .filter(|s| !s.is_hide_set())
        .cloned()
        .collect();
    let args: Vec<clap::Arg> = cmd
        .get_arguments()
        .filter(|a| !matches!(a.get_id().as_str(), "help" | "version"))
        .cloned()
        .collect();
    // Only so that `-V`/`--version` are completed too.
    let mut out = clap::Command::new("seahelm")
        .version(env!("CARGO_PKG_VERSION"))
        .args(args)
        .subcommands(subcommands)
        .subcommand_required(true);
    if let Some(a) = cmd.get_about() {
        out = out.about(a.clone());
    }
    out
}
