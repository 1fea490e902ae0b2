//! A third party vendors `plugin-api/` into a tree of its own, where there is no Seahelm
//! workspace: a copy of the folder, outside this workspace, must build by itself, offline
//! (the registry cache holds what the workspace's own build fetched), with the same versions
//! as the workspace's `Cargo.lock` and the same lints as the workspace's.

mod common;

use std::path::Path;
use std::process::Command;

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("create the copy's folder");
    for e in std::fs::read_dir(from).expect("read plugin-api") {
        let e = e.expect("a directory entry");
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_type().expect("a file type").is_dir() {
            copy_dir(&src, &dst);
        } else {
            std::fs::copy(&src, &dst).expect("copy a file");
        }
    }
}

/// The version `Cargo.lock` text `lock` records for package `name` (its only one).
fn locked_version(lock: &str, name: &str) -> String {
    let header = format!("name = \"{name}\"\nversion = \"");
    let mut found = lock.match_indices(&header).map(|(i, _)| {
        let rest = &lock[i + header.len()..];
        rest[..rest.find('"').expect("a quoted version")].to_string()
    });
    let v = found
        .next()
        .unwrap_or_else(|| panic!("{name} is not in the lock file"));
    assert!(found.next().is_none(), "{name} is locked at two versions");
    v
}

/// The `key = value` lines of TOML section `[name]` in `text`, in order.
fn section(text: &str, name: &str) -> Vec<String> {
    let head = format!("[{name}]");
    text.lines()
        .skip_while(|l| l.trim() != head)
        .skip(1)
        .take_while(|l| !l.trim_start().starts_with('['))
        .map(|l| l.split('#').next().unwrap_or("").trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn plugin_api_builds_alone_outside_the_workspace_with_the_workspaces_versions_and_lints() {
    let root = common::root();
    let manifest = std::fs::read_to_string(root.join("plugin-api/Cargo.toml")).unwrap();
    let inherits = manifest
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .any(|l| l.contains("workspace"));
    assert!(
        !inherits,
        "plugin-api/Cargo.toml inherits from the workspace:\n{manifest}"
    );
    // The lints are the workspace's, written out.
    let workspace = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    for kind in ["rust", "clippy"] {
        let (own, ws) = (
            section(&manifest, &format!("lints.{kind}")),
            section(&workspace, &format!("workspace.lints.{kind}")),
        );
        assert!(!ws.is_empty(), "the workspace declares {kind} lints");
        assert_eq!(
            own, ws,
            "plugin-api's {kind} lints differ from the workspace's"
        );
    }

    // A copy outside the workspace, with the workspace's lock file as the vendor would take
    // it; built offline into a folder under target/.
    let scratch = tempfile::tempdir().expect("a temp folder");
    let copy = scratch.path().join("seahelm-plugin-api");
    for part in ["Cargo.toml", "src", "tests"] {
        let from = root.join("plugin-api").join(part);
        if from.is_dir() {
            copy_dir(&from, &copy.join(part));
        } else {
            std::fs::create_dir_all(&copy).unwrap();
            std::fs::copy(&from, copy.join(part)).unwrap();
        }
    }
    let lock = std::fs::read_to_string(root.join("Cargo.lock")).unwrap();
    std::fs::write(copy.join("Cargo.lock"), &lock).unwrap();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(&cargo)
        .args(["check", "--offline", "--all-targets", "--quiet"])
        .current_dir(&copy)
        .env(
            "CARGO_TARGET_DIR",
            root.join("target/plugin-api-standalone"),
        )
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "a copy of plugin-api outside the workspace does not build:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Cargo kept what it needed of the lock: the same versions as the workspace builds.
    let own = std::fs::read_to_string(copy.join("Cargo.lock")).unwrap();
    for dep in ["abi_stable", "serde_json"] {
        assert_eq!(
            locked_version(&own, dep),
            locked_version(&lock, dep),
            "{dep}: the standalone build resolved another version"
        );
    }
}
