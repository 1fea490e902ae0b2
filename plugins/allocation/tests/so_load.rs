//! The real `.so` this crate builds (cargo puts it beside the test binary in `deps/`), loaded
//! with abi_stable's layout check as the executive loads it, and one call through it.

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

fn module() -> SeahelmModuleRef {
    seahelm_testkit::load_own_so("seahelm_allocation")
}

#[test]
fn the_shared_library_loads_and_runs() {
    let m = module();
    let mut a = m.new_allocator()(
        RStr::from("seahelm.allocation.pseudo_inverse"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    // ALR: propeller [1,0,0,0,0,0], rudder [0,1,0,0,0,−1.7], sternplane [0,0,1,0,1.7,0].
    let mut p = AllocationProblem::EMPTY;
    p.n = 3;
    p.tcm_columns[0] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    p.tcm_columns[1] = [0.0, 1.0, 0.0, 0.0, 0.0, -1.7];
    p.tcm_columns[2] = [0.0, 0.0, 1.0, 0.0, 1.7, 0.0];
    p.available[..3].copy_from_slice(&[true; 3]);
    p.force_min_n[..3].copy_from_slice(&[-100.0; 3]);
    p.force_max_n[..3].copy_from_slice(&[100.0; 3]);
    p.dof_selected = [true, false, false, false, true, true];
    // X 30 N, M 3.4 N·m, N 1.7 N·m: propeller 30, rudder −1, sternplane 2.
    p.demand = [30.0, 0.0, 0.0, 0.0, 3.4, 1.7];
    let mut out = AllocationResult::ZERO;
    a.solve(&p, &mut out).unwrap();
    for (f, e) in out.forces_n.iter().zip([30.0, -1.0, 2.0]) {
        assert!((f - e).abs() < 1e-9, "{:?}", out.forces_n);
    }
}
