//! ILOS and ALOS on hand-worked numbers, signs, a kinematic simulation with a cross current,
//! and the heading-step bound at a waypoint switch.

use seahelm_los_guidance::{AdaptiveLos, IntegralLos};
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;
use std::f64::consts::PI;

/// Effectively no rate limit: 3600 °/s.
const FREE: f64 = 3600.0;

fn input(s: [f64; 2], d: [f64; 2], p: [f64; 2], psi: f64, dt: f64) -> GuidanceInput {
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [p[0], p[1], 10.0];
    nav.euler_rad[2] = psi;
    GuidanceInput {
        nav,
        goal: Goal {
            start_ne_m: s,
            destination_ne_m: d,
            cruise_speed_mps: 1.5,
            ..Goal::IDLE
        },
        constraints: Constraints::DEFAULT,
        dt_s: dt,
    }
}

fn step<G: Guidance>(g: &mut G, i: &GuidanceInput) -> PlaneOutput {
    let mut out = PlaneOutput::INACTIVE;
    g.step(i, &mut out).expect("valid input");
    out
}

fn some(x: ROption<f64>) -> f64 {
    match x {
        ROption::RSome(v) => v,
        ROption::RNone => panic!("expected a value"),
    }
}

// Worked example: S = (0, 0), D = (100, 100) → π_p = 45°. Vehicle at (50, 60):
// y_e = −50 sin 45° + 60 cos 45° = 10/√2 = 7.0711 m (starboard). Δ = 50 m, dt = 1 s.
// Plain LOS: ψ_d = 45° − atan(7.0711/50) = 45° − 8.0495° = 36.9505°.
// Range to go: ‖(50, 40)‖ = 64.0312 m.
const S: [f64; 2] = [0.0, 0.0];
const D: [f64; 2] = [100.0, 100.0];
const P: [f64; 2] = [50.0, 60.0];

#[test]
fn ilos_worked_numbers() {
    let mut g = IntegralLos::with(50.0, 0.5, FREE);
    let o1 = step(&mut g, &input(S, D, P, 0.0, 1.0));
    assert!((o1.setpoints.angular[2].value.to_degrees() - 36.950_533).abs() < 1e-5);
    assert!((some(o1.feedback.cross_track_m) - 7.071_068).abs() < 1e-6);
    assert!((some(o1.feedback.range_to_go_m) - 64.031_242).abs() < 1e-6);
    assert_eq!(o1.setpoints.linear[0], Setpoint::active(1.5));
    assert!(!o1.setpoints.linear[1].active && !o1.setpoints.linear[2].active);
    assert!(!o1.setpoints.angular[0].active && !o1.setpoints.angular[1].active);
    assert_eq!(o1.feedback.depth_error_m, ROption::RNone);
    // After one second: y_int = 1 · 50 · 7.0711 / (2500 + 50) = 0.138648 s, so with
    // σ = 0.5 m/s: ψ_d = 45° − atan((7.0711 + 0.069324)/50) = 36.872666°.
    let o2 = step(&mut g, &input(S, D, P, 0.0, 1.0));
    assert!(
        (o2.setpoints.angular[2].value.to_degrees() - 36.872_666).abs() < 1e-5,
        "{}",
        o2.setpoints.angular[2].value.to_degrees()
    );
    assert!((g.0.correction.y_int - 2.0 * 0.138_648).abs() < 1e-3);
}

#[test]
fn alos_worked_numbers() {
    let mut g = AdaptiveLos::with(50.0, 1e-3, 30.0, FREE);
    let o1 = step(&mut g, &input(S, D, P, 0.0, 1.0));
    assert!((o1.setpoints.angular[2].value.to_degrees() - 36.950_533).abs() < 1e-5);
    // β̂ after 1 s: 1e-3 · 50 · 7.0711 / √2550 = 0.0070014 rad = 0.401151°,
    // so ψ_d = 36.950533° − 0.401151° = 36.549382°.
    assert!((g.0.correction.beta_hat - 0.007_001_4).abs() < 1e-9);
    let o2 = step(&mut g, &input(S, D, P, 0.0, 1.0));
    assert!((o2.setpoints.angular[2].value.to_degrees() - 36.549_382).abs() < 1e-5);
}

#[test]
fn a_vehicle_to_starboard_is_steered_to_port_and_vice_versa() {
    // Track due North; East of it is starboard.
    let (s, d) = ([0.0, 0.0], [1000.0, 0.0]);
    for sign in [1.0, -1.0] {
        let p = [100.0, sign * 10.0];
        let mut i = IntegralLos::with(50.0, 0.3, FREE);
        let mut a = AdaptiveLos::with(50.0, 2e-4, 30.0, FREE);
        for psi_d in [
            step(&mut i, &input(s, d, p, 0.0, 0.1)).setpoints.angular[2].value,
            step(&mut a, &input(s, d, p, 0.0, 0.1)).setpoints.angular[2].value,
        ] {
            // atan(10/50) = 11.31° towards the track.
            assert!((psi_d + sign * (0.2f64).atan()).abs() < 1e-12, "{psi_d}");
        }
        assert_eq!(
            some(
                step(&mut i, &input(s, d, p, 0.0, 0.1))
                    .feedback
                    .cross_track_m
            ),
            sign * 10.0
        );
        // The corrections grow so as to steer further towards the track.
        assert!(sign * i.0.correction.y_int > 0.0);
        assert!(sign * a.0.correction.beta_hat > 0.0);
    }
}

