//! Helpers for the conformance tests: the workspace's build folder, the `seahelm` binary and
//! the allocation probe built by `cargo build --workspace`, and the fixture plugins, built
//! here into `target/fixtures` (never where the executive looks for plugins by default).

#![allow(dead_code)] // each test file uses a different subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

// The workspace root and the fixture builder are the loader tests' own (tests/common).
#[allow(unused_imports)] // each test file uses a different subset
pub use super::common::{fixture, root};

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
