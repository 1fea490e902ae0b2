//! The pseudo-inverse allocator through this crate's exported root module, in process.
#![allow(clippy::needless_range_loop)]

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;
use seahelm_testkit::allocation::vehicle_file;
use seahelm_vehicle::Vehicle;

#[test]
fn allocates_alr_through_the_boundary() {
    let m = seahelm_allocation::__seahelm_export::module();
    let cat = m.catalogue()().unwrap();
    assert_eq!(cat[0].id.as_str(), "seahelm.allocation.pseudo_inverse");
    assert_eq!(cat[0].role, PluginRole::Allocation);
    let mut a = m.new_allocator()(
        RStr::from("seahelm.allocation.pseudo_inverse"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    let mut p = AllocationProblem::EMPTY;
    p.n = 3;
    p.tcm_columns = Vehicle::load(vehicle_file("alr")).unwrap().tcm_columns();
    p.available[..3].copy_from_slice(&[true; 3]);
    p.force_min_n[..3].copy_from_slice(&[-100.0; 3]);
    p.force_max_n[..3].copy_from_slice(&[100.0; 3]);
    p.dof_selected = [true, false, false, false, true, true];
    // X 30 N, M 3.4 N·m, N 1.7 N·m: propeller 30, sternplane 2, rudder −1.
    p.demand = [30.0, 0.0, 0.0, 0.0, 3.4, 1.7];
    let mut out = AllocationResult::ZERO;
    a.solve(&p, &mut out).unwrap();
    let e = [30.0, -1.0, 2.0];
    for i in 0..3 {
        assert!((out.forces_n[i] - e[i]).abs() < 1e-9, "{:?}", out.forces_n);
    }
    a.reset().unwrap();
}
