//! The plugin through its exported module, in process: catalogue, parameter validation at
//! construction, and a solve through the ABI object.
// Parallel per-effector arrays are indexed by effector number, as in the problem type.
#![allow(clippy::needless_range_loop)]

mod common;

use seahelm_plugin_api::abi_stable::std_types::{RResult, RStr};
use seahelm_plugin_api::*;
use seahelm_wls_allocation::__seahelm_export;

fn new(params: &str) -> RResult<AllocatorBox, PluginError> {
    __seahelm_export::module().new_allocator()(
        RStr::from("seahelm.allocation.wls"),
        RStr::from(params),
        HostServices::SILENT,
    )
}

#[test]
fn the_catalogue_describes_the_plugin_and_its_parameters() {
    let cat = __seahelm_export::module().catalogue()().unwrap();
    assert_eq!(cat.len(), 1);
    assert_eq!(cat[0].id.as_str(), "seahelm.allocation.wls");
    assert_eq!(cat[0].role, PluginRole::Allocation);
    let s: serde_json::Value = serde_json::from_str(cat[0].params_schema.as_str()).unwrap();
    let props = &s["properties"];
    assert_eq!(props["gamma"]["default"], 1e6);
    assert_eq!(props["max_iterations"]["default"], 20);
    assert_eq!(props["rate_limit_n_per_s"]["x-unit"], "N/s");
    assert_eq!(props["dt_s"]["x-unit"], "s");
    assert_eq!(props["preferred_force_n"]["maxItems"], MAX_EFFECTORS);
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    for (params, name) in [
        (r#"{"gamma": 0}"#, "gamma"),
        (r#"{"max_iterations": 0}"#, "max_iterations"),
        (r#"{"rate_limit_n_per_s": [1, -2]}"#, "rate_limit_n_per_s"),
        (r#"{"dt_s": "fast"}"#, "dt_s"),
    ] {
        match new(params) {
            RResult::RErr(e) => {
                assert_eq!(e.kind, ErrorKind::InvalidParameter);
                assert!(e.message.contains(name), "{params}: {}", e.message);
            }
            RResult::ROk(_) => panic!("{params} accepted"),
        }
    }
}

#[test]
fn solves_through_the_abi_and_applies_the_rate_parameter() {
    // AH-1, a pure heave demand of 60 N. Only the three vertical thrusters act on Z, K and
    // M, and their 3×3 block is invertible, so the demand is met exactly (up to O(1/γ)).
    let mut a = new(r#"{"rate_limit_n_per_s": [50, 50, 50], "dt_s": 0.1}"#).unwrap();
    let mut p = common::ah1();
    p.demand = [0.0, 0.0, 60.0, 0.0, 0.0, 0.0];
    let mut out = AllocationResult::ZERO;
    a.solve(&p, &mut out).unwrap();
    // Z = f₀ + f₁ + f₂ = 60, K = 0.3(f₂ − f₁) = 0, M = −0.6 f₀ + 0.5(f₁ + f₂) = 0
    // → f₁ = f₂ = 0.6 f₀ / 1.0 → f₀ (1 + 1.2) = 60 → f₀ = 27.27…, f₁ = f₂ = 16.36….
    let f0 = 60.0 / 2.2;
    assert!((out.forces_n[0] - f0).abs() < 1e-3, "{:?}", out.forces_n);
    assert!((out.forces_n[1] - 0.6 * f0).abs() < 1e-3);
    assert!((out.forces_n[2] - 0.6 * f0).abs() < 1e-3);
    assert!(!out.saturated);
    // Reverse the demand: the verticals may move at most 50 N/s × 0.1 s = 5 N this tick;
    // the others have no rate limit listed.
    p.demand[2] = -60.0;
    let before = out.forces_n;
    a.solve(&p, &mut out).unwrap();
    for i in 0..3 {
        assert!(((before[i] - out.forces_n[i]).abs() - 5.0).abs() < 1e-9);
    }
    assert!(out.saturated);
    // reset() forgets the previous forces, and with them the rate window.
    a.reset().unwrap();
    a.solve(&p, &mut out).unwrap();
    assert!((out.forces_n[0] + f0).abs() < 1e-3);
}

#[test]
fn a_non_finite_demand_is_an_input_error_not_a_panic() {
    let mut a = new("").unwrap();
    let mut p = common::ah1();
    p.demand[4] = f64::NAN;
    let mut out = AllocationResult::ZERO;
    let e = a.solve(&p, &mut out).unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidInput);
    assert!(e.message.contains("demand[4]"), "{}", e.message);
}
