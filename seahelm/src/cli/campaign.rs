//! `seahelm campaign CAMPAIGN.yaml --out DIR [--limit N] [--shard I/N] [--jobs J]`: fly every
//! run of a campaign (docs/CAMPAIGNS.md), each in a child process of this binary
//! (`__campaign-run`), `--jobs` at once, each recorded in `DIR/runs/` as it ends; then
//! `DIR/results.csv` and `DIR/results.parquet`. Run again on the same folder, it flies only
//! the runs without a record. `campaign merge` joins shard folders, `campaign replay` flies
//! one run alone with full telemetry.
//!
//! Exit status: 0 when every selected run has its record, whatever the runs' outcomes
//! (crashed and timed-out runs included: the table tells); 1 when the campaign stopped
//! before (SIGINT or SIGTERM, or a record that could not be written), or `merge` found runs
//! missing; 2 for bad input (the campaign file, the options, a folder of another campaign).

use super::{catch_interrupts, Cli, Status, INTERRUPTED};
use crate::campaign::record::{self, CampaignRecord, RunRecord};
use crate::campaign::runner::{self, Job, Progress, Shard};
use crate::campaign::table::Table;
use crate::campaign::Campaign;
use crate::run::RunOptions;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// The hidden subcommand a campaign's child runs: one run's variant, flown.
pub const CHILD: &str = "__campaign-run";

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    pub command: Option<Sub>,
    #[command(flatten)]
    pub fly: FlyArgs,
}

#[derive(Debug, clap::Subcommand)]
pub enum Sub {
    /// Join the run records of shard folders into one folder and write its table; runs
    /// missing from every folder are listed (exit 1).
    Merge(MergeArgs),
    /// Fly run I of a campaign alone with full telemetry: a run folder like `seahelm run`'s,
    /// whose summary has the figures of the campaign's record of run I.
    Replay(ReplayArgs),
    /// Write the job files that fly this campaign on a cluster's scheduler, one shard per
    /// task (docs/CLUSTER.md): a Slurm job array and its merge job, or a Kubernetes Indexed
    /// Job.
    Jobs(JobsArgs),
}

