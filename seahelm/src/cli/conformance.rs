//! `seahelm conformance PLUGIN.so [--plugin ID] [--json] [--strictness 1..10] [--seed N]`:
//! the plugin conformance suite (docs/CONFORMANCE.md); with `--campaign`, the closed-loop
//! battery instead (`conformance_campaign`). Exit status 0 when every check passes,
//! 1 when a check fails, 2 when the file is missing or is not a Seahelm plugin.

use super::{Cli, Status};
use crate::conformance::{run_suite, Options, Verdict, DEFAULT_STRICTNESS};
use std::path::PathBuf;
use std::time::Duration;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The plugin file (`.so`) to check.
    pub file: PathBuf,
    /// Check only this plugin id of the file (default: every plugin in it).
    #[arg(long, value_name = "ID")]
    pub plugin: Option<String>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// 1..10: sweep sizes (50 × strictness calls) and which checks run.
    #[arg(long, default_value_t = DEFAULT_STRICTNESS, value_parser = clap::value_parser!(u8).range(1..=10))]
    pub strictness: u8,
    /// Seed of every random input (default: chosen at random, printed in the report).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Seconds a plugin's child process may take before it is killed and reported.
    #[arg(long, value_name = "SECONDS", default_value_t = 60)]
    pub timeout: u64,
    #[command(flatten)]
    pub closed_loop: super::conformance_campaign::CampaignArgs,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    if args.closed_loop.campaign {
        return super::conformance_campaign::run(
            cli,
            &args.file,
            args.plugin.as_deref(),
            args.json,
            &args.closed_loop,
        );
    }
    let opts = Options {
        plugin: args.plugin.clone(),
        strictness: args.strictness,
        seed: args.seed,
        timeout: Duration::from_secs(args.timeout.max(1)),
        seahelm: None,
    };
    let report = run_suite(&args.file, &opts);
    if args.json {
        match serde_json::to_string_pretty(&report) {
            Ok(t) => super::print_stdout(&t),
            Err(e) => {
                eprintln!("error: cannot format the report as JSON: {e}");
                return Status::BadInput;
            }
        }
    } else {
        super::print_stdout(&report.to_text());
    }
    if let Some(e) = &report.input_error {
        eprintln!("error: {e}");
    }
    match report.verdict() {
        Verdict::Passed => Status::Success,
        Verdict::Failed => Status::Failed,
        Verdict::BadInput => Status::BadInput,
    }
}
