//! A campaign's Slurm job array (docs/CLUSTER.md) on a real single-node Slurm that each test
//! starts and stops itself (tests/tests/slurm_support): first a hand-written array, then the
//! generated array and merge scripts, then a whole campaign merged and compared with a local
//! run of the same campaign.
//!
//! Slurm and munge must be installed (`apt-get install -y slurm-wlm munge`; .ci/run does it)
//! and the tests run as root; otherwise they fail and say so.

mod common;
mod slurm_support;

use seahelm::cli::campaign_jobs::{
    slurm_merge_script, slurm_script, ShardedCampaign, SlurmOptions,
};
use slurm_support::{read, Cluster, TaskState};
use std::ffi::OsStr;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::sync::Mutex;

/// One cluster at a time: each test starts its own, and two would only compete for the CPUs.
static ONE_CLUSTER: Mutex<()> = Mutex::new(());

fn completed(tasks: u32) -> Vec<TaskState> {
    (0..tasks)
        .map(|task| TaskState {
            task,
            state: "COMPLETED".to_string(),
            exit_code: "0:0".to_string(),
        })
        .collect()
}

fn write_script(path: &Path, text: &str) {
    std::fs::write(path, text).expect("the script is written");
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).expect("chmod");
}

#[test]
fn a_four_task_array_runs_every_task_once() {
    let _one = ONE_CLUSTER.lock().unwrap_or_else(|p| p.into_inner());
    let cluster = Cluster::start();
    // The controller and the node listen on loopback only, nowhere else.
    let mut expected: Vec<String> = cluster
        .ports()
        .iter()
        .map(|p| format!("127.0.0.1:{p}"))
        .collect();
    expected.sort();
    assert_eq!(
        cluster.listening_addresses(),
        expected,
        "{}",
        cluster.logs()
    );
    let out = cluster.dir().join("out dir");
    std::fs::create_dir(&out).expect("out folder");
    let script = cluster.dir().join("array.sh");
    write_script(
        &script,
        "#!/bin/bash\n\
         #SBATCH --array=0-3\n\
         #SBATCH --output=/dev/null\n\
         echo \"$SLURM_ARRAY_TASK_ID\" > \"$1/task-$SLURM_ARRAY_TASK_ID\"\n",
    );
    let (id, sbatch) = cluster.sbatch_wait(&[script.as_os_str(), out.as_os_str()]);
    assert!(
        sbatch.status.success(),
        "sbatch --wait: {}\n{}",
        String::from_utf8_lossy(&sbatch.stderr),
        cluster.logs()
    );
    assert_eq!(cluster.array_tasks(id), completed(4), "{}", cluster.logs());
    for task in 0..4 {
        let text = read(&cluster, &out.join(format!("task-{task}")));
        assert_eq!(text.trim(), task.to_string());
    }
    let written = std::fs::read_dir(&out).expect("out folder").count();
    assert_eq!(written, 4, "one file per task, no more");
}

/// The words `path` holds, NUL-separated as `printf '%s\0'` writes them.
fn words(cluster: &Cluster, path: &Path) -> Vec<String> {
    read(cluster, path)
        .split_terminator('\0')
        .map(str::to_string)
        .collect()
}

/// The generated scripts under sbatch and bash, with paths full of spaces and quotes. In place
/// of `seahelm` (whose `campaign` subcommand the next test runs), a program that writes down
/// the arguments each task gave it, so the test sees exactly what each task ran.
#[test]
fn generated_scripts_run_each_shard_then_the_merge() {
    let _one = ONE_CLUSTER.lock().unwrap_or_else(|p| p.into_inner());
    let cluster = Cluster::start();
    let bin = cluster.dir().join("bin dir 'q'");
    let out = cluster.dir().join("runs of \"survey\" it's");
    let campaign = cluster.dir().join("my campaign.yaml");
    std::fs::create_dir(&bin).expect("bin folder");
    std::fs::create_dir(&out).expect("out folder");
    let recorder = bin.join("seahelm");
    write_script(
        &recorder,
        "#!/bin/bash\n\
         printf '%s\\0' \"$@\" > \"$(dirname \"$0\")/argv-${SLURM_ARRAY_TASK_ID:-merge}\"\n",
    );
    let c = ShardedCampaign {
        campaign: &campaign,
        out: &out,
        tasks: 4,
        seahelm: &recorder,
        limit: Some(8),
        job_name: "survey it's",
    };
    let array = cluster.dir().join("array.sh");
    let merge = cluster.dir().join("merge.sh");
    write_script(
        &array,
        &slurm_script(&c, &SlurmOptions::default()).expect("script"),
    );
    write_script(&merge, &slurm_merge_script(&c).expect("merge script"));

    let (id, sbatch) = cluster.sbatch_wait(&[array.as_os_str()]);
    assert!(
        sbatch.status.success(),
        "sbatch --wait: {}\n{}",
        String::from_utf8_lossy(&sbatch.stderr),
        cluster.logs()
    );
    assert_eq!(cluster.array_tasks(id), completed(4), "{}", cluster.logs());
    let path = |p: &Path| p.to_str().expect("utf-8").to_string();
    for task in 0..4 {
        assert_eq!(
            words(&cluster, &bin.join(format!("argv-{task}"))),
            [
                "campaign".to_string(),
                path(&campaign),
                "--out".to_string(),
                path(&out.join(format!("shard-{task}"))),
                "--shard".to_string(),
                format!("{task}/4"),
                "--limit".to_string(),
                "8".to_string(),
                "--jobs".to_string(),
                "1".to_string(),
            ],
            "task {task}"
        );
        // Each task's log went to the folder with the awkward name, named by job and task.
        let log = out.join(format!("slurm-{id}_{task}.out"));
        assert!(
            log.is_file(),
            "{} is missing\n{}",
            log.display(),
            cluster.logs()
        );
    }

    let dependency = format!("--dependency=afterok:{id}");
    let (merge_id, sbatch) = cluster.sbatch_wait(&[OsStr::new(&dependency), merge.as_os_str()]);
    assert!(
        sbatch.status.success(),
        "the merge job: {}\n{}",
        String::from_utf8_lossy(&sbatch.stderr),
        cluster.logs()
    );
    let mut expected = vec!["campaign".to_string(), "merge".to_string()];
    expected.extend((0..4).map(|t| path(&out.join(format!("shard-{t}")))));
    expected.extend(["--out".to_string(), path(&out.join("merged"))]);
    assert_eq!(words(&cluster, &bin.join("argv-merge")), expected);
    assert!(out.join(format!("slurm-merge-{merge_id}.out")).is_file());
}