#[derive(Debug, clap::Args)]
#[command(group = clap::ArgGroup::new("scheduler").required(true).args(["slurm", "kubernetes"]))]
pub struct JobsArgs {
    /// The campaign file (checked as `seahelm campaign` checks it).
    pub campaign: PathBuf,
    /// A Slurm job array (`sbatch --array`; the shard from SLURM_ARRAY_TASK_ID) and the job
    /// that merges its shards: NAME.sbatch and NAME-merge.sbatch in --dir.
    #[arg(long)]
    pub slurm: bool,
    /// A Kubernetes Indexed Job (batch/v1; the shard from JOB_COMPLETION_INDEX): NAME.yaml
    /// in --dir. The campaign and --out are paths in the claim's volume, as given.
    #[arg(long)]
    pub kubernetes: bool,
    /// Number of tasks (shards).
    #[arg(long, value_name = "N")]
    pub tasks: u32,
    /// The output folder the tasks write: task I writes OUT/shard-I.
    #[arg(long, value_name = "OUT")]
    pub out: PathBuf,
    /// Only the campaign's first L runs, split over the tasks.
    #[arg(long, value_name = "L")]
    pub limit: Option<u64>,
    /// The job's name (default: the campaign file's name, lower case).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// CPUs per task, each flying one run at a time (`--jobs` of the shard).
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus: u32,
    /// The `seahelm` binary as the tasks see it (default: this one for Slurm, `seahelm` on
    /// the image's PATH for Kubernetes).
    #[arg(long, value_name = "PATH")]
    pub seahelm: Option<PathBuf>,
    /// Slurm: the partition (default: the cluster's).
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Kubernetes: the container image (default: seahelm:VERSION).
    #[arg(long, value_name = "IMAGE")]
    pub image: Option<String>,
    /// Kubernetes: the PersistentVolumeClaim holding the campaign and the output folder.
    #[arg(long, value_name = "CLAIM", default_value = "seahelm-campaigns")]
    pub claim: String,
    /// Kubernetes: memory requested per pod (a quantity such as 512Mi or 2Gi).
    #[arg(long, value_name = "Q", default_value = "1Gi")]
    pub memory: String,
    /// Folder the job files are written to (created if missing).
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub dir: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct FlyArgs {
    /// The campaign file (docs/CAMPAIGNS.md).
    #[arg(required = true)]
    pub campaign: Option<PathBuf>,
    /// Folder for the run records (`runs/`), `campaign.json` and the results table; a run
    /// whose record is there already is not flown again.
    #[arg(long, value_name = "DIR", required = true)]
    pub out: Option<PathBuf>,
    /// Fly only runs 0 … N−1.
    #[arg(long, value_name = "N")]
    pub limit: Option<u64>,
    /// Fly only the runs k with k mod N = I, I from 0 (SLURM_ARRAY_TASK_ID from 0,
    /// JOB_COMPLETION_INDEX); of the --limit runs when both are given.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Runs flown at once (default: one per core).
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard folders, each written by `seahelm campaign` for the same campaign.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Folder for the merged records and table (may be one of the shard folders).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// The campaign file.
    pub campaign: PathBuf,
    /// The run's index.
    pub index: u64,
    /// Folder for telemetry.mcap, telemetry.csv and summary.json (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Telemetry record period, seconds of mission time.
    #[arg(long = "telemetry-period", value_name = "S", default_value_t = 1.0)]
    pub telemetry_period_s: f64,
}

/// The arguments of the hidden child subcommand.
#[derive(Debug, clap::Args)]
pub struct ChildArgs {
    pub campaign: PathBuf,
    #[arg(long)]
    pub index: u64,
    /// Where to write the run's summary (JSON).
    #[arg(long, value_name = "FILE")]
    pub summary: PathBuf,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    match &args.command {
        Some(Sub::Merge(m)) => merge(cli, m),
        Some(Sub::Replay(r)) => replay(cli, r),
        Some(Sub::Jobs(j)) => jobs(j),
        None => match (&args.fly.campaign, &args.fly.out) {
            (Some(file), Some(out)) => fly(cli, &args.fly, file, out, &cli.plugin_path),
            // clap requires both without a subcommand.
            _ => Status::BadInput,
        },
    }
}

fn load(file: &Path) -> Result<Campaign, Status> {
    Campaign::load(file).map_err(|e| {
        eprint!("{}", e.render_styled(super::colour_on_stderr()));
        Status::BadInput
    })
}

/// `DIR/campaign.json`: written on the first run into a folder, compared on every later one.
fn claim(c: &Campaign, out: &Path) -> Result<(), Status> {
    let mine = CampaignRecord::of(c).map_err(|e| {
        eprintln!("error: {e}");
        Status::BadInput
    })?;
    match CampaignRecord::read(out) {
        Err(e) => {
            eprintln!("error: {e}");
            Err(Status::BadInput)
        }
        Ok(Some(theirs)) if !theirs.same_campaign(&mine) => {
            eprintln!(
                "error: --out {}: holds the runs of another campaign ({}, sha256 {}); this is {} \
                 (sha256 {}). Use another folder, or remove that one.",
                out.display(),
                theirs.file,
                &theirs.sha256[..12.min(theirs.sha256.len())],
                mine.file,
                &mine.sha256[..12.min(mine.sha256.len())]
            );
            Err(Status::BadInput)
        }
        Ok(Some(_)) => Ok(()),
        Ok(None) => mine.write(out).map_err(|e| {
            eprintln!(
                "error: cannot write {}: {e}",
                out.join(record::CAMPAIGN_JSON).display()
            );
            Status::BadInput
        }),
    }
}

/// Writes the results table and the report of the records in `out`, of the campaign in
/// `file` (as the user named it: the report's replay commands use it) with `runs` runs.
fn write_table(file: &str, runs: u64, parameters: &[String], out: &Path) -> Result<usize, String> {
    let records = record::read_all(out)?;
    let t = Table::new(parameters, &records)?;
    t.write(out)?;
    let report = out.join(crate::campaign::report::REPORT);
    std::fs::write(
        &report,
        crate::campaign::report::html(file, runs, parameters, &records),
    )
    .map_err(|e| format!("{}: {e}", report.display()))?;
    Ok(t.rows())
}

/// Flies the campaign in `file` into `out`, each run's child searching `plugin_path` (the
/// `--plugin-path` folders) for plugins.
pub fn fly(cli: &Cli, args: &FlyArgs, file: &Path, out: &Path, plugin_path: &[PathBuf]) -> Status {
    let c = match load(file) {
        Ok(c) => c,
        Err(s) => return s,
    };
    if args.jobs == Some(0) {
        eprintln!("error: --jobs must be at least 1");
        return Status::BadInput;
    }
    // The folder's lock: one campaign process writes into a folder at a time.
    let dir = match crate::run::OutputDir::open(out) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return Status::BadInput;
        }
    };
    if let Err(s) = claim(&c, dir.path()) {
        return s;
    }
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error: cannot find this program's file to start the runs: {e}");
            return Status::Failed;
        }
    };
    let selected = runner::selected(c.runs, args.limit, args.shard);
    let pending = runner::pending(out, &selected);
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let quiet = cli.quiet;
    if !quiet {
        eprintln!(
            "campaign {}: {} runs selected, {} with a record already, {} to fly on {jobs} jobs",
            c.spec.mission.value,
            selected.len(),
            selected.len() - pending.len(),
            pending.len()
        );
    }
    catch_interrupts();
    let command = |index: u64, summary: &Path| {
        let mut cmd = Command::new(&exe);
        for p in plugin_path {
            cmd.arg("--plugin-path").arg(p);
        }
        cmd.arg(CHILD)
            .arg(file)
            .arg("--index")
            .arg(index.to_string())
            .arg("--summary")
            .arg(summary);
        cmd
    };
    let variant = |index: u64| c.variant(index);
    let job = Job {
        out,
        timeout: Duration::from_secs_f64(c.timeout_s),
        command: &command,
        variant: &variant,
        stop: &INTERRUPTED,
    };
    let progress = Progress::default();
    let total = pending.len() as u64;
    let started = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let every = (total / 20).max(1);
    let on_done = |_: &RunRecord| {
        if quiet {
            return;
        }
        let done = progress.done.load(Ordering::Relaxed);
        if !terminal && done % every != 0 && done != total {
            return;
        }
        let t = started.elapsed().as_secs_f64();
        let eta = if done > 0 {
            t / done as f64 * (total - done.min(total)) as f64
        } else {
            0.0
        };
        let line = format!(
            "campaign: {done}/{total} runs, {} crashed, {} timed out, {} errors; {t:.0} s, ETA {eta:.0} s",
            progress.crashed.load(Ordering::Relaxed),
            progress.timed_out.load(Ordering::Relaxed),
            progress.errors.load(Ordering::Relaxed),
        );
        if terminal {
            eprint!("\r{line}\x1b[K");
        } else {
            eprintln!("{line}");
        }
    };
    let result = runner::fly_all(&job, &pending, jobs, &progress, &on_done);
    if terminal && !quiet && total > 0 {
        eprintln!();
    }
    let parameters: Vec<String> = c.parameters().iter().map(|s| s.to_string()).collect();
    let rows = match write_table(&file.display().to_string(), c.runs, &parameters, out) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("error: cannot write the results table: {e}");
            return Status::Failed;
        }
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        return Status::Failed;
    }
    let missing = runner::pending(out, &selected).len();
    if !quiet {
        eprintln!(
            "wrote {} and {} ({rows} runs)",
            out.join(crate::campaign::table::CSV).display(),
            out.join(crate::campaign::table::PARQUET).display()
        );
    }
    if missing > 0 {
        eprintln!(
            "interrupted: {missing} of {} selected runs have no record; the same command again \
             flies them",
            selected.len()
        );
        return Status::Failed;
    }
    drop(dir);
    Status::Success
}

