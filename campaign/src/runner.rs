//! Flying a campaign's runs: each in a child process, `jobs` of them at once on a
//! work-stealing pool (rayon), each recorded as soon as it ends.
//!
//! A child that dies of a signal or panics is `crashed`, one still running at the campaign's
//! `timeout_s` is killed and `timed_out`; either way the record keeps its exit status and the
//! end of its stderr, and the campaign goes on. The children die with the campaign: each asks
//! the kernel for SIGKILL when the thread that started it ends (`PR_SET_PDEATHSIG`), so a
//! campaign killed outright leaves no run flying, and a run it had not recorded is flown
//! again on resume.

use crate::record::{self, outcome, RunRecord};
use crate::variant::Variant;
use rayon::prelude::*;
use std::io::Read;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// `--shard I/N`: this process flies the runs k with k mod N = I (0 ≤ I < N).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}` is not a shard: expected I/N with 0 ≤ I < N, e.g. 0/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(format!(
                "shard {index}/{count}: the index must be in 0…{} (0-based, like \
                 SLURM_ARRAY_TASK_ID from 0 and JOB_COMPLETION_INDEX)",
                count.saturating_sub(1)
            ));
        }
        Ok(Shard { index, count })
    }
}

/// The runs a process flies: 0 … min(runs, limit) − 1, those of its shard.
pub fn selected(runs: u64, limit: Option<u64>, shard: Option<Shard>) -> Vec<u64> {
    let n = limit.map_or(runs, |l| l.min(runs));
    (0..n)
        .filter(|k| shard.is_none_or(|s| k % s.count == s.index))
        .collect()
}

/// How a child ended.
#[derive(Debug)]
pub enum End {
    Exited(ExitStatus),
    /// Killed at the time limit.
    TimedOut,
    /// Killed because the campaign is stopping; nothing is recorded.
    Stopped,
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGKILL => "SIGKILL",
        libc::SIGBUS => "SIGBUS",
        libc::SIGFPE => "SIGFPE",
        libc::SIGILL => "SIGILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        _ => "",
    }
}

/// `exit N` or `signal N (NAME)`.
pub fn describe(status: ExitStatus) -> String {
    match (status.code(), status.signal()) {
        (Some(c), _) => format!("exit {c}"),
        (None, Some(s)) => match signal_name(s) {
            "" => format!("signal {s}"),
            n => format!("signal {s} ({n})"),
        },
        _ => "unknown".into(),
    }
}

/// Waits for `child` until it exits, `timeout` passes (then kills it) or `stop` is set (then
/// kills it). Blocks on the child's pidfd where the kernel has them, so the end of a run is
/// seen at once; else polls.
pub fn wait(child: &mut Child, timeout: Duration, stop: &AtomicBool) -> std::io::Result<End> {
    let deadline = Instant::now() + timeout;
    // SAFETY: pidfd_open takes a pid and flags and returns a new descriptor or -1; the child
    // has not been reaped, so the pid is still its own.
    let pidfd = unsafe { libc::syscall(libc::SYS_pidfd_open, child.id() as libc::pid_t, 0) };
    let pidfd = (pidfd >= 0).then_some(pidfd as libc::c_int);
    let mut nap = Duration::from_millis(1);
    let end = loop {
        if let Some(status) = child.try_wait()? {
            break End::Exited(status);
        }
        let now = Instant::now();
        if now >= deadline {
            break End::TimedOut;
        }
        if stop.load(Ordering::Relaxed) {
            break End::Stopped;
        }
        // At most 100 ms between looks at `stop`.
        let left = (deadline - now).min(Duration::from_millis(100));
        match pidfd {
            Some(fd) => {
                let mut p = libc::pollfd {
                    fd,
                    events: libc::POLLIN,
                    revents: 0,
                };
                let ms = left.as_millis().clamp(1, 100) as libc::c_int;
                // SAFETY: one pollfd that lives across the call.
                unsafe { libc::poll(&mut p, 1, ms) };
            }
            None => {
                std::thread::sleep(nap.min(left));
                nap = (nap * 2).min(Duration::from_millis(20));
            }
        }
    };
    if let Some(fd) = pidfd {
        // SAFETY: closes the descriptor opened above, once.
        unsafe { libc::close(fd) };
    }
    if !matches!(end, End::Exited(_)) {
        let _ = child.kill();
        let _ = child.wait();
    }
    Ok(end)
}

