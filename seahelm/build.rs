//! Stamps the binary with the git revision it was built from, for `seahelm --version`:
//! `SEAHELM_GIT_REVISION` is `git rev-parse --short HEAD`, or `unknown` when git is missing
//! or the sources are not a git checkout (a source tarball). Cargo reruns this only when the
//! checked-out commit can have changed: `HEAD` (another branch or a detached commit), the
//! branch's ref (a new commit on it) and `packed-refs` (a ref that is not a loose file).

use std::path::PathBuf;
use std::process::Command;

/// `git ARGS` in this crate's folder, its first line of output when it succeeds.
fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?;
    let line = text.lines().next()?.trim().to_string();
    (!line.is_empty()).then_some(line)
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let revision = git(&["rev-parse", "--short", "HEAD"]);
    if revision.is_some() {
        // In a linked worktree, HEAD is in its own git folder and the refs in the common one.
        let dir =
            |which: &str| git(&["rev-parse", "--path-format=absolute", which]).map(PathBuf::from);
        // Only files that exist: cargo reruns on every build for one that is missing.
        let watch = |p: PathBuf| {
            if p.is_file() {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        };
        if let Some(git_dir) = dir("--git-dir") {
            watch(git_dir.join("HEAD"));
        }
        if let Some(common) = dir("--git-common-dir") {
            if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
                watch(common.join(branch));
            }
            watch(common.join("packed-refs"));
        }
    }
    println!(
        "cargo:rustc-env=SEAHELM_GIT_REVISION={}",
        revision.as_deref().unwrap_or("unknown")
    );
}
