//! Fault containment: a plugin that panics on every call is reported with its id, and the
//! executive keeps running (the panic rule of docs/PLUGIN_API.md).

mod common;

use seahelm::host::{FaultCause, Registry, SearchPath};
use seahelm_plugin_api::{ErrorKind, NavState, RegulatorInput, Setpoint, Setpoints};
use serde_json::json;

fn input(time_s: f64, surge_demand: f64, surge: f64) -> RegulatorInput {
    let mut setpoints = Setpoints::INACTIVE;
    setpoints.linear[0] = Setpoint::active(surge_demand);
    let mut nav = NavState::AT_ORIGIN;
    nav.time_s = time_s;
    nav.velocity_body_mps[0] = surge;
    RegulatorInput {
        nav,
        setpoints,
        dt_s: 0.1,
    }
}

fn registry() -> (tempfile::TempDir, Registry) {
    let dir = common::folder_with(&[
        &common::fixture("panicking-plugin"),
        &common::fixture("pd-plugin"),
    ]);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();
    (dir, reg)
}

#[test]
fn a_panicking_plugin_comes_back_as_a_fault_naming_it_and_the_host_carries_on() {
    let (_dir, reg) = registry();
    let mut bad = reg
        .new_regulator("fixture.regulator.panicking", &json!({}))
        .unwrap();
    let mut tau = [0.0; 3];

    let fault = bad.step(&input(12.5, 1.0, 0.0), &mut tau).unwrap_err();
    assert_eq!(&*fault.plugin_id, "fixture.regulator.panicking");
    assert_eq!(fault.call, "step");
    assert!(fault.is_panic(), "{fault}");
    let text = fault.to_string();
    assert!(
        text.contains("fixture.regulator.panicking") && text.contains("t = 12.5 s"),
        "the report names the plugin and carries the panic message: {text}"
    );

    // Poisoned: later calls fail without running the plugin's code again.
    let again = bad.step(&input(12.6, 1.0, 0.0), &mut tau).unwrap_err();
    match &again.cause {
        FaultCause::Panicked(message) => {
            assert!(message.contains("earlier panic"), "{message}");
        }
        other => panic!("expected a panic, got {other:?}"),
    }
    assert!(bad.reset().unwrap_err().is_panic());

    // The executive is still here and other plugins work: PD with k_p = 50, e = 0.5 m/s
    // on the first step (no derivative yet) gives τ_x = 25 N.
    let mut good = reg
        .new_regulator("fixture.regulator.pd", &json!({}))
        .unwrap();
    good.step(&input(12.7, 1.5, 1.0), &mut tau).unwrap();
    assert_eq!(tau, [25.0, 0.0, 0.0]);
}

#[test]
fn a_panic_in_reset_is_contained_too() {
    let (_dir, reg) = registry();
    let mut bad = reg
        .new_regulator("fixture.regulator.panicking", &json!(null))
        .unwrap();
    let fault = bad.reset().unwrap_err();
    assert!(
        fault.is_panic() && fault.to_string().contains("reset"),
        "{fault}"
    );
}

#[test]
fn an_error_value_from_the_plugin_is_a_fault_not_a_panic() {
    let (_dir, reg) = registry();
    let mut pd = reg
        .new_regulator("fixture.regulator.pd", &json!({}))
        .unwrap();
    let mut bad_dt = input(0.0, 1.0, 0.0);
    bad_dt.dt_s = 0.0;
    let fault = pd.step(&bad_dt, &mut [0.0; 3]).unwrap_err();
    assert!(!fault.is_panic());
    assert!(
        matches!(&fault.cause, FaultCause::Error(e) if e.kind == ErrorKind::InvalidInput),
        "{fault}"
    );
}

#[test]
fn a_non_finite_output_is_a_fault() {
    let (_dir, reg) = registry();
    let mut pd = reg
        .new_regulator("fixture.regulator.pd", &json!({}))
        .unwrap();
    // A NaN measurement propagates through k_p·e; the clamp keeps NaN, so the output is NaN.
    let fault = pd
        .step(&input(0.0, 1.0, f64::NAN), &mut [0.0; 3])
        .unwrap_err();
    assert_eq!(
        fault.cause,
        FaultCause::NonFinite("output component 0"),
        "{fault}"
    );
    assert!(fault.to_string().contains("fixture.regulator.pd"));
}

