//! The Kubernetes Indexed Job of a sharded campaign (docs/CLUSTER.md) against the published
//! Kubernetes schemas, with an independent validator: the PyPI package `kubernetes-validate`
//! (the Kubernetes OpenAPI schemas of each release as JSON Schema, checked with Python's
//! `jsonschema`), pinned and installed by `.ci/run` in `target/k8s-venv`. The same validator
//! rejects manifests broken in the ways the schema can see, so a pass means something.
//!
//! Without the validator the test fails and says how to install it.

mod common;

use seahelm::cli::campaign_jobs::{
    kubernetes_job, kubernetes_job_yaml, KubernetesOptions, ShardedCampaign,
};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The pinned version, as `.ci/run` installs it.
const VALIDATOR_VERSION: &str = "1.37.0";

/// The oldest and the newest Kubernetes release whose schemas the validator ships; Indexed
/// Jobs are stable in both.
const KUBERNETES_VERSIONS: [&str; 2] = ["1.25.0", "1.37.0"];

fn validator() -> PathBuf {
    let path = std::env::var_os("SEAHELM_KUBERNETES_VALIDATE")
        .map(PathBuf::from)
        .unwrap_or_else(|| common::root().join("target/k8s-venv/bin/kubernetes-validate"));
    assert!(
        path.is_file(),
        "{} is missing: the Kubernetes manifest test needs the schema validator. Install it \
         with `bash tools/test-deps.sh` (or by hand: `python3 -m venv target/k8s-venv && target/k8s-venv/bin/pip install \
         kubernetes-validate=={VALIDATOR_VERSION}` ; or point SEAHELM_KUBERNETES_VALIDATE at one)",
        path.display()
    );
    path
}

/// Runs the validator in strict mode (unknown fields are errors) on `file` against Kubernetes
/// `version`; returns whether it accepted the file, and what it printed.
fn validate(file: &Path, version: &str) -> (bool, String) {
    let out = Command::new(validator())
        .args(["--strict", "-k", version])
        .arg(file)
        .output()
        .expect("kubernetes-validate runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

fn campaign() -> ShardedCampaign<'static> {
    ShardedCampaign {
        campaign: Path::new("campaigns/survey area.yaml"),
        out: Path::new("results/survey"),
        tasks: 8,
        seahelm: Path::new("seahelm"),
        limit: Some(64),
        job_name: "survey-7",
    }
}

fn options() -> KubernetesOptions {
    let mut o = KubernetesOptions::new("campaign-data");
    o.parallelism = Some(4);
    o.cpus = 2;
    o.memory = "1536Mi".to_string();
    o
}

#[test]
fn indexed_job_passes_the_published_kubernetes_schema() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let file = dir.path().join("job.yaml");
    let yaml = kubernetes_job_yaml(&campaign(), &options()).expect("a manifest");
    std::fs::write(&file, &yaml).expect("the manifest is written");
    for version in KUBERNETES_VERSIONS {
        let (ok, text) = validate(&file, version);
        assert!(
            ok,
            "Kubernetes {version} rejects the manifest:\n{text}\n{yaml}"
        );
        // It was checked as a Job, not skipped as an unknown kind.
        assert!(
            text.contains("passed for resource job/survey-7"),
            "Kubernetes {version}: {text}"
        );
    }
}

#[test]
fn the_manifest_seahelm_campaign_jobs_writes_passes_the_published_schema() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let jobs = common::seahelm_cmd(&[
        "campaign",
        "jobs",
        "campaigns/as5m062-currents.yaml",
        "--kubernetes",
        "--tasks",
        "16",
        "--out",
        "results/as5m062-currents",
        "--cpus",
        "2",
        "--dir",
        dir.path().to_str().expect("utf-8"),
    ])
    .current_dir(common::root())
    .output()
    .expect("seahelm runs");
    assert!(jobs.status.success(), "{}", common::stderr(&jobs));
    let file = dir.path().join("as5m062-currents.yaml");
    let yaml = std::fs::read_to_string(&file).expect("the manifest is written");
    assert!(yaml.contains("completions: 16"), "{yaml}");
    assert!(yaml.contains("$(JOB_COMPLETION_INDEX)/16"), "{yaml}");
    for version in KUBERNETES_VERSIONS {
        let (ok, text) = validate(&file, version);
        assert!(
            ok,
            "Kubernetes {version} rejects the manifest:\n{text}\n{yaml}"
        );
        assert!(
            text.contains("passed for resource job/as5m062-currents"),
            "Kubernetes {version}: {text}"
        );
    }
}

/// Each manifest is the generated one with one defect the published schema can see; the
/// validator must reject each, naming the field.
#[test]
fn the_validator_rejects_broken_manifests() {
    let good = kubernetes_job(&campaign(), &options()).expect("a manifest");
    type Break = fn(&mut Value);
    let broken: [(&str, &str, Break); 5] = [
        ("completions as text", "spec.completions", |j| {
            j["spec"]["completions"] = "eight".into()
        }),
        ("a misspelt field", "completionMod", |j| {
            let spec = j["spec"].as_object_mut().expect("spec");
            let mode = spec.remove("completionMode").expect("completionMode");
            spec.insert("completionMod".into(), mode);
        }),
        ("a container without a name", "name", |j| {
            j["spec"]["template"]["spec"]["containers"][0]
                .as_object_mut()
                .expect("container")
                .remove("name");
        }),
        ("backoffLimit as a list", "spec.backoffLimit", |j| {
            j["spec"]["backoffLimit"] = Value::Array(vec![])
        }),
        ("no pod template", "template", |j| {
            j["spec"].as_object_mut().expect("spec").remove("template");
        }),
    ];
    let dir = tempfile::tempdir().expect("a temp folder");
    for (what, field, spoil) in broken {
        let mut job = good.clone();
        spoil(&mut job);
        // JSON is YAML: the validator reads it as it reads the generated YAML.
        let file = dir.path().join("broken.yaml");
        std::fs::write(&file, serde_json::to_string_pretty(&job).expect("json")).expect("written");
        let (ok, text) = validate(&file, "1.37.0");
        assert!(!ok, "{what}: the validator accepted it:\n{text}");
        assert!(
            text.contains(field),
            "{what}: the rejection does not name {field}:\n{text}"
        );
    }
}
