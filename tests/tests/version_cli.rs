//! `seahelm --version`: the crate version, the git revision the binary was built from and the
//! plugin API version it implements.

mod common;

use std::process::Command;

#[test]
fn version_names_the_crate_the_git_revision_and_the_plugin_api() {
    let o = common::seahelm(&["--version"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let printed = common::stdout(&o);
    // The revision of the checkout the tests run in; a source tree without git says unknown.
    let revision = Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(common::root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".to_string());
    let (major, minor, patch) = seahelm_plugin_api::API_VERSION;
    assert_eq!(
        printed.trim_end(),
        format!(
            "seahelm {} (git {revision}, plugin API {major}.{minor}.{patch})",
            env!("CARGO_PKG_VERSION")
        ),
        "a binary built before the last commit shows that commit: rebuild it \
         (cargo build --release -p seahelm)"
    );
    // -V prints the same line.
    assert_eq!(common::stdout(&common::seahelm(&["-V"])), printed);
}
