//! Subcommands of the `seahelm` binary, one file each.

/// `eprintln!` that never panics. With stderr closed or full (`2>&-`, `2>/dev/full`) there is
/// nowhere left to say anything, and the exit code must still say what happened; std's
/// `eprintln!` would panic and exit 101 instead. Shadows std's in every subcommand.
macro_rules! eprintln {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        let _ = ::std::writeln!(::std::io::stderr(), $($arg)*);
    }};
}

/// `eprint!` that never panics, as [`eprintln!`].
macro_rules! eprint {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        let _ = ::std::write!(::std::io::stderr(), $($arg)*);
    }};
}

pub mod campaign;
pub mod campaign_jobs;
pub mod check;
pub mod completions;
pub mod conformance;
pub mod conformance_campaign;
pub mod man;
pub mod plugins;
pub mod recover;
pub mod reference;
pub mod replay;
pub mod report;
pub mod run;
pub mod schema;
pub mod sim;
pub mod tree;

use clap::{ArgAction, Parser, Subcommand};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

/// Seahelm: a mission executive for autonomous underwater vehicles.
#[derive(Debug, Parser)]
#[command(name = "seahelm", version = version(), about, propagate_version = true)]
pub struct Cli {
    /// More log output (-v info, -vv debug, -vvv trace). RUST_LOG overrides.
    #[arg(short, long, action = ArgAction::Count, global = true)]
    pub verbose: u8,
    /// Only errors.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Extra folder to search for plugin `.so` files, searched first (repeatable).
    #[arg(long = "plugin-path", value_name = "DIR", global = true)]
    pub plugin_path: Vec<PathBuf>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Fly a mission in the built-in simulator, or on a vehicle over the link (--connect);
    /// writes telemetry and a summary with --out.
    Run(run::Args),
    /// Fly a campaign: thousands of seeded variants of a mission, each in a child process,
    /// recorded in --out and tabled as CSV and Parquet (docs/CAMPAIGNS.md).
    Campaign(campaign::Args),
    /// Internal: flies one run of a campaign in a child process for `campaign`.
    #[command(name = "__campaign-run", hide = true)]
    CampaignRun(campaign::ChildArgs),
    /// Serve the built-in simulator as a vehicle on the link, in this process (docs/LINK.md).
    Sim(sim::Args),
    /// Drive a vehicle model open loop from a table of actuator commands and write its
    /// trajectory (validation against sea-trial logs or a reference model).
    Replay(replay::Args),
    /// Write SVG figures and index.html for a run folder.
    Report(report::Args),
    /// Make a cut-off telemetry.mcap whole (a killed run), keeping the original.
    Recover(recover::Args),
    /// List the plugins found on the search path, from their own self-description.
    Plugins(plugins::Args),
    /// Run the plugin conformance suite on a plugin file (docs/CONFORMANCE.md).
    Conformance(conformance::Args),
    /// Internal: runs one plugin's checks in a child process for `conformance`.
    #[command(name = "__conformance-child", hide = true)]
    ConformanceChild(crate::conformance::child::ChildArgs),
    /// Check missions before launch: schema, units, vehicle, plugins, abort path.
    Check(check::Args),
    /// Print the expanded behaviour tree of a mission as Graphviz DOT.
    Tree(tree::Args),
    /// Print a JSON Schema (draft-07), e.g. `seahelm schema mission`.
    Schema(schema::Args),
    /// Print the Markdown reference of every mission element and standard plugin
    /// (docs/REFERENCE.md).
    Reference(reference::Args),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(completions::Args),
    /// Print the manual page in roff, or write one page per subcommand with --out.
    Man(man::Args),
}

/// What `seahelm --version` prints after the name: the crate version, the git revision the
/// binary was built from (`unknown` outside a git checkout) and the plugin API version it
/// implements, e.g. `0.1.0 (git 1a2b3c4, plugin API 1.1.0)`.
pub fn version() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| {
        let (major, minor, patch) = seahelm_plugin_api::API_VERSION;
        format!(
            "{} (git {}, plugin API {major}.{minor}.{patch})",
            env!("CARGO_PKG_VERSION"),
            env!("SEAHELM_GIT_REVISION")
        )
    })
}

