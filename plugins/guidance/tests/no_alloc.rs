//! The tick path allocates nothing: after construction and a first call, every mode steps
//! through the exported module (the FFI box and panic guard included) without a heap allocation.

seahelm_testkit::counting_allocator!();

use seahelm_testkit::allocations;

use seahelm_plugin_api::abi_stable::std_types::{ROption, RStr};
use seahelm_plugin_api::*;

#[test]
fn guidance_steps_do_not_allocate() {
    let m = seahelm_guidance::__seahelm_export::module();
    let ids: Vec<String> = m.catalogue()()
        .unwrap()
        .iter()
        .map(|i| i.id.to_string())
        .collect();
    let mut input = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    };
    input.nav.position_ned_m = [20.0, 5.0, 3.0];
    input.goal.destination_ne_m = [100.0, 0.0];
    input.goal.target_depth_m = 10.0;
    input.goal.heading_rad = ROption::RSome(0.3);
    for id in &ids {
        let params = if id.contains("track") {
            r#"{"integral_gain_per_s": 0.01}"#
        } else {
            ""
        };
        let mut g = m.new_guidance()(
            RStr::from(id.as_str()),
            RStr::from(params),
            HostServices::SILENT,
        )
        .unwrap();
        let mut out = PlaneOutput::INACTIVE;
        g.step(&input, &mut out).unwrap();
        let before = allocations();
        for k in 0..100 {
            input.nav.position_ned_m[0] = 20.0 + k as f64;
            g.step(&input, &mut out).unwrap();
        }
        g.reset().unwrap();
        assert_eq!(allocations(), before, "{id} allocated on the tick path");
    }
}
