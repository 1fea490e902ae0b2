//! A campaign split over a cluster: the Slurm job-array script and the Kubernetes Indexed Job
//! manifest that run `seahelm campaign CAMPAIGN --out OUT/shard-I --shard I/N`, one shard per
//! task, and the Slurm script of the merge that follows (docs/CLUSTER.md).
//!
//! Pure functions of their arguments: they write no file and read no environment. Task `I` of
//! `N` (0-based) runs the campaign's runs `k` with `k mod N == I` and writes its own folder
//! `OUT/shard-I`; `seahelm campaign merge OUT/shard-0 … OUT/shard-(N-1) --out OUT/merged`
//! makes the table of the whole campaign once every task has succeeded.
//!
//! Paths are written as given: a relative one is resolved by the task against the folder
//! `sbatch` was run in (Slurm) or against the volume's mount point (Kubernetes).

use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

/// Kubernetes caps the completions of an Indexed Job at 10^5.
pub const KUBERNETES_MAX_COMPLETIONS: u32 = 100_000;

/// What every generator needs: the campaign, where its shards go and how it is split.
#[derive(Debug, Clone, Copy)]
pub struct ShardedCampaign<'a> {
    /// The campaign file, as the task sees it.
    pub campaign: &'a Path,
    /// The output folder: task `I` writes `OUT/shard-I`.
    pub out: &'a Path,
    /// Number of tasks `N` (at least 1).
    pub tasks: u32,
    /// The `seahelm` binary, as the task sees it.
    pub seahelm: &'a Path,
    /// `--limit`: only the first L runs of the campaign, split over the tasks.
    pub limit: Option<u64>,
    /// The job's name (Slurm `--job-name`, Kubernetes `metadata.name`).
    pub job_name: &'a str,
}

/// Slurm settings of the array job.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmOptions {
    /// `--cpus-per-task`, passed on to `seahelm campaign --jobs` (at least 1).
    pub cpus_per_task: u32,
    /// `--partition`, or the cluster's default partition.
    pub partition: Option<String>,
}

impl Default for SlurmOptions {
    fn default() -> Self {
        SlurmOptions {
            cpus_per_task: 1,
            partition: None,
        }
    }
}

/// Kubernetes settings of the Indexed Job.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KubernetesOptions {
    /// Container image holding `seahelm` and its plugins; default `seahelm:VERSION`.
    pub image: String,
    /// Pods running at once; default all of them (`completions`).
    pub parallelism: Option<u32>,
    /// Failed pods retried before the whole Job fails.
    pub backoff_limit: u32,
    /// Whole CPUs requested per pod, passed on to `seahelm campaign --jobs` (at least 1).
    pub cpus: u32,
    /// Memory requested per pod, a Kubernetes quantity such as `512Mi` or `2Gi`.
    pub memory: String,
    /// The PersistentVolumeClaim holding the campaign, its missions and the output folder.
    pub claim: String,
    /// Where the claim is mounted in the container; campaign and output paths are relative
    /// to it.
    pub mount: String,
}

impl KubernetesOptions {
    /// The defaults for a claim: image `seahelm:VERSION`, all pods at once, 3 retries, 1 CPU,
    /// 1 GiB, mounted at `/data`.
    pub fn new(claim: &str) -> Self {
        KubernetesOptions {
            image: default_image(),
            parallelism: None,
            backoff_limit: 3,
            cpus: 1,
            memory: "1Gi".to_string(),
            claim: claim.to_string(),
            mount: "/data".to_string(),
        }
    }
}

/// `seahelm:VERSION`, the image tag the manifest names unless told otherwise.
pub fn default_image() -> String {
    format!("seahelm:{}", env!("CARGO_PKG_VERSION"))
}

