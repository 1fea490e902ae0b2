//! The tick path allocates nothing: the regulators step through the exported module without
//! a heap allocation after construction.

seahelm_testkit::counting_allocator!();

use seahelm_testkit::allocations;

use seahelm_plugin_api::abi_stable::std_types::RStr;
use seahelm_plugin_api::*;

#[test]
fn regulator_steps_do_not_allocate() {
    let m = seahelm_control::__seahelm_export::module();
    let mut input = RegulatorInput {
        nav: NavState::AT_ORIGIN,
        setpoints: Setpoints::INACTIVE,
        dt_s: 0.1,
    };
    input.setpoints.linear = [Setpoint::active(1.0); 3];
    input.setpoints.angular = [Setpoint::active(0.2); 3];
    for id in [
        "seahelm.regulator.velocity_pid",
        "seahelm.regulator.orientation_pid",
    ] {
        let mut r = m.new_regulator()(
            RStr::from(id),
            RStr::from(r#"{"ki": [1, 1, 1], "kd": [1, 1, 1]}"#),
            HostServices::SILENT,
        )
        .unwrap();
        let mut out = [0.0; 3];
        r.step(&input, &mut out).unwrap();
        let before = allocations();
        for k in 0..100 {
            input.nav.euler_rad[2] = 0.01 * k as f64;
            input.nav.velocity_body_mps[0] = 0.01 * k as f64;
            r.step(&input, &mut out).unwrap();
        }
        r.reset().unwrap();
        assert_eq!(allocations(), before, "{id} allocated on the tick path");
    }
}