/// Runs as `a–b` ranges: `3–5, 9`.
fn ranges(indices: &[u64]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < indices.len() {
        let mut j = i;
        while j + 1 < indices.len() && indices[j + 1] == indices[j] + 1 {
            j += 1;
        }
        out.push(if i == j {
            indices[i].to_string()
        } else {
            format!("{}–{}", indices[i], indices[j])
        });
        i = j + 1;
    }
    out.join(", ")
}

fn merge(_cli: &Cli, args: &MergeArgs) -> Status {
    let mut campaign: Option<(PathBuf, CampaignRecord)> = None;
    let mut all: BTreeMap<u64, (PathBuf, RunRecord)> = BTreeMap::new();
    for d in &args.dirs {
        let rec = match CampaignRecord::read(d) {
            Ok(Some(r)) => r,
            Ok(None) => {
                eprintln!(
                    "error: {}: no {}; not a campaign folder",
                    d.display(),
                    record::CAMPAIGN_JSON
                );
                return Status::BadInput;
            }
            Err(e) => {
                eprintln!("error: {e}");
                return Status::BadInput;
            }
        };
        match &campaign {
            Some((first, c)) if !c.same_campaign(&rec) => {
                eprintln!(
                    "error: {} and {} hold runs of different campaigns ({} and {})",
                    first.display(),
                    d.display(),
                    c.file,
                    rec.file
                );
                return Status::BadInput;
            }
            Some(_) => {}
            None => campaign = Some((d.clone(), rec)),
        }
        let records = match record::read_all(d) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return Status::BadInput;
            }
        };
        for (i, r) in records {
            if let Some((other, prev)) = all.get(&i) {
                if prev.content() != r.content() {
                    eprintln!(
                        "error: run {i} is in {} and {} with different results",
                        other.display(),
                        d.display()
                    );
                    return Status::BadInput;
                }
                continue;
            }
            all.insert(i, (d.clone(), r));
        }
    }
    let Some((_, c)) = campaign else {
        return Status::BadInput;
    };
    let dir = match crate::run::OutputDir::open(&args.out) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return Status::BadInput;
        }
    };
    let out = dir.path();
    if let Ok(Some(theirs)) = CampaignRecord::read(out) {
        if !theirs.same_campaign(&c) {
            eprintln!(
                "error: --out {}: holds the runs of another campaign ({})",
                out.display(),
                theirs.file
            );
            return Status::BadInput;
        }
    }
    let written = c
        .write(out)
        .and_then(|()| std::fs::create_dir_all(record::runs_dir(out)))
        .and_then(|()| {
            all.values()
                .filter(|(_, r)| !record::record_path(out, r.index).exists())
                .try_for_each(|(_, r)| record::write(out, r))
        });
    if let Err(e) = written {
        eprintln!("error: cannot write into {}: {e}", out.display());
        return Status::Failed;
    }
    let rows = match write_table(&c.file, c.runs, &c.parameters, out) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("error: cannot write the results table: {e}");
            return Status::Failed;
        }
    };
    eprintln!(
        "merged {} folders: {rows} of {} runs; wrote {}",
        args.dirs.len(),
        c.runs,
        out.join(crate::campaign::table::PARQUET).display()
    );
    let missing: Vec<u64> = (0..c.runs).filter(|i| !all.contains_key(i)).collect();
    if !missing.is_empty() {
        eprintln!(
            "warning: {} of {} runs are in none of the folders: {}",
            missing.len(),
            c.runs,
            ranges(&missing)
        );
        return Status::Failed;
    }
    Status::Success
}

