//! Loads the real `.so` this crate builds (cargo builds the cdylib beside the test binaries)
//! through abi_stable's layout check, and lists its catalogue.

use seahelm_plugin_api::abi_stable::library::{lib_header_from_path, RootModule};
use seahelm_plugin_api::SeahelmModuleRef;
use std::path::PathBuf;

/// lib<crate>.so beside this test binary in target/<profile>/deps/ (where `cargo test`
/// leaves it), else in target/<profile>/ (where `cargo build` copies it).
fn library() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let deps = exe
        .parent()
        .expect("test binary inside target/<profile>/deps");
    let name = format!(
        "{}{}{}",
        std::env::consts::DLL_PREFIX,
        "seahelm_wls_allocation",
        std::env::consts::DLL_SUFFIX
    );
    let beside = deps.join(&name);
    match deps.parent() {
        Some(profile) if !beside.exists() => profile.join(name),
        _ => beside,
    }
}

#[test]
fn the_built_library_loads_and_lists_its_plugins() {
    let path = library();
    assert!(path.exists(), "{} was not built", path.display());
    let header = lib_header_from_path(&path).expect("a seahelm plugin library");
    let module = header
        .init_root_module::<SeahelmModuleRef>()
        .expect("layout compatible with this API");
    let ids: Vec<String> = module.catalogue()()
        .unwrap()
        .iter()
        .map(|i| i.id.to_string())
        .collect();
    assert_eq!(ids, EXPECTED);
    assert_eq!(SeahelmModuleRef::NAME, "seahelm_plugin");
}
const EXPECTED: [&str; 1] = ["seahelm.allocation.wls"];