/// Starts `cmd` as a run's child: no stdin, stdout discarded, stderr into `stderr`, and
/// SIGKILL when the starting thread ends.
pub fn spawn(mut cmd: Command, stderr: &Path) -> std::io::Result<Child> {
    let err = std::fs::File::create(stderr)?;
    let parent = std::process::id() as libc::pid_t;
    cmd.stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::from(err));
    // SAFETY: between fork and exec only async-signal-safe calls: prctl, getppid, _exit.
    unsafe {
        cmd.pre_exec(move || {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
            // The parent died before the request took effect.
            if libc::getppid() != parent {
                libc::_exit(1);
            }
            Ok(())
        });
    }
    cmd.spawn()
}

/// What the pool needs to fly run `index` in a child.
pub struct Job<'a> {
    /// The output folder (records in `runs/`).
    pub out: &'a Path,
    pub timeout: Duration,
    /// The command of run `index`'s child, which writes its summary JSON to the path given.
    pub command: &'a (dyn Fn(u64, &Path) -> Command + Sync),
    /// Run `index`'s variant (for its record).
    pub variant: &'a (dyn Fn(u64) -> Variant + Sync),
    /// Set to stop: no new run starts, running ones are killed and not recorded.
    pub stop: &'a AtomicBool,
}

/// Flies one run and returns its record, or `None` when the campaign stopped it.
pub fn fly_one(job: &Job, index: u64) -> Result<Option<RunRecord>, String> {
    let dir = record::runs_dir(job.out);
    let summary = dir.join(format!(".{index:06}.summary.json"));
    let stderr = dir.join(format!(".{index:06}.stderr"));
    let _ = std::fs::remove_file(&summary);
    let variant = (job.variant)(index);
    let started = Instant::now();
    let cmd = (job.command)(index, &summary);
    let end = match spawn(cmd, &stderr) {
        Ok(mut child) => wait(&mut child, job.timeout, job.stop)
            .map_err(|e| format!("run {index}: cannot wait for its process: {e}"))?,
        Err(e) => {
            let _ = std::fs::remove_file(&stderr);
            return Ok(Some(RunRecord::failed(
                &variant,
                outcome::ERROR,
                Some("not started".into()),
                Some(format!("cannot start the run's process: {e}")),
                started.elapsed().as_secs_f64(),
            )));
        }
    };
    let wall = started.elapsed().as_secs_f64();
    let err_text = {
        let mut s = String::new();
        if let Ok(mut f) = std::fs::File::open(&stderr) {
            let mut bytes = Vec::new();
            let _ = f.read_to_end(&mut bytes);
            s = String::from_utf8_lossy(&bytes).into_owned();
        }
        record::tail(&s)
    };
    let _ = std::fs::remove_file(&stderr);
    let rec = match end {
        End::Stopped => {
            let _ = std::fs::remove_file(&summary);
            return Ok(None);
        }
        // The campaign is stopping (SIGINT reaches the runs of a terminal's process group
        // too): a run that did not finish is flown again on resume, never recorded.
        End::Exited(status) if !status.success() && job.stop.load(Ordering::Relaxed) => {
            let _ = std::fs::remove_file(&summary);
            return Ok(None);
        }
        End::TimedOut => RunRecord::failed(
            &variant,
            outcome::TIMED_OUT,
            Some(format!("killed after {} s", job.timeout.as_secs_f64())),
            Some(err_text),
            wall,
        ),
        End::Exited(status) if status.success() => {
            let parsed = seahelm_input::read_text(&summary, seahelm_input::SUMMARY_JSON)
                .map_err(|e| e.to_string())
                .and_then(|t| {
                    serde_json::from_str::<serde_json::Value>(&t).map_err(|e| e.to_string())
                });
            match parsed {
                Ok(s) => RunRecord::flown(&variant, &s, wall),
                Err(e) => RunRecord::failed(
                    &variant,
                    outcome::ERROR,
                    Some(describe(status)),
                    Some(format!("{err_text}no summary: {e}")),
                    wall,
                ),
            }
        }
        // A signal, or a panic (Rust's exit status 101): the process crashed.
        End::Exited(status) if status.signal().is_some() || status.code() == Some(101) => {
            RunRecord::failed(
                &variant,
                outcome::CRASHED,
                Some(describe(status)),
                Some(err_text),
                wall,
            )
        }
        End::Exited(status) => RunRecord::failed(
            &variant,
            outcome::ERROR,
            Some(describe(status)),
            Some(err_text),
            wall,
        ),
    };
    let _ = std::fs::remove_file(&summary);
    Ok(Some(rec))
}