/// The mission and the vehicle it flies, as `run`, `check` and `sim` take them. For `sim`, the
/// mission's vehicle and its `simulation:` section are what is simulated.
#[derive(Debug, clap::Args)]
pub struct MissionFiles {
    /// The mission file.
    pub mission: PathBuf,
    /// Vehicle file to use instead of the one the mission names.
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Extra folder holding `<name>.yaml` vehicle files, searched first (repeatable).
    #[arg(long = "vehicle-dir", value_name = "DIR")]
    pub vehicle_dirs: Vec<PathBuf>,
}

/// Where every plugin runs unless its slot says otherwise (`--isolation`), overriding the
/// default (the standard catalogue in-process, every other file isolated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Placement {
    /// Every plugin in its own sandboxed host process.
    #[value(name = "process")]
    Process,
    /// Every plugin in the executive's process.
    #[value(name = "in_process")]
    InProcess,
}

impl Placement {
    /// The host crate's placement.
    pub fn isolation(self) -> crate::host::Isolation {
        match self {
            Placement::Process => crate::host::Isolation::Process,
            Placement::InProcess => crate::host::Isolation::InProcess,
        }
    }
}

/// Whether each `(option, seconds)` is a number of seconds in (0, 3600]; the first that is not
/// is reported on stderr.
pub fn durations_ok(options: &[(&str, f64)]) -> bool {
    for &(name, v) in options {
        if !(v.is_finite() && v > 0.0 && v <= 3600.0) {
            eprintln!("error: {name} must be a number of seconds in (0, 3600], not {v}");
            return false;
        }
    }
    true
}

/// Process exit status, as documented in the README.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The command did what was asked.
    Success = 0,
    /// The mission did not complete, or a conformance check failed.
    Failed = 1,
    /// Bad input or configuration.
    BadInput = 2,
}

impl From<&crate::host::PluginLoadError> for Status {
    /// Every plugin problem is bad input or configuration, never a crash.
    fn from(_: &crate::host::PluginLoadError) -> Status {
        Status::BadInput
    }
}

/// Whether what goes to stderr may be coloured: only on a terminal, and never with `NO_COLOR`
/// set (to anything; no-color.org), so a piped or CI log has no escape codes.
pub fn colour_on_stderr() -> bool {
    use std::io::IsTerminal;
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Logs go to stderr; `RUST_LOG` wins over `-v`/`-q`. Colours only on a terminal, and never
/// with `NO_COLOR` set, so a log piped to a file or a CI log has no escape codes.
pub fn init_logging(verbose: u8, quiet: bool) {
    use tracing_subscriber::EnvFilter;
    let default = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        _ => "trace",
    };
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(default));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(colour_on_stderr())
        .try_init();
}

/// Writes to stdout, ignoring a closed pipe (`seahelm tree M | head` must not panic).
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes());
    if !text.ends_with('\n') {
        let _ = out.write_all(b"\n");
    }
    let _ = out.flush();
}

/// Set by SIGINT and SIGTERM once [`catch_interrupts`] routes them here: a flight reads it
/// between ticks, a campaign between runs (no run starts any more, the running ones are
/// killed and not recorded).
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    INTERRUPTED.store(true, Ordering::Relaxed);
}

/// Routes SIGINT and SIGTERM to [`INTERRUPTED`], so a run ends at a tick boundary with its
/// summary instead of dying mid-write, and a campaign writes its table from the records
/// there are.
pub fn catch_interrupts() {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a zeroed sigaction with a handler that only stores an atomic; the struct
        // lives for the call, and the kernel copies it.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as *const () as libc::sighandler_t;
            libc::sigemptyset(&mut sa.sa_mask);
            sa.sa_flags = libc::SA_RESTART;
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}