#[test]
fn pd_steps_match_the_law_worked_by_hand() {
    let (_dir, reg) = registry();
    let mut pd = reg
        .new_regulator(
            "fixture.regulator.pd",
            &json!({"kp": 50, "kd": 5, "max_force_n": 20}),
        )
        .unwrap();
    let mut tau = [0.0; 3];
    // e = 1.5 − 1.0 = 0.5 → 50·0.5 = 25 N, saturated at 20 N.
    pd.step(&input(0.0, 1.5, 1.0), &mut tau).unwrap();
    assert_eq!(tau[0], 20.0);
    // e = 1.5 − 1.2 = 0.3, ė = (0.3 − 0.5)/0.1 = −2 → 50·0.3 + 5·(−2) = 5 N.
    pd.step(&input(0.1, 1.5, 1.2), &mut tau).unwrap();
    assert!((tau[0] - 5.0).abs() < 1e-12, "{tau:?}");
}

/// Autosub5 with its velocity regulator replaced by the fixture that panics at
/// `panic_at_s`, without a fallback, and a transect at 30 m whose health checks do not
/// include `plugin`. Returns the scratch folder holding the plugin, `vehicle.yaml` and
/// `mission.yaml`.
fn autosub5_losing_its_velocity_regulator(plugin_check: Option<&str>) -> tempfile::TempDir {
    autosub5_with_velocity_fallback(plugin_check, "")
}

/// [`autosub5_losing_its_velocity_regulator`] with `fallback` (YAML lines of the velocity
/// slot, indented by four spaces, or "") and the PD fixture beside the plugin.
fn autosub5_with_velocity_fallback(
    plugin_check: Option<&str>,
    fallback: &str,
) -> tempfile::TempDir {
    let dir = common::folder_with(&[
        &common::fixture("panics-later"),
        &common::fixture("pd-plugin"),
    ]);
    let vehicle = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml"))
        .expect("the Autosub5 vehicle file");
    let (head, rest) = vehicle
        .split_once("  velocity:\n")
        .expect("a velocity regulator slot");
    let (_, tail) = rest
        .split_once("  orientation:\n")
        .expect("an orientation regulator slot after it");
    let vehicle = format!(
        "{head}  velocity:\n    plugin: fixture.regulator.panics_later\n    \
         params: {{ kp: 300.0, panic_at_s: 300.0 }}\n{fallback}  orientation:\n{tail}"
    );
    std::fs::write(dir.path().join("vehicle.yaml"), vehicle).unwrap();
    let check = plugin_check
        .map(|action| format!("  - check: {{plugin: {{}}}}\n    action: {action}\n"))
        .unwrap_or_default();
    let mission = format!(
        "name: LOST-REGULATOR\nvehicle: autosub5\norigin: {{lat: 50.1667, lon: -7.0833}}\n\
         defaults:\n  speed: 1.1 m/s\n  depth: 30 m\n  depth_tolerance: 5 m\n  \
         acceptance_radius: 50 m\n  pitch_min: -15 deg\n  pitch_max: 15 deg\n  \
         look_ahead: 50 m\n  modes:\n    frontal: frontal_disabled\n    \
         vertical: flight_depth\n    horizontal: track_following\n\
         health:\n{check}  - check: {{mission_timeout: {{limit: 2 h}}}}\n    action: abort\n\
         tree:\n  sequence:\n    children:\n      \
         - track: {{name: out, from: {{north: 0 m, east: 0 m}}, to: {{north: 3000 m, east: 0 m}}}}\n\
         simulation:\n  seabed:\n    flat: {{depth: 100 m}}\n  max_time: 2 h\n"
    );
    std::fs::write(dir.path().join("mission.yaml"), mission).unwrap();
    dir
}

fn run_in(dir: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mission = dir.join("mission.yaml");
    let vehicle = dir.join("vehicle.yaml");
    let pp = common::plugin_path(dir);
    let mut args = vec![
        mission.to_str().unwrap(),
        "--vehicle",
        vehicle.to_str().unwrap(),
        pp[0].as_str(),
        pp[1].as_str(),
    ];
    args.splice(0..0, extra.iter().copied());
    common::seahelm(&args)
}

