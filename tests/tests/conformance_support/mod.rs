//! Helpers for the conformance tests: the workspace's build folder, the `seahelm` binary and
//! the allocation probe built by `cargo build --workspace`, and the fixture plugins, built
//! here into `target/fixtures` (never where the executive looks for plugins by default).

#![allow(dead_code)] // each test file uses a different subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate sits in the workspace root")
        .to_path_buf()
}

/// target/<profile> of this test run (the test executable is in target/<profile>/deps).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows its own path");
    exe.parent()
        .and_then(Path::parent)
        .expect("the test executable is in target/<profile>/deps")
        .to_path_buf()
}

fn built(name: &str) -> PathBuf {
    let p = profile_dir().join(name);
    assert!(
        p.is_file(),
        "{} is missing: build the workspace first, as the README says \
         (`cargo build --release --workspace && cargo test --release --workspace`)",
        p.display()
    );
    p
}

/// The `seahelm` binary of this profile.
pub fn seahelm_bin() -> PathBuf {
    built("seahelm")
}

/// The allocation probe of this profile (tools/alloc-probe).
pub fn probe() -> PathBuf {
    built("libseahelm_alloc_probe.so")
}

/// `seahelm ARGS` without the caller's plugin path or log settings.
pub fn seahelm(args: &[&str]) -> Output {
    Command::new(seahelm_bin())
        .args(args)
        .env_remove("SEAHELM_PLUGIN_PATH")
        .env_remove("SEAHELM_ALLOC_PROBE")
        .env_remove("RUST_LOG")
        .output()
        .expect("seahelm runs")
}

pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

static BUILT: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Builds fixture `name` (a folder of tests/fixtures) once per test process into
/// target/fixtures and returns its `.so`.
pub fn fixture(name: &str) -> PathBuf {
    let mut built = BUILT.lock().unwrap_or_else(|p| p.into_inner());
    let manifest = root().join("tests/fixtures").join(name).join("Cargo.toml");
    let manifest_text = std::fs::read_to_string(&manifest).expect("fixture manifest is readable");
    let crate_name = manifest_text
        .lines()
        .find_map(|l| l.trim().strip_prefix("name = \""))
        .and_then(|r| r.strip_suffix('"'))
        .expect("fixture manifest has a package name");
    let target = root().join("target").join("fixtures");
    let so = target
        .join("debug")
        .join(format!("lib{}.so", crate_name.replace('-', "_")));
    if !built.iter().any(|b| b == name) {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let out = Command::new(cargo)
            .args(["build", "--quiet", "--manifest-path"])
            .arg(&manifest)
            .arg("--target-dir")
            .arg(&target)
            .output()
            .expect("cargo can be run");
        assert!(
            out.status.success(),
            "building fixture {name} failed:\n{}",
            text(&out.stderr)
        );
        assert!(
            so.is_file(),
            "fixture {name} built but {} is missing",
            so.display()
        );
        built.push(name.to_string());
    }
    so
}

/// A scratch folder under target/ (removed first if it exists), mode 0700.
pub fn scratch(name: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = root().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder can be made");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700))
        .expect("the scratch folder's mode can be set");
    dir
}
