//! Track-following in closed loop on a kinematic vehicle in a steady cross-current: the
//! integral cross-track term (9), read with the sign of `seahelm_gnc::track`, removes the
//! steady offset that plain LOS-to-target leaves: with the integral term on, a constant
//! current leaves no steady cross-track error. With the opposite sign of (9) the correction
//! pushes the wrong way until it saturates (checked: the vehicle settles 29 m off the track).
//!
//! Vehicle: heading follows ψ_d at once (a perfect heading loop), ground velocity
//! u·[cos ψ, sin ψ] + c with u = 1.1 m/s (Autosub5's cruise) and a current c = 0.2 m/s east.
//! The two depth modes are flown the same way, to pin their signs in closed loop.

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

/// Depth after `duration_s` of a vehicle whose pitch (flight) or heave (hover) follows the
/// guidance demand at once: ḋ = −u·sin θ_d + w_d (level otherwise, u = 1.5 m/s for flight).
fn dive<T: Guidance>(target_m: f64, duration_s: f64, surge_mps: f64) -> f64 {
    let ctx = Context {
        log: Logger::new(HostServices::SILENT, "test"),
    };
    let mut g = T::new(&Params::parse("", T::PARAMS).unwrap(), &ctx).unwrap();
    let mut input = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.5,
    };
    input.goal.target_depth_m = target_m;
    input.nav.velocity_body_mps = [surge_mps, 0.0, 0.0];
    let mut out = PlaneOutput::INACTIVE;
    for _ in 0..(duration_s / input.dt_s) as usize {
        g.step(&input, &mut out).unwrap();
        let theta = if out.setpoints.angular[1].active {
            out.setpoints.angular[1].value
        } else {
            0.0
        };
        let w = if out.setpoints.linear[2].active {
            out.setpoints.linear[2].value
        } else {
            0.0
        };
        input.nav.euler_rad[1] = theta;
        input.nav.velocity_body_mps[2] = w;
        let d_rate = -surge_mps * theta.sin() + theta.cos() * w;
        input.nav.position_ned_m[2] += d_rate * input.dt_s;
    }
    input.nav.depth_m()
}

#[test]
fn flight_depth_dives_to_the_target_with_default_gains() {
    // Nose-down for a deeper target (θ_d = −PID(d̄)): from the surface to 50 m at 1.5 m/s.
    let d = dive::<seahelm_guidance::FlightDepth>(50.0, 1500.0, 1.5);
    assert!((d - 50.0).abs() < 0.1, "depth {d} m");
}

#[test]
fn hover_depth_descends_to_the_target_with_default_gains() {
    // Heave down for a deeper target (w_d = +PID(d̄)), AH-1 at 2 m, no forward speed.
    let d = dive::<seahelm_guidance::HoverDepth>(2.0, 120.0, 0.0);
    assert!((d - 2.0).abs() < 0.01, "depth {d} m");
}