#[test]
fn the_heading_demand_is_wrapped_near_south() {
    // Track due South (π_p = 180°), vehicle 5 m to its port side (east): ψ_d = 180° + 5.71°,
    // reported as −174.29°.
    let mut g = IntegralLos::with(50.0, 0.0, FREE);
    let o = step(
        &mut g,
        &input([0.0, 0.0], [-1000.0, 0.0], [-100.0, 5.0], PI, 0.1),
    );
    assert!((some(o.feedback.cross_track_m) + 5.0).abs() < 1e-12);
    let psi_d = o.setpoints.angular[2].value;
    assert!(psi_d > -PI && psi_d <= PI);
    assert!(
        (psi_d - (-PI + (0.1f64).atan())).abs() < 1e-12,
        "{}",
        psi_d.to_degrees()
    );
}

#[test]
fn with_s_equal_to_d_it_steers_at_d_and_holds_the_integral() {
    let mut g = IntegralLos::with(50.0, 0.5, FREE);
    // Build up some integral on a real track first.
    let (s, d) = ([0.0, 0.0], [1000.0, 0.0]);
    for _ in 0..10 {
        step(&mut g, &input(s, d, [0.0, 20.0], 0.0, 1.0));
    }
    // A waypoint at (100, 100) from (0, 0): bearing 45°. The track changed, so the integral
    // was reset, and with S = D it is not integrated.
    let w = [100.0, 100.0];
    for _ in 0..3 {
        let o = step(&mut g, &input(w, w, [0.0, 0.0], 0.0, 1.0));
        assert!((o.setpoints.angular[2].value - PI / 4.0).abs() < 1e-12);
        assert_eq!(o.feedback.cross_track_m, ROption::RNone);
        assert!((some(o.feedback.range_to_go_m) - 100.0 * 2f64.sqrt()).abs() < 1e-9);
        assert_eq!(g.0.correction.y_int, 0.0);
    }
    // Sitting on D, the demand is held rather than jumping to atan2(0, 0) = 0.
    let o = step(&mut g, &input(w, w, w, 1.0, 1.0));
    assert!((o.setpoints.angular[2].value - PI / 4.0).abs() < 1e-12);
}

// The ends of the track mirror (10). Track S = (0, 0) → D = (1000, 0), Δ = 50 m.
// At P = (980, 30) the look-ahead point (1030) lies past D: steer at D, bearing
// atan2(0 − 30, 1000 − 980) = −56.3099°. After an overshoot to P = (1100, 10) the bearing is
// atan2(−10, −100) = −174.2894°: the mode turns back to D instead of flying on along the line.
// Behind S, at P = (−80, 0), the look-ahead point (−30) lies behind S: steer at S, 0°.
#[test]
fn at_the_ends_of_the_track_it_steers_at_d_or_s_and_holds_the_integral() {
    let (s, d) = ([0.0, 0.0], [1000.0, 0.0]);
    let mut g = IntegralLos::with(50.0, 0.5, FREE);
    for _ in 0..10 {
        step(&mut g, &input(s, d, [500.0, 20.0], 0.0, 1.0));
    }
    let held = g.0.correction.y_int;
    assert!(held > 0.0);
    for (p, want_deg) in [
        ([980.0, 30.0], -56.309_932),
        ([1100.0, 10.0], -174.289_407),
        ([-80.0, 0.0], 0.0),
    ] {
        let o = step(&mut g, &input(s, d, p, 0.0, 1.0));
        let got = o.setpoints.angular[2].value.to_degrees();
        assert!(
            (got - want_deg).abs() < 1e-5,
            "at {p:?}: {got}° vs {want_deg}°"
        );
        assert_eq!(g.0.correction.y_int, held, "the integral is held at {p:?}");
    }
    let mut a = AdaptiveLos::with(50.0, 2e-4, 30.0, FREE);
    let o = step(&mut a, &input(s, d, [1100.0, 10.0], 0.0, 1.0));
    assert!((o.setpoints.angular[2].value.to_degrees() - -174.289_407).abs() < 1e-5);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut g = AdaptiveLos::with(50.0, 2e-4, 30.0, 10.0);
    let mut out = PlaneOutput::INACTIVE;
    let mut i = input(S, D, P, 0.0, 0.1);
    i.nav.position_ned_m[1] = f64::NAN;
    let e = g.step(&i, &mut out).unwrap_err();
    assert!(e.message.contains("position_ned_m[1]"), "{}", e.message);
    let e = g.step(&input(S, D, P, 0.0, 0.0), &mut out).unwrap_err();
    assert!(e.message.contains("dt_s"), "{}", e.message);
}

