//! Track-following in closed loop on a kinematic vehicle in a steady cross-current: the
//! integral cross-track term (9), read with the sign of DESIGN.md, removes the steady offset
//! that plain LOS-to-target leaves (the DESIGN quality bar "no steady cross-track error under
//! constant current with the integral term on"). With the opposite sign of (9) the correction
//! pushes the wrong way until it saturates (checked: the vehicle settles 29 m off the track).
//!
//! Vehicle: heading follows ψ_d at once (a perfect heading loop), ground velocity
//! u·[cos ψ, sin ψ] + c with u = 1.1 m/s (Autosub5's cruise) and a current c = 0.2 m/s east.

use seahelm_guidance::TrackFollowing;
use seahelm_plugin_api::*;

const U: f64 = 1.1;
const CURRENT_EAST: f64 = 0.2;

/// Flies a 10 km northbound track from 20 m to starboard; returns the cross-track error at
/// the end of `duration_s`.
fn fly(params: &str, duration_s: f64) -> f64 {
    let ctx = Context {
        log: Logger::new(HostServices::SILENT, "test"),
    };
    let mut g = TrackFollowing::new(
        &Params::parse(params, TrackFollowing::PARAMS).unwrap(),
        &ctx,
    )
    .unwrap();
    let mut input = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.5,
    };
    input.goal.destination_ne_m = [10_000.0, 0.0];
    input.goal.cruise_speed_mps = U;
    input.nav.position_ned_m = [0.0, 20.0, 0.0];
    let mut out = PlaneOutput::INACTIVE;
    let mut cross = f64::NAN;
    let steps = (duration_s / input.dt_s) as usize;
    for _ in 0..steps {
        g.step(&input, &mut out).unwrap();
        cross = out.feedback.cross_track_m.unwrap();
        let psi = out.setpoints.angular[2].value;
        input.nav.euler_rad[2] = psi;
        input.nav.position_ned_m[0] += U * psi.cos() * input.dt_s;
        input.nav.position_ned_m[1] += (U * psi.sin() + CURRENT_EAST) * input.dt_s;
    }
    cross
}

#[test]
fn without_the_integral_the_current_leaves_a_steady_offset() {
    // At equilibrium the ground track is northbound: U·sin ψ + c = 0 → ψ = −asin(c/U), and the
    // LOS bearing to the target l = 50 m ahead is atan2(−e, l) = ψ, so
    // e = l·tan(asin(c/U)) = 50·tan(asin(0.2/1.1)) = 50·0.1849 = 9.245 m to starboard.
    let e = fly("", 3000.0);
    let expected = 50.0 * (CURRENT_EAST / U).asin().tan();
    assert!((expected - 9.245).abs() < 1e-3);
    assert!(
        (e - expected).abs() < 0.05,
        "cross-track {e} m, expected {expected} m"
    );
}

#[test]
fn with_the_integral_the_offset_goes_to_zero() {
    // k_ICT = 0.005 /s, T_ICT = 20 m (more than the 9.2 m shift the target needs).
    let e = fly(
        r#"{"integral_gain_per_s": 0.005, "integral_limit_m": 20}"#,
        6000.0,
    );
    assert!(e.abs() < 0.05, "cross-track {e} m after 6000 s");
}
