//! Loads the real `.so` this crate builds (cargo builds the cdylib beside the test binaries)
//! through abi_stable's layout check, and lists its catalogue.

use seahelm_plugin_api::abi_stable::library::RootModule;
use seahelm_plugin_api::SeahelmModuleRef;

#[test]
fn the_built_library_loads_and_lists_its_plugins() {
    let module = seahelm_testkit::load_own_so("seahelm_wls_allocation");
    let ids: Vec<String> = module.catalogue()()
        .unwrap()
        .iter()
        .map(|i| i.id.to_string())
        .collect();
    assert_eq!(ids, EXPECTED);
    assert_eq!(SeahelmModuleRef::NAME, "seahelm_plugin");
}
const EXPECTED: [&str; 1] = ["seahelm.allocation.wls"];