/// The options of one run of `campaign` (its seed and mission path; no output).
fn options(cli: &Cli, c: &Campaign, seed: u64) -> RunOptions {
    RunOptions {
        mission: c.mission.clone(),
        vehicle: c.vehicle.clone(),
        vehicle_dirs: Vec::new(),
        out: None,
        seed,
        plugin_path: cli.plugin_path.clone(),
        placement: None,
        live: None,
        pace: None,
        overrun_factor: None,
        telemetry_period_s: 1.0,
        progress: false,
        simulated: true,
        interrupt: None,
    }
}

fn print_run_error(c: &Campaign, e: crate::run::RunError) {
    match e {
        crate::run::RunError::Preflight(errors) => super::check::print_errors(&c.mission, &errors),
        crate::run::RunError::Mission(e) => super::check::print_errors(&c.mission, &[e]),
        e => eprintln!("error: {e}"),
    }
}

fn replay(cli: &Cli, args: &ReplayArgs) -> Status {
    if !(args.telemetry_period_s.is_finite() && args.telemetry_period_s > 0.0) {
        eprintln!("error: --telemetry-period must be a positive number of seconds");
        return Status::BadInput;
    }
    let c = match load(&args.campaign) {
        Ok(c) => c,
        Err(s) => return s,
    };
    if args.index >= c.runs {
        eprintln!(
            "error: the campaign has runs 0…{}, not {}",
            c.runs - 1,
            args.index
        );
        return Status::BadInput;
    }
    let (mission, vehicle, seed) = match crate::run::variant(&c, args.index) {
        Ok(v) => v,
        Err(errors) => {
            super::check::print_errors(&c.mission, &errors);
            return Status::BadInput;
        }
    };
    let opts = RunOptions {
        out: Some(args.out.clone()),
        telemetry_period_s: args.telemetry_period_s,
        progress: std::io::stderr().is_terminal() && !cli.quiet,
        ..options(cli, &c, seed)
    };
    match crate::run::run_loaded(&opts, mission, vehicle) {
        Ok(s) => {
            super::print_stdout(&format!(
                "run {} ({}, seed {seed}): {} after {:.0} s simulated; wrote {}",
                args.index,
                c.spec.mission.value,
                s.outcome,
                s.sim_time_s,
                args.out.join("summary.json").display()
            ));
            if s.outcome == "completed" {
                Status::Success
            } else {
                Status::Failed
            }
        }
        Err(e) => {
            print_run_error(&c, e);
            Status::BadInput
        }
    }
}

