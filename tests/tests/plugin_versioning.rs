//! Versioning (docs/PLUGIN_API.md "Versioning"): a plugin built against an
//! older minor version of the API keeps loading; another major version is refused with both
//! versions named.

mod common;

use seahelm::host::library::Layout;
use seahelm::host::{host_api_version, LoadedModule, PluginLoadError, Registry, SearchPath};
use seahelm_plugin_api::{NavState, RegulatorInput, Setpoint, Setpoints, API_VERSION};
use serde_json::json;

fn surge_demand(demand: f64, measured: f64) -> RegulatorInput {
    let mut setpoints = Setpoints::INACTIVE;
    setpoints.linear[0] = Setpoint::active(demand);
    let mut nav = NavState::AT_ORIGIN;
    nav.velocity_body_mps = [measured, 0.3, 0.1];
    RegulatorInput {
        nav,
        setpoints,
        dt_s: 0.1,
    }
}

#[test]
fn a_plugin_built_against_api_1_0_loads_constructs_and_steps() {
    assert!(
        API_VERSION.1 >= 1,
        "the host must be newer than 1.0 for this test to mean anything"
    );
    let so = common::fixture("old-minor-plugin");
    let dir = common::folder_with(&[&so]);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();

    let d = reg.get("fixture.regulator.old_minor").expect("listed");
    assert_eq!(d.api_version, (1, 0, 0));
    assert_eq!(
        reg.panic_strategy("fixture.regulator.old_minor").unwrap(),
        seahelm::host::PanicStrategy::Unknown,
        "1.0 had no build_info"
    );

    let mut r = reg
        .new_regulator("fixture.regulator.old_minor", &json!({"gain": 3.0}))
        .unwrap();
    assert_eq!(reg.modules()[0].build_info(), None, "1.0 had no build_info");
    let mut tau = [f64::NAN; 3];
    r.step(&surge_demand(2.0, 0.5), &mut tau).unwrap();
    // τ_x = k·(u_d − u) = 3 · (2.0 − 0.5) = 4.5 N; sway and heave inactive → 0.
    assert_eq!(tau, [4.5, 0.0, 0.0]);
}

#[test]
fn a_plugin_built_against_api_1_1_loads_constructs_and_steps_and_has_no_links() {
    assert!(
        API_VERSION.1 >= 2,
        "the host must be newer than 1.1 for this test to mean anything"
    );
    let so = common::fixture("minor-1-1-plugin");
    let dir = common::folder_with(&[&so]);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();
    let id = "fixture.regulator.minor_1_1";
    assert_eq!(reg.get(id).expect("listed").api_version, (1, 1, 0));
    assert_eq!(
        reg.panic_strategy(id).unwrap(),
        seahelm::host::PanicStrategy::Unwind,
        "1.1 records its panic strategy"
    );
    assert!(reg.links().is_empty(), "1.1 had no link plugins");
    let mut r = reg.new_regulator(id, &json!({"gain": 2.0})).unwrap();
    let mut tau = [f64::NAN; 3];
    r.step(&surge_demand(2.0, 0.5), &mut tau).unwrap();
    // τ_x = k·(u_d − u) = 2 · (2.0 − 0.5) = 3.0 N; sway and heave inactive → 0.
    assert_eq!(tau, [3.0, 0.0, 0.0]);
    // Checked against the current root module (two more prefix fields), abi_stable would
    // refuse it: the frozen 1.1 layout is what lets it load.
    let path = dir.path().join(so.file_name().unwrap());
    let err = LoadedModule::load_with(&path, Layout::ForceCurrent).unwrap_err();
    assert!(
        matches!(err, PluginLoadError::AbiIncompatible { .. }),
        "expected an ABI incompatibility, got {err}"
    );
}

#[test]
fn without_the_frozen_1_0_layout_abi_stable_refuses_the_old_plugin() {
    // Upstream issue #118: checked against the 1.1 root module (one more prefix field),
    // abi_stable rejects a 1.0 library. This is why the loader picks the layout by version.
    let so = common::fixture("old-minor-plugin");
    let dir = common::folder_with(&[&so]);
    let path = dir.path().join(so.file_name().unwrap());
    let err = LoadedModule::load_with(&path, Layout::ForceCurrent).unwrap_err();
    let PluginLoadError::AbiIncompatible { summary, .. } = &err else {
        panic!("expected an ABI incompatibility, got {err}");
    };
    assert!(summary.contains("Error:"), "{summary}");
    let text = err.to_string();
    assert!(
        text.contains("1.0.0") && text.contains(&host_api_version()),
        "{text}"
    );
    assert!(
        text.lines().count() < 12,
        "the operator sees a summary, not the report:\n{text}"
    );
}

#[test]
fn a_major_mismatch_is_refused_naming_both_versions() {
    let so = common::fixture("major-2-plugin");
    let dir = common::folder_with(&[&so]);
    let out = common::seahelm(&[
        "plugins",
        &common::plugin_path(dir.path())[0],
        &common::plugin_path(dir.path())[1],
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = common::stderr(&out);
    assert!(err.contains("libseahelm_fixture_major_2.so"), "{err}");
    assert!(err.contains("2.0.0"), "names the file's version: {err}");
    assert!(
        err.contains(&host_api_version()),
        "names the host's version: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn the_catalogue_shows_the_api_version_of_each_file() {
    let old = common::fixture("old-minor-plugin");
    let new = common::fixture("pd-plugin");
    let dir = common::folder_with(&[&old, &new]);
    let pp = common::plugin_path(dir.path());
    let out = common::seahelm(&["plugins", "--json", &pp[0], &pp[1]]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let list: serde_json::Value = serde_json::from_str(&common::stdout(&out)).unwrap();
    let api_of = |id: &str| {
        list.as_array()
            .unwrap()
            .iter()
            .find(|p| p["id"] == id)
            .map(|p| p["api_version"].clone())
    };
    assert_eq!(api_of("fixture.regulator.old_minor"), Some(json!("1.0.0")));
    assert_eq!(
        api_of("fixture.regulator.pd"),
        Some(json!(host_api_version()))
    );
}
