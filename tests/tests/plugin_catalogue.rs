//! `seahelm plugins [--json]`: the catalogue from the plugins' own
//! self-description, honouring `--plugin-path` and `SEAHELM_PLUGIN_PATH`.

mod common;

use serde_json::Value;
use std::collections::BTreeSet;

fn json_list(out: &std::process::Output) -> Vec<Value> {
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(out));
    let v: Value = serde_json::from_str(&common::stdout(out)).expect("stdout is JSON");
    v.as_array().expect("a JSON list").clone()
}

#[test]
fn the_default_catalogue_is_the_standard_plugins_and_nothing_else() {
    let list = json_list(&common::seahelm(&["plugins", "--json"]));
    let bin_dir = common::seahelm_bin().parent().unwrap().to_path_buf();
    let kinds: BTreeSet<&str> = list.iter().filter_map(|p| p["kind"].as_str()).collect();
    assert!(list.len() >= 10, "{} plugins: {list:#?}", list.len());
    assert_eq!(
        kinds,
        BTreeSet::from([
            "allocation",
            "avoidance",
            "effector",
            "guidance",
            "link",
            "regulator"
        ])
    );
    for p in &list {
        let id = p["id"].as_str().unwrap();
        assert!(
            !id.starts_with("fixture.") && !id.starts_with("test."),
            "a test plugin is on the default path: {id}"
        );
        let file = p["file"].as_str().unwrap();
        assert!(
            !file.contains("target/fixtures") && file.starts_with(bin_dir.to_str().unwrap()),
            "{id} comes from {file}"
        );
        assert!(
            p["version"].is_string() && p["description"].is_string(),
            "{p}"
        );
    }
}

#[test]
fn plugin_path_lists_each_plugin_with_id_kind_version_file_and_parameters() {
    let pd = common::fixture("pd-plugin");
    let dir = common::folder_with(&[&pd]);
    let pp = common::plugin_path(dir.path());
    let list = json_list(&common::seahelm(&["plugins", "--json", &pp[0], &pp[1]]));
    let p = list
        .iter()
        .find(|p| p["id"] == "fixture.regulator.pd")
        .expect("the fixture is listed");
    assert_eq!(p["kind"], "regulator");
    assert_eq!(p["role"], "velocity");
    assert_eq!(p["version"], "0.1.0");
    assert_eq!(
        p["file"].as_str(),
        dir.path().join("libseahelm_fixture_pd.so").to_str()
    );
    let kp = p["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|q| q["name"] == "kp")
        .expect("kp is described");
    assert_eq!(kp["unit"], "N·s/m");
    assert_eq!(kp["default"], 50.0);
    assert_eq!(
        (kp["minimum"].as_f64(), kp["maximum"].as_f64()),
        (Some(0.0), Some(10000.0))
    );
}

#[test]
fn the_text_catalogue_shows_parameters_with_unit_range_and_default() {
    let dir = common::folder_with(&[&common::fixture("pd-plugin")]);
    let pp = common::plugin_path(dir.path());
    let out = common::seahelm(&["plugins", &pp[0], &pp[1]]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let text = common::stdout(&out);
    assert!(
        text.contains("fixture.regulator.pd  regulator/velocity  v0.1.0"),
        "{text}"
    );
    assert!(
        text.contains("- max_force_n: a number in [1.0, 100000.0] N, default 500.0"),
        "{text}"
    );
}

#[test]
fn seahelm_plugin_path_is_honoured() {
    let a = common::folder_with(&[&common::fixture("pd-plugin")]);
    let b = common::folder_with(&[&common::fixture("old-minor-plugin")]);
    let joined = std::env::join_paths([a.path(), b.path()]).unwrap();
    let out = common::seahelm_cmd(&["plugins", "--json"])
        .env("SEAHELM_PLUGIN_PATH", joined)
        .output()
        .unwrap();
    let ids: BTreeSet<String> = json_list(&out)
        .iter()
        .filter_map(|p| p["id"].as_str().map(str::to_string))
        .filter(|id| id.starts_with("fixture."))
        .collect();
    assert_eq!(
        ids,
        BTreeSet::from([
            "fixture.regulator.old_minor".into(),
            "fixture.regulator.pd".into()
        ])
    );
}

#[test]
fn the_executable_folder_is_searched_and_foreign_libraries_there_are_skipped() {
    // An installed layout: seahelm, a plugin and an unrelated library side by side.
    let dir = common::folder_with(&[&common::seahelm_bin(), &common::fixture("pd-plugin")]);
    std::fs::write(dir.path().join("libunrelated.so"), "not a plugin\n").unwrap();
    let out = std::process::Command::new(dir.path().join("seahelm"))
        .args(["-vv", "plugins", "--json"])
        .env_remove("SEAHELM_PLUGIN_PATH")
        .env_remove("RUST_LOG")
        .output()
        .unwrap();
    let list = json_list(&out);
    let ids: Vec<&str> = list.iter().filter_map(|p| p["id"].as_str()).collect();
    assert_eq!(ids, ["fixture.regulator.pd"]);
    let log = common::stderr(&out);
    assert!(
        log.contains("libunrelated.so") && log.contains("skipped"),
        "{log}"
    );
}
