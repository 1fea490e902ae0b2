//! `seahelm run MISSION [--vehicle FILE] [--out DIR] [--seed N]`: fly the mission in the
//! built-in simulator. Exit 0 when it completed; 1 when it did not (aborted, emergency,
//! failed, or interrupted by SIGINT/SIGTERM); 2 for bad input, including an `--out` that is
//! not a writable folder or is in use by another run. The result (the outcome line, or with
//! `--json` the summary as JSON) goes to stdout; errors, warnings and progress to stderr.

use super::{catch_interrupts, INTERRUPTED};
use super::{Cli, Status};
use crate::run::{run as fly, RunError, RunOptions};
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub files: super::MissionFiles,
    /// Folder for telemetry.mcap, telemetry.csv and summary.json (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Seed of every random process in the simulator (sensor noise, dropouts).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Telemetry record period, seconds of mission time.
    #[arg(long = "telemetry-period", value_name = "S", default_value_t = 1.0)]
    pub telemetry_period_s: f64,
    /// Where every plugin runs unless its slot says otherwise (default: the standard
    /// catalogue in-process, every other plugin file isolated).
    #[arg(long, value_enum, value_name = "WHERE")]
    pub isolation: Option<super::Placement>,
    /// Serve the telemetry live over Foxglove's WebSocket protocol on ADDR (default
    /// 127.0.0.1:8765; port 0 picks a free one) while flying: in Foxglove, "Open
    /// connection", ws://ADDR. Needs --out: the live channels are the MCAP file's.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8765", requires = "out")]
    pub live: Option<String>,
    /// Fly a simulated flight at this many times real time (to watch it live) instead of as
    /// fast as it can.
    #[arg(long, value_name = "FACTOR")]
    pub speed: Option<f64>,
    /// The time limit of an isolated plugin call, in time budgets of 50 µs (default 20:
    /// 1 ms); a call over it is a fault of its slot (docs/PLUGIN_API.md, "The tick watch").
    #[arg(long = "overrun-factor", value_name = "N", value_parser = clap::value_parser!(u32).range(2..=2000))]
    pub overrun_factor: Option<u32>,
    /// Fly the vehicle on the link at this endpoint (tcp/HOST:PORT; without one, the vehicle
    /// file's link.endpoint) instead of the built-in simulator, in real time (docs/LINK.md).
    #[arg(long, value_name = "ENDPOINT", num_args = 0..=1)]
    pub connect: Option<Option<String>>,
    /// With --connect: tick on the vehicle's /clock, one tick per set of commands (a simulator
    /// run with `seahelm sim --lockstep`).
    #[arg(long, requires = "connect")]
    pub lockstep: bool,
    /// With --connect: how long to wait for the vehicle, seconds.
    #[arg(
        long = "startup-timeout",
        value_name = "S",
        default_value_t = 30.0,
        requires = "connect"
    )]
    pub startup_timeout_s: f64,
    /// With --connect: a vehicle silent this long is lost, seconds.
    #[arg(
        long = "link-timeout",
        value_name = "S",
        default_value_t = 2.0,
        requires = "connect"
    )]
    pub link_timeout_s: f64,
    /// Print the run's summary (what `summary.json` holds) on stdout as JSON instead of the
    /// outcome line; with or without --out.
    #[arg(long)]
    pub json: bool,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    if !(args.telemetry_period_s.is_finite() && args.telemetry_period_s > 0.0) {
        eprintln!("error: --telemetry-period must be a positive number of seconds");
        return Status::BadInput;
    }
    let opts = RunOptions {
        mission: args.files.mission.clone(),
        vehicle: args.files.vehicle.clone(),
        vehicle_dirs: args.files.vehicle_dirs.clone(),
        out: args.out.clone(),
        seed: args.seed,
        plugin_path: cli.plugin_path.clone(),
        placement: args.isolation.map(super::Placement::isolation),
        overrun_factor: args.overrun_factor,
        live: None,
        pace: args.speed,
        telemetry_period_s: args.telemetry_period_s,
        progress: std::io::stderr().is_terminal() && !cli.quiet,
        // A simulator in lockstep is a simulation: telemetry waits instead of dropping.
        simulated: args.connect.is_none() || args.lockstep,
        interrupt: Some(&INTERRUPTED),
    };
    if !super::durations_ok(&[
        ("--startup-timeout", args.startup_timeout_s),
        ("--link-timeout", args.link_timeout_s),
    ]) {
        return Status::BadInput;
    }
    if let Some(s) = args.speed {
        if !(s.is_finite() && (0.01..=100_000.0).contains(&s)) {
            eprintln!("error: --speed must be a factor of real time in [0.01, 100000], not {s}");
            return Status::BadInput;
        }
        if args.connect.is_some() && !args.lockstep {
            eprintln!("error: --speed is for a simulated flight; a real-time flight runs at the vehicle's time");
            return Status::BadInput;
        }
    }
    let mut opts = opts;
    if let Some(addr) = &args.live {
        match seahelm_telemetry::Live::bind(addr) {
            Ok(l) => {
                eprintln!("live: serving Foxglove WebSocket on ws://{}", l.addr());
                opts.live = Some(l);
            }
            Err(e) => {
                eprintln!("error: --live {addr}: cannot listen: {e}");
                return Status::BadInput;
            }
        }
    }
    catch_interrupts();
    let result = match &args.connect {
        None => fly(&opts),
        Some(endpoint) => crate::run::run_linked(
            &opts,
            &crate::link::Connect {
                endpoint: endpoint.clone(),
                lockstep: args.lockstep,
                startup_timeout_s: args.startup_timeout_s,
                link_timeout_s: args.link_timeout_s,
            },
        ),
    };
    match result {
        Ok(s) => {
            if args.json {
                match serde_json::to_string_pretty(&s) {
                    Ok(text) => super::print_stdout(&text),
                    Err(e) => {
                        eprintln!("error: cannot format the summary as JSON: {e}");
                        return Status::Failed;
                    }
                }
            } else {
                super::print_stdout(&format!(
                    "{}: {} after {:.0} s simulated in {:.2} s ({} ticks); cross-track RMS {:.2} m, max depth {:.1} m",
                    s.mission, s.outcome, s.sim_time_s, s.wall_time_s, s.ticks, s.metrics.cross_track_rms_m, s.metrics.max_depth_m
                ));
                // Where a failed mission tree failed, as part of the result.
                if let Some(e) = s.events.iter().find(|e| e.kind == "mission_failed") {
                    super::print_stdout(&format!("{}: {}", e.kind, e.detail));
                }
            }
            // Warnings about the run, on stderr whatever the format of the result.
            for e in s.events.iter().filter(|e| {
                matches!(
                    e.kind,
                    "telemetry_error" | "telemetry_dropped" | "interrupted"
                )
            }) {
                eprintln!("{}: {}", e.kind, e.detail);
            }
            // The link's figures are in the JSON summary; as lines, they belong to the result.
            let result = |line: String| {
                if args.json {
                    eprintln!("{line}");
                } else {
                    super::print_stdout(&line);
                }
            };
            if let Some(t) = s.link.as_ref().and_then(|l| l.timing) {
                result(format!(
                    "real time: {} ticks, {} overruns; latency p50 {:.2} ms, p99 {:.2} ms; lateness p99 {:.2} ms",
                    t.ticks, t.overruns, t.latency.p50_ms, t.latency.p99_ms, t.lateness.p99_ms
                ));
            }
            if let Some(l) = s.link.as_ref().filter(|l| !l.dropped.is_empty()) {
                eprintln!(
                    "link: dropped {:?} of {} samples received",
                    l.dropped, l.received
                );
            }
            if let Some(dir) = &args.out {
                result(format!("wrote {}", dir.join("summary.json").display()));
            }
            if s.outcome == "completed" {
                Status::Success
            } else {
                Status::Failed
            }
        }
        Err(RunError::Preflight(errors)) => {
            // Exactly what `seahelm check` prints for the same files.
            super::check::print_errors(&args.files.mission, &errors);
            Status::BadInput
        }
        Err(RunError::Mission(e)) => {
            super::check::print_errors(&args.files.mission, &[e]);
            Status::BadInput
        }
        Err(e) => {
            eprintln!("error: {e}");
            match e {
                RunError::Io { .. } | RunError::Telemetry(_) => Status::Failed,
                _ => Status::BadInput,
            }
        }
    }
}