/// Why a job could not be generated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum JobError {
    #[error("the number of tasks must be at least 1")]
    NoTasks,
    #[error("{what} must be at least 1")]
    Zero { what: &'static str },
    #[error("a Kubernetes Indexed Job has at most {max} completions, not {tasks}")]
    TooManyTasks { tasks: u32, max: u32 },
    #[error("{what} `{path}` is not UTF-8")]
    NotUtf8 { what: &'static str, path: String },
    #[error("{what} `{text}` holds a line break, which a job script cannot carry")]
    LineBreak { what: &'static str, text: String },
    #[error(
        "{what} `{text}` holds a backslash: Slurm then ignores the %A/%a of the log file name \
         and every task would write one log"
    )]
    Backslash { what: &'static str, text: String },
    #[error(
        "job name `{name}` is not a Kubernetes name: lowercase letters, digits and `-`, \
         starting and ending with a letter or digit, at most {max} characters with {tasks} tasks \
         (the pod host name `NAME-INDEX` must fit in 63)"
    )]
    KubernetesName {
        name: String,
        tasks: u32,
        max: usize,
    },
    #[error("{what} `{path}` must be relative to the volume's mount point, not absolute")]
    AbsoluteOnVolume { what: &'static str, path: String },
    #[error("mount point `{0}` must be an absolute path in the container")]
    RelativeMount(String),
    #[error("memory `{0}` is not a Kubernetes quantity (e.g. 512Mi, 2Gi, 1500M)")]
    Quantity(String),
    #[error("image `{0}` is empty or holds white space")]
    Image(String),
    #[error("claim `{0}` is not a Kubernetes name (lowercase letters, digits, `-` and `.`)")]
    Claim(String),
}

