//! The tick path allocates nothing: once the pseudo-inverse is cached for an epoch, solving
//! through the exported module allocates no heap memory.

seahelm_testkit::counting_allocator!();

use seahelm_testkit::allocations;

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;
use seahelm_testkit::allocation::vehicle_file;
use seahelm_vehicle::Vehicle;

#[test]
fn cached_allocation_steps_do_not_allocate() {
    let m = seahelm_allocation::__seahelm_export::module();
    let mut a = m.new_allocator()(
        RStr::from("seahelm.allocation.pseudo_inverse"),
        RStr::from(""),
        HostServices::SILENT,
    )
    .unwrap();
    let mut p = AllocationProblem::EMPTY;
    p.n = 6;
    p.tcm_columns = Vehicle::load(vehicle_file("autosub5"))
        .unwrap()
        .tcm_columns();
    p.available[..6].copy_from_slice(&[true; 6]);
    p.force_min_n[..6].copy_from_slice(&[-50.0; 6]);
    p.force_max_n[..6].copy_from_slice(&[50.0; 6]);
    p.dof_selected = [true, false, false, false, true, true];
    let mut out = AllocationResult::ZERO;
    a.solve(&p, &mut out).unwrap();
    let before = allocations();
    for k in 0..100 {
        p.demand = [k as f64, 0.0, 0.0, 0.0, 0.1 * k as f64, -0.05 * k as f64];
        a.solve(&p, &mut out).unwrap();
    }
    // A new epoch (an actuator lost) recomputes in place, also without allocating.
    p.available[2] = false;
    p.configuration_epoch += 1;
    a.solve(&p, &mut out).unwrap();
    assert_eq!(
        allocations(),
        before,
        "the allocator allocated on the tick path"
    );
}
