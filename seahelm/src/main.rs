//! The `seahelm` command line. Every subcommand lives in `seahelm::cli`; this file only parses
//! arguments, sets up logging and maps the outcome to an exit code (0 success, 1 the mission
//! or a conformance check failed, 2 bad input or configuration).

use clap::Parser;
use seahelm::cli::{Cli, Command};
use std::process::ExitCode;

fn main() -> ExitCode {
    // The host process of an isolated plugin: before argument parsing and logging set-up,
    // which it needs neither of (its log lines go back through a pipe).
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    if args
        .get(1)
        .is_some_and(|a| a == seahelm::host::isolate::SUBCOMMAND)
    {
        seahelm::host::isolate::serve::main(&args[2..]);
    }
    // A third-party file's catalogue, read in a sandboxed child (`seahelm plugins`).
    if args
        .get(1)
        .is_some_and(|a| a == seahelm::host::isolate::catalogue::SUBCOMMAND)
    {
        seahelm::host::isolate::catalogue::main(&args[2..]);
    }
    let cli = Cli::parse();
    seahelm::cli::init_logging(cli.verbose, cli.quiet);
    let status = match &cli.command {
        Command::Run(args) => seahelm::cli::run::run(&cli, args),
        Command::Campaign(args) => seahelm::cli::campaign::run(&cli, args),
        Command::CampaignRun(args) => seahelm::cli::campaign::child(&cli, args),
        Command::Sim(args) => seahelm::cli::sim::run(&cli, args),
        Command::Replay(args) => seahelm::cli::replay::run(&cli, args),
        Command::Report(args) => seahelm::cli::report::run(&cli, args),
        Command::Recover(args) => seahelm::cli::recover::run(&cli, args),
        Command::Plugins(args) => seahelm::cli::plugins::run(&cli, args),
        Command::Conformance(args) => seahelm::cli::conformance::run(&cli, args),
        Command::ConformanceChild(args) => {
            seahelm::conformance::child::run(args);
            seahelm::cli::Status::Success
        }
        Command::Check(args) => seahelm::cli::check::run(&cli, args),
        Command::Tree(args) => seahelm::cli::tree::run(&cli, args),
        Command::Schema(args) => seahelm::cli::schema::run(&cli, args),
        Command::Reference(args) => seahelm::cli::reference::run(&cli, args),
        Command::Completions(args) => seahelm::cli::completions::run(&cli, args),
        Command::Man(args) => seahelm::cli::man::run(&cli, args),
    };
    ExitCode::from(status as u8)
}