/// `text` quoted for a POSIX shell: unchanged when it holds only characters no shell treats
/// specially, otherwise in single quotes, each `'` written as `'\''`.
pub fn shell_quote(text: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "_@%+=:,./-".contains(c);
    if !text.is_empty() && text.chars().all(plain) {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}

/// The value of a `#SBATCH` option: sbatch reads `"…"` as one argument and `\` as an escape of
/// the next character (it does not run a shell on these lines).
fn sbatch_quote(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

fn utf8<'p>(what: &'static str, path: &'p Path) -> Result<&'p str, JobError> {
    path.to_str().ok_or_else(|| JobError::NotUtf8 {
        what,
        path: path.display().to_string(),
    })
}

fn one_line<'t>(what: &'static str, text: &'t str) -> Result<&'t str, JobError> {
    if text.contains(['\n', '\r']) {
        return Err(JobError::LineBreak {
            what,
            text: text.to_string(),
        });
    }
    Ok(text)
}

fn check_tasks(c: &ShardedCampaign) -> Result<(), JobError> {
    if c.tasks == 0 {
        return Err(JobError::NoTasks);
    }
    Ok(())
}

/// `OUT/shard-I` as a shell word, with `I` the shell expression `index` (e.g. `"$task"`).
fn shell_shard_dir(out: &str, index: &str) -> String {
    format!("{}{index}", shell_quote(&format!("{out}/shard-")))
}

/// The output folder, the binary and the job name of a Slurm job, checked: a task count of
/// at least 1, UTF-8 and one line each, no backslash in the output folder.
fn slurm_names<'a>(c: &ShardedCampaign<'a>) -> Result<(&'a str, &'a str, &'a str), JobError> {
    check_tasks(c)?;
    let out = one_line("the output folder", utf8("the output folder", c.out)?)?;
    let seahelm = one_line("the seahelm path", utf8("the seahelm path", c.seahelm)?)?;
    let name = one_line("the job name", c.job_name)?;
    if out.contains('\\') {
        return Err(JobError::Backslash {
            what: "the output folder",
            text: out.to_string(),
        });
    }
    Ok((out, seahelm, name))
}

/// The `sbatch` script of the job array: `--array=0-(N-1)`, one log per task
/// (`OUT/slurm-JOBID_TASK.out`), and each task running
/// `seahelm campaign CAMPAIGN --out OUT/shard-$SLURM_ARRAY_TASK_ID
/// --shard $SLURM_ARRAY_TASK_ID/N [--limit L] --jobs $SLURM_CPUS_PER_TASK`.
///
/// The folder OUT must exist when the job is submitted: Slurm opens the logs before the
/// task runs ([`slurm_submit_hint`]).
pub fn slurm_script(c: &ShardedCampaign, o: &SlurmOptions) -> Result<String, JobError> {
    check_tasks(c)?;
    if o.cpus_per_task == 0 {
        return Err(JobError::Zero {
            what: "--cpus-per-task",
        });
    }
    let campaign = one_line("the campaign path", utf8("the campaign path", c.campaign)?)?;
    let (out, seahelm, name) = slurm_names(c)?;
    let n = c.tasks;
    let mut s = String::new();
    // `write!` to a String cannot fail.
    let _ = writeln!(s, "#!/bin/bash");
    let _ = writeln!(
        s,
        "# The campaign {campaign} as a Slurm job array of {n} tasks: task I runs shard I/{n} \
         and writes {out}/shard-I."
    );
    let _ = writeln!(
        s,
        "# The folder {out} must exist before `sbatch` (the task logs go there)."
    );
    let _ = writeln!(s, "# Once every task has succeeded, merge the shards:");
    let _ = writeln!(
        s,
        "#   {} campaign merge {}* --out {}",
        shell_quote(seahelm),
        shell_quote(&format!("{out}/shard-")),
        shell_quote(&format!("{out}/merged"))
    );
    let _ = writeln!(s, "#SBATCH --job-name={}", sbatch_quote(name));
    let _ = writeln!(s, "#SBATCH --array=0-{}", n - 1);
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", o.cpus_per_task);
    // `%%` is Slurm's literal `%`; %A is the array's job id, %a the task index.
    let log = format!("{}/slurm-%A_%a.out", out.replace('%', "%%"));
    let _ = writeln!(s, "#SBATCH --output={}", sbatch_quote(&log));
    if let Some(p) = &o.partition {
        let _ = writeln!(
            s,
            "#SBATCH --partition={}",
            sbatch_quote(one_line("the partition", p)?)
        );
    }
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(s, "task=\"$SLURM_ARRAY_TASK_ID\"");
    let mut cmd = format!(
        "exec {} campaign {} --out {} --shard \"$task\"/{n}",
        shell_quote(seahelm),
        shell_quote(campaign),
        shell_shard_dir(out, "\"$task\""),
    );
    if let Some(l) = c.limit {
        let _ = write!(cmd, " --limit {l}");
    }
    cmd.push_str(" --jobs \"$SLURM_CPUS_PER_TASK\"");
    let _ = writeln!(s, "{cmd}");
    Ok(s)
}

/// The `sbatch` script of the merge that follows the array: one task running
/// `seahelm campaign merge OUT/shard-0 … OUT/shard-(N-1) --out OUT/merged`, its log in
/// `OUT/slurm-merge-JOBID.out`. Submit it with `--dependency=afterok:ARRAY_JOBID`
/// ([`slurm_submit_hint`]), so it runs only once every task has succeeded.
pub fn slurm_merge_script(c: &ShardedCampaign) -> Result<String, JobError> {
    let (out, seahelm, name) = slurm_names(c)?;
    let mut s = String::new();
    let _ = writeln!(s, "#!/bin/bash");
    let _ = writeln!(
        s,
        "# Merges the {} shards of {out} into {out}/merged.",
        c.tasks
    );
    let _ = writeln!(
        s,
        "#SBATCH --job-name={}",
        sbatch_quote(&format!("{name}-merge"))
    );
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let log = format!("{}/slurm-merge-%j.out", out.replace('%', "%%"));
    let _ = writeln!(s, "#SBATCH --output={}", sbatch_quote(&log));
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(s, "shards=()");
    let _ = writeln!(
        s,
        "for i in $(seq 0 {}); do shards+=({}); done",
        c.tasks - 1,
        shell_shard_dir(out, "\"$i\"")
    );
    let _ = writeln!(
        s,
        "exec {} campaign merge \"${{shards[@]}}\" --out {}",
        shell_quote(seahelm),
        shell_quote(&format!("{out}/merged"))
    );
    Ok(s)
}

/// The shell lines that submit the array script and then the merge script as a job that
/// waits for every task to succeed (`--dependency=afterok`).
pub fn slurm_submit_hint(out: &Path, script: &Path, merge_script: &Path) -> String {
    let q = |p: &Path| shell_quote(&p.to_string_lossy());
    format!(
        "mkdir -p {out}\n\
         jobid=$(sbatch --parsable {script})\n\
         sbatch --dependency=afterok:\"${{jobid%%;*}}\" {merge}\n",
        out = q(out),
        script = q(script),
        merge = q(merge_script),
    )
}

/// Whether `name` is an RFC 1123 label of at most `max` characters.
fn is_label(name: &str, max: usize) -> bool {
    let ok = |c: char| c.is_ascii_lowercase() || c.is_ascii_digit();
    !name.is_empty()
        && name.len() <= max
        && name.chars().all(|c| ok(c) || c == '-')
        && name.starts_with(ok)
        && name.ends_with(ok)
}

/// Whether `text` is a Kubernetes quantity: a decimal number and an optional suffix.
fn is_quantity(text: &str) -> bool {
    const SUFFIXES: [&str; 14] = [
        "Ki", "Mi", "Gi", "Ti", "Pi", "Ei", "m", "k", "M", "G", "T", "P", "E", "",
    ];
    SUFFIXES.iter().any(|s| {
        text.strip_suffix(s).is_some_and(|num| {
            let mut parts = num.splitn(2, '.');
            let whole = parts.next().unwrap_or("");
            let frac = parts.next();
            let digits = |p: &str| p.chars().all(|c| c.is_ascii_digit());
            !num.is_empty()
                && digits(whole)
                && frac.is_none_or(|f| !f.is_empty() && digits(f))
                && !(whole.is_empty() && frac.is_none())
        })
    })
}

/// A literal in a container's `command`: Kubernetes expands `$(VAR)` there, and `$$` is its
/// escape for a literal `$`.
fn k8s_literal(text: &str) -> String {
    text.replace('$', "$$")
}

/// The Kubernetes Indexed Job (batch/v1): `completions: N`, one pod per index, each running
/// `seahelm campaign MOUNT/CAMPAIGN --out MOUNT/OUT/shard-$(JOB_COMPLETION_INDEX)
/// --shard $(JOB_COMPLETION_INDEX)/N [--limit L] --jobs CPUS` with the claim mounted at MOUNT.
/// `JOB_COMPLETION_INDEX` is the pod's completion index, read from the annotation the Job
/// controller sets; Kubernetes expands `$(VAR)` in `command` itself (no shell in the image is
/// needed). A pod that fails is retried up to `backoff_limit` times over the whole Job.
pub fn kubernetes_job(c: &ShardedCampaign, o: &KubernetesOptions) -> Result<Value, JobError> {
    check_tasks(c)?;
    let n = c.tasks;
    if n > KUBERNETES_MAX_COMPLETIONS {
        return Err(JobError::TooManyTasks {
            tasks: n,
            max: KUBERNETES_MAX_COMPLETIONS,
        });
    }
    if o.cpus == 0 {
        return Err(JobError::Zero { what: "cpus" });
    }
    if o.parallelism == Some(0) {
        return Err(JobError::Zero {
            what: "parallelism",
        });
    }
    let max_name = 63 - 1 - (n - 1).to_string().len();
    if !is_label(c.job_name, max_name) {
        return Err(JobError::KubernetesName {
            name: c.job_name.to_string(),
            tasks: n,
            max: max_name,
        });
    }
    if !is_quantity(&o.memory) {
        return Err(JobError::Quantity(o.memory.clone()));
    }
    if o.image.is_empty() || o.image.contains(char::is_whitespace) {
        return Err(JobError::Image(o.image.clone()));
    }
    let claim_ok = o.claim.len() <= 253 && o.claim.split('.').all(|part| is_label(part, 63));
    if !claim_ok {
        return Err(JobError::Claim(o.claim.clone()));
    }
    if !o.mount.starts_with('/') {
        return Err(JobError::RelativeMount(o.mount.clone()));
    }
    let on_volume = |what: &'static str, p: &Path| -> Result<String, JobError> {
        let text = utf8(what, p)?;
        if p.is_absolute() {
            return Err(JobError::AbsoluteOnVolume {
                what,
                path: text.to_string(),
            });
        }
        Ok(format!("{}/{text}", o.mount.trim_end_matches('/')))
    };
    let campaign = on_volume("the campaign path", c.campaign)?;
    let out = on_volume("the output folder", c.out)?;
    let seahelm = utf8("the seahelm path", c.seahelm)?;
    let index = "$(JOB_COMPLETION_INDEX)";
    let mut command = vec![
        k8s_literal(seahelm),
        "campaign".to_string(),
        k8s_literal(&campaign),
        "--out".to_string(),
        format!("{}{index}", k8s_literal(&format!("{out}/shard-"))),
        "--shard".to_string(),
        format!("{index}/{n}"),
    ];
    if let Some(l) = c.limit {
        command.extend(["--limit".to_string(), l.to_string()]);
    }
    command.extend(["--jobs".to_string(), o.cpus.to_string()]);
    let labels = json!({
        "app.kubernetes.io/name": "seahelm",
        "app.kubernetes.io/component": "campaign",
    });
    Ok(json!({
        "apiVersion": "batch/v1",
        "kind": "Job",
        "metadata": { "name": c.job_name, "labels": labels },
        "spec": {
            "completionMode": "Indexed",
            "completions": n,
            "parallelism": o.parallelism.unwrap_or(n),
            "backoffLimit": o.backoff_limit,
            "template": {
                "metadata": { "labels": labels },
                "spec": {
                    "restartPolicy": "Never",
                    "containers": [{
                        "name": "seahelm",
                        "image": o.image,
                        "command": command,
                        "env": [{
                            "name": "JOB_COMPLETION_INDEX",
                            "valueFrom": { "fieldRef": {
                                "fieldPath":
                                    "metadata.annotations['batch.kubernetes.io/job-completion-index']"
                            }}
                        }],
                        "resources": { "requests": {
                            "cpu": o.cpus.to_string(),
                            "memory": o.memory,
                        }},
                        "volumeMounts": [{ "name": "campaign", "mountPath": o.mount }],
                    }],
                    "volumes": [{
                        "name": "campaign",
                        "persistentVolumeClaim": { "claimName": o.claim },
                    }],
                },
            },
        },
    }))
}

