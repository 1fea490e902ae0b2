//! The real `.so` this crate builds (cargo puts it beside the test binary in `deps/`), loaded
//! with abi_stable's layout check as the executive loads it, and one call through it.

use seahelm_plugin_api::abi_stable::library::lib_header_from_path;
use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

fn module() -> SeahelmModuleRef {
    let exe = std::env::current_exe().unwrap();
    let path = exe.parent().unwrap().join(format!(
        "{}seahelm_effectors{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    lib_header_from_path(&path)
        .and_then(|h| h.init_root_module::<SeahelmModuleRef>())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_shared_library_loads_and_runs() {
    let m = module();
    let mut t = m.new_effector()(
        RStr::from("seahelm.effector.thruster"),
        RStr::from(r#"{"k": 0.04}"#),
        HostServices::SILENT,
    )
    .unwrap();
    let flow = FlowState {
        speed_mps: 1.0,
        density_kgpm3: 1025.0,
    };
    // 0.04 × 50 × 50 = 100 N, and back.
    assert_eq!(t.force(50.0, &flow).unwrap(), 100.0);
    assert_eq!(t.command(100.0, &flow).unwrap(), 50.0);
}