/// Counts of a pool's progress.
#[derive(Debug, Default)]
pub struct Progress {
    pub done: AtomicU64,
    pub crashed: AtomicU64,
    pub timed_out: AtomicU64,
    pub errors: AtomicU64,
}

/// Flies `indices` on `jobs` threads, each run's record written as it ends; `on_done` is
/// called after each record. Returns the first machinery error (a record that cannot be
/// written), after stopping the other runs.
pub fn fly_all(
    job: &Job,
    indices: &[u64],
    jobs: usize,
    progress: &Progress,
    on_done: &(dyn Fn(&RunRecord) + Sync),
) -> Result<(), String> {
    std::fs::create_dir_all(record::runs_dir(job.out))
        .map_err(|e| format!("{}: {e}", record::runs_dir(job.out).display()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .thread_name(|i| format!("campaign-{i}"))
        .build()
        .map_err(|e| format!("cannot start the pool: {e}"))?;
    let failure: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);
    pool.install(|| {
        // One run per task, so an idle thread steals the next run rather than a block.
        indices.par_iter().with_max_len(1).for_each(|&i| {
            if job.stop.load(Ordering::Relaxed) {
                return;
            }
            let result = fly_one(job, i).and_then(|r| match r {
                None => Ok(()),
                Some(rec) => record::write(job.out, &rec)
                    .map_err(|e| {
                        format!(
                            "cannot write {}: {e}",
                            record::record_path(job.out, i).display()
                        )
                    })
                    .map(|()| {
                        let n = match rec.outcome.as_str() {
                            outcome::CRASHED => Some(&progress.crashed),
                            outcome::TIMED_OUT => Some(&progress.timed_out),
                            outcome::ERROR => Some(&progress.errors),
                            _ => None,
                        };
                        if let Some(n) = n {
                            n.fetch_add(1, Ordering::Relaxed);
                        }
                        progress.done.fetch_add(1, Ordering::Relaxed);
                        on_done(&rec);
                    }),
            });
            if let Err(e) = result {
                job.stop.store(true, Ordering::Relaxed);
                let mut f = failure.lock().unwrap_or_else(|p| p.into_inner());
                f.get_or_insert(e);
            }
        });
    });
    match failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The runs among `indices` that have no record in `out` yet.
pub fn pending(out: &Path, indices: &[u64]) -> Vec<u64> {
    indices
        .iter()
        .copied()
        .filter(|&i| !record::record_path(out, i).exists())
        .collect()
}

/// The path of the child's summary for run `index` (beside the records).
pub fn summary_path(out: &Path, index: u64) -> PathBuf {
    record::runs_dir(out).join(format!(".{index:06}.summary.json"))
}
