//! The export layer, in process: the catalogue, parameter validation at construction, and a
//! panic turned into an error value instead of reaching the FFI boundary.

use seahelm_plugin_api::abi_stable::std_types::{RResult, RStr};
use seahelm_plugin_api::*;

struct Echo {
    gain: f64,
}

impl Plugin for Echo {
    const ID: &'static str = "test.regulator.echo";
    const ROLE: PluginRole = PluginRole::RegulatorVelocity;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str = "force = gain × surge set-point";
    const PARAMS: &'static [ParamSpec] = &[ParamSpec::number(
        "gain",
        "N·s/m",
        2.0,
        0.0,
        10.0,
        "proportional gain",
    )];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(Echo {
            gain: params.f64("gain")?,
        })
    }
}

impl Regulator for Echo {
    fn step(&mut self, input: &RegulatorInput) -> Result<Vec3, PluginError> {
        Ok([self.gain * input.setpoints.linear[0].value, 0.0, 0.0])
    }
}

struct Bomb;

impl Plugin for Bomb {
    const ID: &'static str = "test.regulator.bomb";
    const ROLE: PluginRole = PluginRole::RegulatorVelocity;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str = "panics on every step";
    const PARAMS: &'static [ParamSpec] = &[];

    fn new(_: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(Bomb)
    }
}

impl Regulator for Bomb {
    fn step(&mut self, _: &RegulatorInput) -> Result<Vec3, PluginError> {
        panic!("boom")
    }
}

export_plugins! {
    regulator: Echo,
    regulator: Bomb,
}

fn input(surge: f64) -> RegulatorInput {
    let mut sp = Setpoints::INACTIVE;
    sp.linear[0] = Setpoint::active(surge);
    RegulatorInput {
        nav: NavState::AT_ORIGIN,
        setpoints: sp,
        dt_s: 0.1,
    }
}

#[test]
fn catalogue_lists_both_with_schemas() {
    let m = __seahelm_export::module();
    let cat = m.catalogue()().unwrap();
    let ids: Vec<_> = cat.iter().map(|i| i.id.as_str()).collect();
    assert_eq!(ids, ["test.regulator.echo", "test.regulator.bomb"]);
    let schema: serde_json::Value = serde_json::from_str(cat[0].params_schema.as_str()).unwrap();
    assert_eq!(schema["properties"]["gain"]["maximum"], 10.0);
}

#[test]
fn constructs_steps_and_rejects_bad_parameters() {
    let m = __seahelm_export::module();
    let mut r = m.new_regulator()(
        RStr::from("test.regulator.echo"),
        RStr::from(r#"{"gain": 3}"#),
        HostServices::SILENT,
    )
    .unwrap();
    let mut out = [0.0; 3];
    r.step(&input(1.5), &mut out).unwrap();
    assert_eq!(out, [4.5, 0.0, 0.0]);

    let err = match m.new_regulator()(
        RStr::from("test.regulator.echo"),
        RStr::from(r#"{"gain": 30}"#),
        HostServices::SILENT,
    ) {
        RResult::RErr(e) => e,
        RResult::ROk(_) => panic!("gain 30 accepted"),
    };
    assert_eq!(err.kind, ErrorKind::InvalidParameter);
    assert!(err.message.contains("gain"), "{}", err.message);

    assert!(m.new_guidance()(
        RStr::from("test.regulator.echo"),
        RStr::from(""),
        HostServices::SILENT
    )
    .is_err());
    assert!(m.new_regulator()(
        RStr::from("test.nope"),
        RStr::from(""),
        HostServices::SILENT
    )
    .is_err());
}

#[test]
fn a_panic_comes_back_as_an_error_and_poisons_the_instance() {
    let m = __seahelm_export::module();
    let mut r = m.new_regulator()(
        RStr::from("test.regulator.bomb"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    let mut out = [0.0; 3];
    let e = r.step(&input(1.0), &mut out).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Panic);
    assert!(
        e.message.contains("boom") && e.message.contains("test.regulator.bomb"),
        "{}",
        e.message
    );
    let again = r.step(&input(1.0), &mut out).unwrap_err();
    assert!(again.message.contains("earlier panic"));
}

#[test]
fn the_exported_symbol_is_the_one_abi_stable_looks_up() {
    assert_eq!(
        seahelm_plugin_api::abi_stable::library::ROOT_MODULE_LOADER_NAME,
        "_1as_0lib_1header_0root_bmodule_bloader"
    );
}
