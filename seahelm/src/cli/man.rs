//! `seahelm man [--out DIR]`: the manual page, generated from the same argument definitions
//! the binary parses. Without `--out`, `seahelm(1)` in roff on stdout (its SUBCOMMANDS section
//! lists every subcommand); with `--out DIR`, one page per subcommand as well
//! (`seahelm.1`, `seahelm-run.1`, …), written into DIR, which must exist.

use super::{Cli, Status};
use clap::CommandFactory;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Write `seahelm.1` and one `seahelm-SUBCOMMAND.1` per subcommand into this folder
    /// instead of printing `seahelm.1`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn run(_cli: &Cli, args: &Args) -> Status {
    // No `help` subcommand: it has no page of its own, so SUBCOMMANDS must not name one
    // (`clap_mangen::generate_to` leaves it out too).
    let cmd = Cli::command().disable_help_subcommand(true);
    match &args.out {
        None => {
            let mut page = Vec::new();
            if let Err(e) = clap_mangen::Man::new(cmd).render(&mut page) {
                eprintln!("error: cannot render the manual page: {e}");
                return Status::Failed;
            }
            super::print_stdout(&String::from_utf8_lossy(&page));
            Status::Success
        }
        Some(dir) => {
            if !dir.is_dir() {
                eprintln!("{}: error: --out must be an existing folder", dir.display());
                return Status::BadInput;
            }
            let names: Vec<String> = std::iter::once("seahelm.1".to_string())
                .chain(
                    cmd.get_subcommands()
                        .filter(|s| !s.is_hide_set())
                        .map(|s| format!("seahelm-{}.1", s.get_name())),
                )
                .collect();
            if let Err(e) = clap_mangen::generate_to(cmd, dir) {
                eprintln!(
                    "{}: error: cannot write the manual pages: {e}",
                    dir.display()
                );
                return Status::BadInput;
            }
            for n in names {
                super::print_stdout(&format!("wrote {}", dir.join(n).display()));
            }
            Status::Success
        }
    }
}
