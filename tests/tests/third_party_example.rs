//! The plugin author's first hour: the example third-party plugin in
//! `examples/third-party-guidance/` builds on its own, in its own target folder, *after* the
//! executive; passes `seahelm conformance`; shows up in `seahelm plugins --plugin-path DIR`;
//! flies a mission selected by a vehicle file; and the executive is never rebuilt.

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