/// [`kubernetes_job`] as a YAML document (for `kubectl apply -f`).
pub fn kubernetes_job_yaml(c: &ShardedCampaign, o: &KubernetesOptions) -> Result<String, JobError> {
    let job = kubernetes_job(c, o)?;
    // Serialising a JSON value to YAML cannot fail: every key is a string.
    Ok(serde_saphyr::to_string(&job).unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn campaign<'a>(campaign: &'a Path, out: &'a Path, tasks: u32) -> ShardedCampaign<'a> {
        ShardedCampaign {
            campaign,
            out,
            tasks,
            seahelm: Path::new("/opt/seahelm/bin/seahelm"),
            limit: None,
            job_name: "survey",
        }
    }

    /// The words bash makes of `line`, by running it (`printf '%s\0'`), so that the quoting is
    /// checked by a shell and not by another quoting function.
    fn bash_words(line: &str, env: &[(&str, &str)]) -> Vec<String> {
        let out = std::process::Command::new("bash")
            .arg("-c")
            .arg(format!("set -- {line}; printf '%s\\0' \"$@\""))
            .envs(env.iter().copied())
            .output()
            .expect("bash runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout)
            .expect("utf-8")
            .split_terminator('\0')
            .map(str::to_string)
            .collect()
    }

    #[test]
    fn shell_quote_survives_bash() {
        for text in [
            "plain/path.yaml",
            "with space",
            "it's",
            "a\"b",
            "$HOME",
            "",
            "*",
            "a\\b",
        ] {
            assert_eq!(bash_words(&shell_quote(text), &[]), [text], "{text:?}");
        }
        assert_eq!(shell_quote("plain/path-1.yaml"), "plain/path-1.yaml");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }

    #[test]
    fn slurm_script_runs_shard_i_of_n_with_quoted_paths() {
        let out = PathBuf::from("/scratch/my runs/it's \"q\" 100%");
        let mut c = campaign(Path::new("/home/u/camp aign.yaml"), &out, 4);
        c.limit = Some(8);
        let o = SlurmOptions {
            cpus_per_task: 2,
            partition: Some("short".to_string()),
        };
        let s = slurm_script(&c, &o).expect("a script");
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "#!/bin/bash");
        assert!(lines.contains(&"#SBATCH --array=0-3"), "{s}");
        assert!(lines.contains(&"#SBATCH --cpus-per-task=2"), "{s}");
        assert!(lines.contains(&"#SBATCH --job-name=\"survey\""), "{s}");
        assert!(lines.contains(&"#SBATCH --partition=\"short\""), "{s}");
        assert!(
            lines.contains(
                &r#"#SBATCH --output="/scratch/my runs/it's \"q\" 100%%/slurm-%A_%a.out""#
            ),
            "{s}"
        );
        // Every #SBATCH line comes before the first command (sbatch stops reading them there).
        let first_cmd = lines
            .iter()
            .position(|l| !l.starts_with('#'))
            .expect("a command");
        assert!(lines[first_cmd..].iter().all(|l| !l.starts_with("#SBATCH")));
        let exec = lines
            .iter()
            .find_map(|l| l.strip_prefix("exec "))
            .expect("an exec line");
        let words = bash_words(exec, &[("task", "2"), ("SLURM_CPUS_PER_TASK", "2")]);
        assert_eq!(
            words,
            [
                "/opt/seahelm/bin/seahelm",
                "campaign",
                "/home/u/camp aign.yaml",
                "--out",
                "/scratch/my runs/it's \"q\" 100%/shard-2",
                "--shard",
                "2/4",
                "--limit",
                "8",
                "--jobs",
                "2",
            ]
        );
    }

    #[test]
    fn slurm_script_without_limit_has_no_limit_and_one_task_is_array_0_0() {
        let c = campaign(Path::new("c.yaml"), Path::new("out"), 1);
        let s = slurm_script(&c, &SlurmOptions::default()).expect("a script");
        assert!(s.lines().any(|l| l == "#SBATCH --array=0-0"), "{s}");
        assert!(s.lines().any(|l| l == "#SBATCH --cpus-per-task=1"), "{s}");
        assert!(!s.contains("--limit"), "{s}");
        assert!(!s.contains("--partition"), "{s}");
    }

    #[test]
    fn slurm_merge_script_lists_every_shard() {
        let out = PathBuf::from("/scratch/my runs");
        let c = campaign(Path::new("c.yaml"), &out, 3);
        let s = slurm_merge_script(&c).expect("a script");
        // Run the body with `exec` replaced by printing its words.
        let body: String = s
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| {
                l.replace("exec '/opt/seahelm/bin/seahelm'", "printf '%s\\0'")
                    .replace("exec /opt/seahelm/bin/seahelm", "printf '%s\\0'")
            })
            .collect::<Vec<_>>()
            .join("\n");
        let out = std::process::Command::new("bash")
            .arg("-c")
            .arg(body)
            .output()
            .expect("bash runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let words: Vec<String> = String::from_utf8(out.stdout)
            .expect("utf-8")
            .split_terminator('\0')
            .map(str::to_string)
            .collect();
        assert_eq!(
            words,
            [
                "campaign",
                "merge",
                "/scratch/my runs/shard-0",
                "/scratch/my runs/shard-1",
                "/scratch/my runs/shard-2",
                "--out",
                "/scratch/my runs/merged",
            ]
        );
        assert!(s.contains("#SBATCH --job-name=\"survey-merge\""), "{s}");
    }

    #[test]
    fn slurm_refuses_what_a_script_cannot_carry() {
        let o = SlurmOptions::default();
        let c = campaign(Path::new("c.yaml"), Path::new("out"), 0);
        assert_eq!(slurm_script(&c, &o), Err(JobError::NoTasks));
        let c = campaign(Path::new("c\n.yaml"), Path::new("out"), 2);
        assert!(matches!(
            slurm_script(&c, &o),
            Err(JobError::LineBreak { .. })
        ));
        let c = campaign(Path::new("c.yaml"), Path::new("a\\b"), 2);
        assert!(matches!(
            slurm_script(&c, &o),
            Err(JobError::Backslash { .. })
        ));
        let c = campaign(Path::new("c.yaml"), Path::new("out"), 2);
        let zero = SlurmOptions {
            cpus_per_task: 0,
            partition: None,
        };
        assert!(matches!(
            slurm_script(&c, &zero),
            Err(JobError::Zero { .. })
        ));
    }

    #[test]
    fn submit_hint_chains_the_merge_after_the_array() {
        let h = slurm_submit_hint(
            Path::new("/s/my runs"),
            Path::new("/s/my runs/array.sh"),
            Path::new("merge.sh"),
        );
        assert_eq!(
            h,
            "mkdir -p '/s/my runs'\n\
             jobid=$(sbatch --parsable '/s/my runs/array.sh')\n\
             sbatch --dependency=afterok:\"${jobid%%;*}\" merge.sh\n"
        );
    }

    fn k8s_campaign(tasks: u32) -> ShardedCampaign<'static> {
        ShardedCampaign {
            campaign: Path::new("campaigns/survey.yaml"),
            out: Path::new("results/survey $1"),
            tasks,
            seahelm: Path::new("seahelm"),
            limit: Some(100),
            job_name: "survey",
        }
    }

    #[test]
    fn kubernetes_job_is_indexed_with_one_completion_per_shard() {
        let mut o = KubernetesOptions::new("campaign-data");
        o.parallelism = Some(3);
        o.cpus = 4;
        o.memory = "2Gi".to_string();
        let j = kubernetes_job(&k8s_campaign(10), &o).expect("a job");
        assert_eq!(j["apiVersion"], "batch/v1");
        assert_eq!(j["kind"], "Job");
        assert_eq!(j["metadata"]["name"], "survey");
        let spec = &j["spec"];
        assert_eq!(spec["completionMode"], "Indexed");
        assert_eq!(spec["completions"], 10);
        assert_eq!(spec["parallelism"], 3);
        assert_eq!(spec["backoffLimit"], 3);
        let pod = &spec["template"]["spec"];
        assert_eq!(pod["restartPolicy"], "Never");
        let c = &pod["containers"][0];
        assert_eq!(c["image"], default_image());
        assert_eq!(
            c["command"],
            json!([
                "seahelm",
                "campaign",
                "/data/campaigns/survey.yaml",
                "--out",
                "/data/results/survey $$1/shard-$(JOB_COMPLETION_INDEX)",
                "--shard",
                "$(JOB_COMPLETION_INDEX)/10",
                "--limit",
                "100",
                "--jobs",
                "4",
            ])
        );
        assert_eq!(c["env"][0]["name"], "JOB_COMPLETION_INDEX");
        assert_eq!(
            c["resources"]["requests"],
            json!({"cpu": "4", "memory": "2Gi"})
        );
        assert_eq!(c["volumeMounts"][0]["mountPath"], "/data");
        assert_eq!(c["volumeMounts"][0]["name"], pod["volumes"][0]["name"]);
        assert_eq!(
            pod["volumes"][0]["persistentVolumeClaim"]["claimName"],
            "campaign-data"
        );
    }

    #[test]
    fn kubernetes_yaml_reads_back_as_the_same_document() {
        let o = KubernetesOptions::new("campaign-data");
        let c = k8s_campaign(4);
        let yaml = kubernetes_job_yaml(&c, &o).expect("yaml");
        let back: Value = serde_saphyr::from_str(&yaml).expect("valid YAML");
        assert_eq!(back, kubernetes_job(&c, &o).expect("a job"), "{yaml}");
        // The CPU request stays a string (a quantity), not the number 1.
        assert_eq!(
            back["spec"]["template"]["spec"]["containers"][0]["resources"]["requests"]["cpu"],
            "1"
        );
    }

    #[test]
    fn kubernetes_refuses_what_the_api_server_would() {
        let o = KubernetesOptions::new("campaign-data");
        let mut c = k8s_campaign(4);
        c.job_name = "Survey_1";
        assert!(matches!(
            kubernetes_job(&c, &o),
            Err(JobError::KubernetesName { .. })
        ));
        // 63 = name + "-" + the widest index: 100 tasks leave 60 characters.
        c.tasks = 100;
        let long = "a".repeat(61);
        c.job_name = &long;
        assert!(matches!(
            kubernetes_job(&c, &o),
            Err(JobError::KubernetesName { max: 60, .. })
        ));
        c.job_name = &long[..60];
        assert!(kubernetes_job(&c, &o).is_ok());
        let mut c = k8s_campaign(KUBERNETES_MAX_COMPLETIONS + 1);
        assert!(matches!(
            kubernetes_job(&c, &o),
            Err(JobError::TooManyTasks { .. })
        ));
        c.tasks = 2;
        c.out = Path::new("/abs/out");
        assert!(matches!(
            kubernetes_job(&c, &o),
            Err(JobError::AbsoluteOnVolume { .. })
        ));
        let c = k8s_campaign(2);
        for bad in ["", "2 Gi", "Gi", "1.Gi", "2GB", "-1Gi"] {
            let mut o = o.clone();
            o.memory = bad.to_string();
            assert_eq!(
                kubernetes_job(&c, &o),
                Err(JobError::Quantity(bad.to_string()))
            );
        }
        for good in ["512Mi", "2Gi", "1500M", "1.5Gi", "0.5G", "1000"] {
            let mut o = o.clone();
            o.memory = good.to_string();
            assert!(kubernetes_job(&c, &o).is_ok(), "{good}");
        }
        let mut bad = o.clone();
        bad.claim = "My_Claim".to_string();
        assert!(matches!(kubernetes_job(&c, &bad), Err(JobError::Claim(_))));
        let mut bad = o.clone();
        bad.mount = "data".to_string();
        assert!(matches!(
            kubernetes_job(&c, &bad),
            Err(JobError::RelativeMount(_))
        ));
        let mut bad = o.clone();
        bad.parallelism = Some(0);
        assert!(matches!(
            kubernetes_job(&c, &bad),
            Err(JobError::Zero { .. })
        ));
    }
}