/// The whole path a user takes: tests/campaigns/small.yaml (8 runs) flown locally, then
/// `seahelm campaign jobs --slurm` writes the 4-task array and its merge job, the cluster runs
/// them, and the merged table must equal the local one, wall times aside.
#[test]
fn a_campaign_over_slurm_merges_to_the_local_table() {
    let _one = ONE_CLUSTER.lock().unwrap_or_else(|p| p.into_inner());
    let campaign = common::root().join("tests/campaigns/small.yaml");
    let work = tempfile::tempdir().expect("a temp folder");
    let local = work.path().join("local");
    let run = common::seahelm_cmd(&[
        "campaign",
        campaign.to_str().expect("utf-8"),
        "--out",
        local.to_str().expect("utf-8"),
    ])
    .output()
    .expect("seahelm runs");
    assert!(
        run.status.success(),
        "the local campaign: {}",
        common::stderr(&run)
    );

    let cluster = Cluster::start();
    let out = work.path().join("cluster out");
    std::fs::create_dir(&out).expect("out folder");
    let jobs = common::seahelm_cmd(&[
        "campaign",
        "jobs",
        campaign.to_str().expect("utf-8"),
        "--slurm",
        "--tasks",
        "4",
        "--out",
        out.to_str().expect("utf-8"),
        "--name",
        "small-campaign",
        "--dir",
        work.path().to_str().expect("utf-8"),
    ])
    .output()
    .expect("seahelm runs");
    assert!(
        jobs.status.success(),
        "campaign jobs: {}",
        common::stderr(&jobs)
    );
    assert!(
        common::stdout(&jobs).contains("--dependency=afterok:"),
        "the submit hint: {}",
        common::stdout(&jobs)
    );
    let array = work.path().join("small-campaign.sbatch");
    let merge = work.path().join("small-campaign-merge.sbatch");
    let (id, sbatch) = cluster.sbatch_wait(&[array.as_os_str()]);
    let task_logs = || {
        (0..4)
            .map(|t| {
                let p = out.join(format!("slurm-{id}_{t}.out"));
                format!(
                    "--- task {t} ---\n{}",
                    std::fs::read_to_string(p).unwrap_or_default()
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert!(
        sbatch.status.success(),
        "the array job failed:\n{}\n{}",
        task_logs(),
        cluster.logs()
    );
    assert_eq!(cluster.array_tasks(id), completed(4), "{}", task_logs());
    let dependency = format!("--dependency=afterok:{id}");
    let (merge_id, sbatch) = cluster.sbatch_wait(&[OsStr::new(&dependency), merge.as_os_str()]);
    let merge_log = out.join(format!("slurm-merge-{merge_id}.out"));
    assert!(
        sbatch.status.success(),
        "the merge job failed:\n{}",
        std::fs::read_to_string(&merge_log).unwrap_or_default()
    );
    // 8 runs split 2 per shard: every shard wrote its own.
    for t in 0..4 {
        let runs = std::fs::read_dir(out.join(format!("shard-{t}/runs")))
            .map(|d| {
                d.filter_map(Result::ok)
                    .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
                    .count()
            })
            .unwrap_or(0);
        assert_eq!(runs, 2, "shard {t} holds {runs} runs, not 2");
    }
    let merged = without_wall_time(&read(&cluster, &out.join("merged/results.csv")));
    let whole = without_wall_time(&read(&cluster, &local.join("results.csv")));
    assert_eq!(merged.len(), 9, "a header and 8 runs: {merged:?}");
    assert_eq!(
        merged, whole,
        "the merged table differs from the local run's"
    );
    assert!(out.join("merged/results.parquet").is_file());
}

/// The rows of a results table (header first) without its `wall_time_s` column, the one
/// column that depends on the machine (docs/CAMPAIGNS.md).
fn without_wall_time(csv_text: &str) -> Vec<Vec<String>> {
    let mut rows: Vec<Vec<String>> = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(csv_text.as_bytes())
        .records()
        .map(|r| r.expect("a CSV row").iter().map(str::to_string).collect())
        .collect();
    let col = rows
        .first()
        .and_then(|h| h.iter().position(|c| c == "wall_time_s"))
        .unwrap_or_else(|| panic!("the table has no wall_time_s column: {rows:?}"));
    for row in &mut rows {
        row.remove(col);
    }
    rows
}