/// Unicycle with a first-order heading lag in a constant current:
/// ṅ = U cos ψ + c_n, ė = U sin ψ + c_e, ψ̇ = wrap(ψ_d − ψ)/τ. Returns the largest |y_e| over
/// the last `tail_s` seconds of a `t_end_s` run along the track (0, 0) → (10 km, 0).
fn cross_current_run<G: Guidance>(g: &mut G, t_end_s: f64, tail_s: f64) -> f64 {
    let (u, c_e, tau, dt) = (1.5, 0.3, 3.0, 0.1);
    let (s, d) = ([0.0, 0.0], [10_000.0, 0.0]);
    let (mut n, mut e, mut psi) = (0.0, 0.0, 0.0_f64);
    let mut worst: f64 = 0.0;
    let steps = (t_end_s / dt) as usize;
    for k in 0..steps {
        let o = step(g, &input(s, d, [n, e], psi, dt));
        if k as f64 * dt >= t_end_s - tail_s {
            worst = worst.max(some(o.feedback.cross_track_m).abs());
        }
        let psi_d = o.setpoints.angular[2].value;
        let err = (psi_d - psi + PI).rem_euclid(2.0 * PI) - PI;
        psi += dt * err / tau;
        n += dt * u * psi.cos();
        e += dt * (u * psi.sin() + c_e);
    }
    worst
}

#[test]
fn the_integral_removes_the_steady_cross_track_error_of_a_cross_current() {
    // Plain LOS settles where U sin(ψ − π_p) = −c_e: ψ − π_p = −11.54°, so
    // y_e = Δ tan(11.54°) = 10.2 m downstream of the track.
    let plain = cross_current_run(&mut IntegralLos::with(50.0, 0.0, 10.0), 1500.0, 300.0);
    assert!(plain > 9.5, "plain LOS offset {plain} m");

    let ilos = cross_current_run(&mut IntegralLos::with(50.0, 0.3, 10.0), 1500.0, 300.0);
    assert!(ilos < 0.5, "ILOS steady |y_e| {ilos} m");
    let alos = cross_current_run(
        &mut AdaptiveLos::with(50.0, 2e-4, 30.0, 10.0),
        1500.0,
        300.0,
    );
    assert!(alos < 0.5, "ALOS steady |y_e| {alos} m");
    eprintln!(
        "steady |y_e| over the last 300 s: LOS {plain:.3} m, ILOS {ilos:.3} m, ALOS {alos:.3} m"
    );
}

/// Flies a unicycle (no current) along (0, 0) → (300, 0), switches to (300, 0) → (300, −300)
/// (a 90° turn to port) when within 20 m of the first destination, and returns every heading
/// demand. `announce` also calls reset() at the switch (the executive does not; a host may).
fn switch_run<G: Guidance>(g: &mut G, announce: bool) -> Vec<f64> {
    let (u, tau, dt) = (1.5, 3.0, 0.1);
    let legs = [([0.0, 0.0], [300.0, 0.0]), ([300.0, 0.0], [300.0, -300.0])];
    let (mut leg, mut n, mut e, mut psi) = (0, 0.0, 0.0, 0.0_f64);
    let mut demands = Vec::new();
    for _ in 0..3000 {
        let (s, d) = legs[leg];
        let o = step(g, &input(s, d, [n, e], psi, dt));
        demands.push(o.setpoints.angular[2].value);
        if leg == 0 && some(o.feedback.range_to_go_m) < 20.0 {
            leg = 1;
            if announce {
                g.reset();
            }
        }
        let psi_d = o.setpoints.angular[2].value;
        psi += dt * ((psi_d - psi + PI).rem_euclid(2.0 * PI) - PI) / tau;
        n += dt * u * psi.cos();
        e += dt * u * psi.sin();
    }
    assert_eq!(leg, 1, "never reached the first waypoint");
    demands
}

#[test]
fn no_heading_demand_step_exceeds_the_rate_bound_at_a_waypoint_switch() {
    let rate_degps = 5.0;
    let bound = (rate_degps * 0.1f64).to_radians() * (1.0 + 1e-12);
    for announce in [true, false] {
        let runs = [
            switch_run(&mut IntegralLos::with(50.0, 0.3, rate_degps), announce),
            switch_run(
                &mut AdaptiveLos::with(50.0, 2e-4, 30.0, rate_degps),
                announce,
            ),
        ];
        for demands in runs {
            let largest = demands
                .windows(2)
                .map(|w| ((w[1] - w[0] + PI).rem_euclid(2.0 * PI) - PI).abs())
                .fold(0.0, f64::max);
            assert!(largest <= bound, "step {}°", largest.to_degrees());
            // The switch did happen: the demand ends on the new track's heading, −90°.
            let last = demands[demands.len() - 1];
            assert!((last + PI / 2.0).abs() < 0.02, "{}", last.to_degrees());
        }
    }
    // Without the bound the same switch jumps by tens of degrees in one tick.
    let free = switch_run(&mut IntegralLos::with(50.0, 0.3, FREE), true);
    let largest = free
        .windows(2)
        .map(|w| ((w[1] - w[0] + PI).rem_euclid(2.0 * PI) - PI).abs())
        .fold(0.0, f64::max);
    assert!(largest.to_degrees() > 30.0, "{}", largest.to_degrees());
}
