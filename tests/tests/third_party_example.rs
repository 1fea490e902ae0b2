//! The plugin author's first hour: the example third-party plugin in
//! `examples/third-party-guidance/` builds on its own, in its own target folder, *after* the
//! executive; passes `seahelm conformance`; shows up in `seahelm plugins --plugin-path DIR`;
//! flies a mission selected by a vehicle file; and the executive is never rebuilt. The
//! README's own commands for steps 4 to 6 are run as written, read from its code blocks.

mod common;
mod conformance_support;

use conformance_support as support;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

const ID: &str = "acme.guidance.pure_pursuit";

fn fingerprint(bin: &Path) -> (std::time::SystemTime, String) {
    let mtime = std::fs::metadata(bin)
        .and_then(|m| m.modified())
        .expect("the executive has a modification time");
    let sha = seahelm::host::sha256_hex(bin).expect("the executive can be hashed");
    (mtime, sha)
}

#[test]
fn the_third_party_example_builds_alone_passes_conformance_loads_and_flies() {
    let bin = support::seahelm_bin();
    let before = fingerprint(&bin);

    // Build the example as its README says, in its own target folder.
    let example = support::root().join("examples/third-party-guidance");
    let target = support::root().join("target/third-party-example");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(&cargo)
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(example.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the example does not build:\n{}",
        support::text(&out.stderr)
    );
    let so = target.join("release/libacme_pure_pursuit.so");
    assert!(so.is_file(), "{} missing", so.display());

    // Conformance passes: every check (the time budget, wall time on a shared machine, may
    // be advisory but must report its figures).
    support::probe();
    let strictness = support::STRICTNESS.to_string();
    let so_arg = so.display().to_string();
    let conf = support::seahelm(&[
        "conformance",
        &so_arg,
        "--json",
        "--strictness",
        &strictness,
    ]);
    assert_eq!(
        conf.status.code(),
        Some(0),
        "the example fails conformance:\n{}{}",
        support::text(&conf.stdout),
        support::text(&conf.stderr)
    );
    let report: Value = serde_json::from_slice(&conf.stdout).expect("a JSON report");
    assert_eq!(report["plugins"][0]["id"], ID, "{report}");
    let problems = support::report_problems(&so_arg, &report, &[]);
    assert!(problems.is_empty(), "{}", problems.join("\n"));

    // Dropped into a plugin folder, it is in the catalogue.
    let dir = support::scratch("third-party-plugins");
    let installed = dir.join("libacme_pure_pursuit.so");
    std::fs::copy(&so, &installed).expect("the plugin can be copied");
    let dir_arg = dir.display().to_string();
    let cat = support::seahelm(&["plugins", "--json", "--plugin-path", &dir_arg]);
    assert!(cat.status.success(), "{}", support::text(&cat.stderr));
    let list: Value = serde_json::from_slice(&cat.stdout).expect("JSON catalogue");
    let entry = list
        .as_array()
        .and_then(|l| l.iter().find(|p| p["id"] == ID))
        .unwrap_or_else(|| panic!("{ID} not in the catalogue: {list}"));
    assert_eq!(entry["kind"], "guidance");
    assert_eq!(entry["role"], "horizontal");
    assert_eq!(entry["file"], installed.display().to_string());

    // Selected in a vehicle file (the horizontal slot) and by the mission (its horizontal
    // mode), it flies AH1M007 without the executive being rebuilt.
    let vehicle_text = std::fs::read_to_string(support::root().join("vehicles/ah1.yaml"))
        .expect("vehicles/ah1.yaml is readable");
    let mut lines: Vec<String> = vehicle_text.lines().map(str::to_string).collect();
    let h = lines
        .iter()
        .position(|l| l.trim_start().starts_with("horizontal:"))
        .expect("the AH-1 vehicle file has a horizontal guidance plane");
    lines[h + 1] = format!("    plugin: {ID}");
    lines[h + 2] = "    params: { look_ahead_m: 5.0 }".to_string();
    let vehicle = dir.join("ah1-pure-pursuit.yaml");
    std::fs::write(&vehicle, lines.join("\n") + "\n").expect("vehicle file written");
    let mission_text = std::fs::read_to_string(support::root().join("missions/ah1m007.yaml"))
        .expect("missions/ah1m007.yaml is readable")
        .replace(
            "horizontal: track_following_strafe",
            &format!("horizontal: {ID}"),
        );
    assert!(
        mission_text.contains(ID),
        "the mission's horizontal mode was not replaced"
    );
    let mission = dir.join("ah1m007-pure-pursuit.yaml");
    std::fs::write(&mission, mission_text).expect("mission written");
    let out_dir = support::scratch("third-party-run");
    let run = support::seahelm(&[
        "run",
        &mission.display().to_string(),
        "--vehicle",
        &vehicle.display().to_string(),
        "--plugin-path",
        &dir_arg,
        "--out",
        &out_dir.display().to_string(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "the mission did not complete with {ID}:\n{}{}",
        support::text(&run.stdout),
        support::text(&run.stderr)
    );
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json written"),
    )
    .expect("summary.json is JSON");
    common::assert_no_timeouts(&summary, "AH1M007 on the third-party guidance");
    assert!(
        summary["plugins"].as_array().is_some_and(|p| p
            .iter()
            .any(|u| u["id"] == ID && u["role"] == "guidance.horizontal")),
        "{ID} did not fly: {}",
        summary["plugins"]
    );

    assert_eq!(
        before,
        fingerprint(&bin),
        "the executive was rebuilt or modified"
    );
}

/// The fenced code blocks of `markdown` under the `## N.` heading whose number is `step`, as
/// (language, text).
fn readme_blocks(markdown: &str, step: u32) -> Vec<(String, String)> {
    let head = format!("## {step}.");
    let section: String = markdown
        .lines()
        .skip_while(|l| !l.starts_with(&head))
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .map(|l| format!("{l}\n"))
        .collect();
    let mut blocks = Vec::new();
    let mut open: Option<(String, String)> = None;
    for l in section.lines() {
        match (&mut open, l.strip_prefix("```")) {
            (None, Some(lang)) => open = Some((lang.trim().to_string(), String::new())),
            (Some(_), Some(_)) => blocks.extend(open.take()),
            (Some((_, text)), None) => {
                text.push_str(l);
                text.push('\n');
            }
            (None, None) => {}
        }
    }
    blocks
}

/// Steps 4 to 6 of the example's README, exactly as written there: its `sh` blocks run by
/// `sh` in a copy of the example folder (with `SEAHELM` the checkout and `HOME` a scratch
/// folder), and its `yaml` block applied to the copied vehicle file. The mission they fly must
/// fly the example plugin, not a standard mode.
#[test]
fn the_readmes_steps_install_select_and_fly_the_example_plugin() {
    let bin = support::seahelm_bin();
    let root = support::root();
    let example = root.join("examples/third-party-guidance");
    let readme = std::fs::read_to_string(example.join("README.md")).expect("the README");
    // Step 2's build, into the test's own target folder.
    let target = root.join("target/third-party-example");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(&cargo)
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(example.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "{}", support::text(&out.stderr));
    // The folder the README's commands run from: the build's output where step 2 leaves it.
    let here = support::scratch("third-party-readme");
    let home = here.join("home");
    std::fs::create_dir_all(here.join("target/release")).unwrap();
    std::fs::create_dir_all(&home).unwrap();
    std::fs::copy(
        target.join("release/libacme_pure_pursuit.so"),
        here.join("target/release/libacme_pure_pursuit.so"),
    )
    .expect("the built plugin");
    // `$SEAHELM/target/release/seahelm` is the binary under test.
    let seahelm_dir = here.join("seahelm-checkout");
    std::fs::create_dir_all(seahelm_dir.join("target/release")).unwrap();
    std::os::unix::fs::symlink(&bin, seahelm_dir.join("target/release/seahelm")).unwrap();
    for part in ["missions", "vehicles"] {
        std::os::unix::fs::symlink(root.join(part), seahelm_dir.join(part)).unwrap();
    }
    let sh = |script: &str| {
        let out = Command::new("sh")
            .args(["-e", "-c", script])
            .current_dir(&here)
            .env("SEAHELM", &seahelm_dir)
            .env("HOME", &home)
            .env_remove("SEAHELM_PLUGIN_PATH")
            .env_remove("RUST_LOG")
            .output()
            .expect("sh runs");
        assert!(
            out.status.success(),
            "README step failed:\n{script}\n{}{}",
            support::text(&out.stdout),
            support::text(&out.stderr)
        );
        support::text(&out.stdout) + &support::text(&out.stderr)
    };
    // 4: install and list.
    let step4 = readme_blocks(&readme, 4);
    assert!(!step4.is_empty(), "step 4 has commands");
    for (lang, script) in &step4 {
        assert_eq!(lang, "sh");
        let said = sh(script);
        assert!(said.contains(ID), "step 4 does not list {ID}:\n{said}");
    }
    // 5: the mission and the vehicle file; the yaml block replaces the vehicle's slot.
    let step5 = readme_blocks(&readme, 5);
    let mut slot = None;
    for (lang, text) in &step5 {
        match lang.as_str() {
            "sh" => {
                sh(text);
            }
            "yaml" => slot = Some(text.clone()),
            other => panic!("step 5 has a `{other}` block"),
        }
    }
    let slot = slot.expect("step 5 shows the vehicle file's slot");
    let slot_lines: Vec<&str> = slot.lines().skip_while(|l| *l != "  horizontal:").collect();
    assert!(slot_lines.len() >= 2, "the slot shown: {slot}");
    let vehicle = here.join("ah1-pure-pursuit.yaml");
    let text = std::fs::read_to_string(&vehicle).expect("step 5 copied the vehicle file");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let h = lines
        .iter()
        .position(|l| l == "  horizontal:")
        .expect("the vehicle file has a horizontal slot");
    let end = (h + 1..lines.len())
        .find(|&i| !lines[i].starts_with("    "))
        .unwrap_or(lines.len());
    lines.splice(h..end, slot_lines.iter().map(|l| l.to_string()));
    std::fs::write(&vehicle, lines.join("\n") + "\n").unwrap();
    // 6: check, fly, report; the check names the example plugin as the horizontal slot.
    let step6 = readme_blocks(&readme, 6);
    assert_eq!(step6.len(), 1, "step 6 is one block of commands");
    let said = sh(&step6[0].1);
    assert!(
        said.contains(&format!("guidance.horizontal: {ID} runs isolated")),
        "step 6's check does not fly {ID}:\n{said}"
    );
    // The same check with the plugin folder given relative to the working folder: the
    // isolated plugin's host process, which starts elsewhere, still finds the file.
    let relative = home.join("seahelm-plugins");
    let relative = relative
        .strip_prefix(&here)
        .expect("home is inside the folder");
    let out = Command::new(&bin)
        .arg("check")
        .arg("ah1m007-pure-pursuit.yaml")
        .arg("--vehicle")
        .arg("ah1-pure-pursuit.yaml")
        .arg("--plugin-path")
        .arg(relative)
        .current_dir(&here)
        .env_remove("SEAHELM_PLUGIN_PATH")
        .output()
        .expect("seahelm check runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "check with a relative --plugin-path:\n{}",
        support::text(&out.stderr)
    );
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(here.join("runs/pure-pursuit/summary.json"))
            .expect("step 6 wrote summary.json"),
    )
    .expect("summary.json is JSON");
    assert_eq!(summary["outcome"], "completed", "{summary}");
    assert!(
        summary["plugins"].as_array().is_some_and(|p| p
            .iter()
            .any(|u| u["id"] == ID && u["role"] == "guidance.horizontal")),
        "{ID} did not fly: {}",
        summary["plugins"]
    );
}