/// The child of one run: the variant built from the campaign file, flown without telemetry,
/// its summary written (atomically) where the campaign asked. Exit 0 when flown, whatever the
/// outcome; 2 when the variant or the run's set-up is refused.
pub fn child(cli: &Cli, args: &ChildArgs) -> Status {
    let c = match Campaign::read(&args.campaign) {
        Ok(c) => c,
        Err(e) => {
            eprint!("{}", e.render());
            return Status::BadInput;
        }
    };
    let (mission, vehicle, seed) = match crate::run::variant(&c, args.index) {
        Ok(v) => v,
        Err(errors) => {
            super::check::print_errors(&c.mission, &errors);
            return Status::BadInput;
        }
    };
    match crate::run::run_loaded(&options(cli, &c, seed), mission, vehicle) {
        Ok(s) => {
            let text = match serde_json::to_string_pretty(&s) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("error: cannot format the summary: {e}");
                    return Status::Failed;
                }
            };
            match record::write_atomic(&args.summary, text.as_bytes()) {
                Ok(()) => Status::Success,
                Err(e) => {
                    eprintln!("error: cannot write {}: {e}", args.summary.display());
                    Status::Failed
                }
            }
        }
        Err(e) => {
            print_run_error(&c, e);
            Status::BadInput
        }
    }
}

/// The default job name: the campaign file's stem in lower case, other characters as `-`.
fn job_name(campaign: &Path) -> String {
    let stem = campaign
        .file_stem()
        .map(|s| s.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_lowercase() || c.is_ascii_digit() {
                c
            } else {
                '-'
            }
        })
        .collect();
    let name = name.trim_matches('-').to_string();
    if name.is_empty() {
        "campaign".to_string()
    } else {
        name
    }
}

/// `seahelm campaign jobs`: checks the campaign, writes the scheduler's job files into
/// `--dir` and prints (stdout) how to submit them.
fn jobs(args: &JobsArgs) -> Status {
    use super::campaign_jobs as cj;
    if let Err(s) = load(&args.campaign) {
        return s;
    }
    let name = args
        .name
        .clone()
        .unwrap_or_else(|| job_name(&args.campaign));
    let write = |file: &Path, text: &str| -> Result<(), Status> {
        std::fs::create_dir_all(&args.dir)
            .and_then(|()| std::fs::write(file, text))
            .map_err(|e| {
                eprintln!("error: cannot write {}: {e}", file.display());
                Status::BadInput
            })
    };
    let refused = |e: cj::JobError| {
        eprintln!("error: {e}");
        Status::BadInput
    };
    if args.slurm {
        // The tasks run on other machines of a shared file system: absolute paths.
        let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let campaign = absolute(&args.campaign);
        let out = absolute(&args.out);
        let seahelm = match &args.seahelm {
            Some(p) => absolute(p),
            None => std::env::current_exe().unwrap_or_else(|_| PathBuf::from("seahelm")),
        };
        let c = cj::ShardedCampaign {
            campaign: &campaign,
            out: &out,
            tasks: args.tasks,
            seahelm: &seahelm,
            limit: args.limit,
            job_name: &name,
        };
        let o = cj::SlurmOptions {
            cpus_per_task: args.cpus,
            partition: args.partition.clone(),
        };
        let (array, merge) = match cj::slurm_script(&c, &o)
            .and_then(|a| cj::slurm_merge_script(&c).map(|m| (a, m)))
        {
            Ok(x) => x,
            Err(e) => return refused(e),
        };
        let array_file = args.dir.join(format!("{name}.sbatch"));
        let merge_file = args.dir.join(format!("{name}-merge.sbatch"));
        if let Err(s) = write(&array_file, &array).and_then(|()| write(&merge_file, &merge)) {
            return s;
        }
        super::print_stdout(&cj::slurm_submit_hint(&out, &array_file, &merge_file));
    } else {
        let seahelm = args
            .seahelm
            .clone()
            .unwrap_or_else(|| PathBuf::from("seahelm"));
        let c = cj::ShardedCampaign {
            campaign: &args.campaign,
            out: &args.out,
            tasks: args.tasks,
            seahelm: &seahelm,
            limit: args.limit,
            job_name: &name,
        };
        let mut o = cj::KubernetesOptions::new(&args.claim);
        o.cpus = args.cpus;
        o.memory = args.memory.clone();
        if let Some(i) = &args.image {
            o.image = i.clone();
        }
        let yaml = match cj::kubernetes_job_yaml(&c, &o) {
            Ok(y) => y,
            Err(e) => return refused(e),
        };
        let file = args.dir.join(format!("{name}.yaml"));
        if let Err(s) = write(&file, &yaml) {
            return s;
        }
        super::print_stdout(&format!(
            "kubectl apply -f {}",
            cj::shell_quote(&file.to_string_lossy())
        ));
    }
    Status::Success
}