#[test]
fn a_regulator_lost_without_a_fallback_raises_the_emergency_and_the_vehicle_surfaces() {
    let dir = autosub5_losing_its_velocity_regulator(None);
    let out = dir.path().join("out");
    let o = run_in(dir.path(), &["run", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json is written"),
    )
    .unwrap();
    assert_eq!(s["outcome"], "emergency", "{s:#}");
    let events = s["events"].as_array().unwrap();
    let find = |kind: &str| {
        events
            .iter()
            .find(|e| e["kind"] == kind)
            .unwrap_or_else(|| panic!("no {kind} event in {events:#?}"))
    };
    let failed = find("plugin_failed");
    assert_eq!(failed["t"], 300.0, "{failed}");
    let detail = failed["detail"].as_str().unwrap();
    assert!(
        detail.contains("regulator.velocity")
            && detail.contains("fixture.regulator.panics_later")
            && detail.contains("no fallback left"),
        "{detail}"
    );
    // The default `plugin` check trips on the next tick, with the emergency.
    let tripped = find("health_tripped");
    assert!(
        tripped["detail"]
            .as_str()
            .unwrap()
            .contains("plugin (default): tripped, countermeasure emergency"),
        "{tripped}"
    );
    assert!(tripped["t"].as_f64().unwrap() <= 300.1 + 1e-9, "{tripped}");
    find("emergency_surfaced");
    assert!(
        s["final_position_ned_m"][2].as_f64().unwrap() <= 0.5,
        "{s:#}"
    );
    // It was submerged when the regulator died: the dive had reached its depth.
    assert!(s["sim_time_s"].as_f64().unwrap() > 300.0);
}

#[test]
fn the_mission_plugin_check_replaces_the_default_emergency() {
    // With `plugin: {action: abort}` the helm aborts instead: the abort branch flies through
    // the chain (the default abort surfaces the vehicle).
    let dir = autosub5_losing_its_velocity_regulator(Some("abort"));
    let out = dir.path().join("out");
    let o = run_in(dir.path(), &["run", "--out", out.to_str().unwrap()]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_ne!(s["outcome"], "completed", "{}", common::stderr(&o));
    let kinds: Vec<&str> = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"abort_started"), "{kinds:?}");
    assert!(!kinds.contains(&"emergency"), "{kinds:?}");
}

#[test]
fn check_warns_for_a_third_party_slot_with_neither_fallback_nor_plugin_check() {
    let dir = autosub5_losing_its_velocity_regulator(None);
    let o = run_in(dir.path(), &["check"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains(": warning: ")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("regulator.velocity: `fixture.regulator.panics_later`")
            && warnings[0].contains("no fallback"),
        "{err}"
    );
    // A `plugin` health check answers for it: no warning.
    let dir = autosub5_losing_its_velocity_regulator(Some("warn"));
    let o = run_in(dir.path(), &["check"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(
        !common::stderr(&o).contains("warning"),
        "{}",
        common::stderr(&o)
    );
}

#[test]
fn a_fallback_runs_on_its_own_parameters_never_the_primarys() {
    // The primary's `panic_at_s` is no parameter of the PD fixture: given the primary's
    // parameters, the fallback could not even be built.
    for fallback in [
        "    fallback: fixture.regulator.pd\n",
        "    fallback: {plugin: fixture.regulator.pd, params: {kp: 2000.0, kd: 0.0}}\n",
    ] {
        let dir = autosub5_with_velocity_fallback(None, fallback);
        let o = run_in(dir.path(), &["check"]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{fallback}: {}",
            common::stderr(&o)
        );
        // With a fallback the slot is guarded: no warning.
        assert!(
            !common::stderr(&o).contains("warning"),
            "{}",
            common::stderr(&o)
        );
    }
    // A parameter of the fallback's own is checked against the fallback's schema.
    let dir = autosub5_with_velocity_fallback(
        None,
        "    fallback: {plugin: fixture.regulator.pd, params: {panic_at_s: 1.0}}\n",
    );
    let o = run_in(dir.path(), &["check"]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains("panic_at_s"),
        "{}",
        common::stderr(&o)
    );
    // Flown: at 300 s the fallback takes over and the mission completes on it.
    let dir = autosub5_with_velocity_fallback(
        None,
        "    fallback: {plugin: fixture.regulator.pd, params: {kp: 2000.0, kd: 0.0}}\n",
    );
    let out = dir.path().join("out");
    let o = run_in(dir.path(), &["run", "--out", out.to_str().unwrap()]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["outcome"], "completed", "{}", common::stderr(&o));
    let fault = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "plugin_fault")
        .expect("a plugin_fault event");
    assert!(
        fault["detail"]
            .as_str()
            .unwrap()
            .contains("fallback `fixture.regulator.pd` takes over"),
        "{fault}"
    );
    common::assert_no_timeouts(&s, "the fallback flight");
}
