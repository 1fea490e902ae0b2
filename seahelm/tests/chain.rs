//! The tick chain (`seahelm::chain::Chain`) through the real standard `.so` plugins, on worked
//! numbers: Autosub5 (vehicles/autosub5.yaml) flying a northbound track, built for AS5M062
//! the way `seahelm run` builds it.
//!
//! Autosub5's numbers used below: surge PI (13) k_p = 300 N·s/m, k_i = 15 N/m; orientation
//! PI (14) k_p = [0, 2000, 1200] N·m/rad, k_i = [0, 20, 5] N·m/(rad·s); depth PID of (2)
//! K = 0.05 rad/m, T_i = 135 s, T_d = 0.74 s; propellers f = k·|n|·n with k = 0.05 N/(rad/s)²
//! at y = ∓0.25 m; E_DOF = {X, M, N}; control period 0.1 s.

use seahelm::chain::{Chain, ChainInput, ChainOutput, ScheduledFault};
use seahelm::events::{Event, Instance, SlotId};
use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::{build, Step, CONTROL_PERIOD_S};
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::{AvoidanceStatus, Constraints, Goal, NavState, MAX_EFFECTORS};
use std::path::{Path, PathBuf};

const DT: f64 = CONTROL_PERIOD_S;
/// Autosub5's effectors, in the vehicle file's order.
const PORT: usize = 0;
const STARBOARD: usize = 1;
const PLANES: [usize; 4] = [2, 3, 4, 5];
const N_EFFECTORS: usize = 6;
const K_THRUST: f64 = 0.05;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn registry() -> Registry {
    let exe = Path::new(env!("CARGO_BIN_EXE_seahelm"));
    let r = Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).expect("plugins");
    assert!(
        r.get("seahelm.guidance.track_following").is_some(),
        "build the workspace first (cargo build --release --workspace)"
    );
    r
}

/// The chain `seahelm run` builds for AS5M062 on Autosub5, with `extra` guidance modes
/// appended to the mission's mode table.
fn chain_with(extra: &[&str]) -> Chain {
    let mut m = Mission::load(&root().join("missions/as5m062.yaml")).expect("mission");
    m.plan.modes.extend(extra.iter().map(|s| s.to_string()));
    let v = Vehicle::load(root().join("vehicles/autosub5.yaml")).expect("vehicle");
    build::chain(&v, &m.plan, &registry()).expect("chain")
}

fn chain() -> Chain {
    chain_with(&[])
}

/// [`chain`] with a simulated fault of `plugin` from `at_s` on, as `seahelm run` builds it
/// for a mission's `simulation: faults`.
fn chain_with_fault(plugin: &str, at_s: f64) -> Chain {
    let m = Mission::load(&root().join("missions/as5m062.yaml")).expect("mission");
    let v = Vehicle::load(root().join("vehicles/autosub5.yaml")).expect("vehicle");
    let fault = ScheduledFault {
        plugin: plugin.to_string(),
        at_s,
    };
    build::chain_with_faults(&v, &m.plan, &registry(), &[fault]).expect("chain")
}

/// Index of guidance mode `id` in the chain's mode table.
fn mode(chain: &Chain, id: &str) -> usize {
    let id = format!("seahelm.guidance.{id}");
    chain
        .mode_ids()
        .position(|m| m == id)
        .unwrap_or_else(|| panic!("no mode {id} in {:?}", chain.mode_ids().collect::<Vec<_>>()))
}

/// The track S = (0, 0) → D = (1000 m, 0) at 30 m and 1.1 m/s, pitch within ±15°.
fn goal() -> (Goal, Constraints) {
    let goal = Goal {
        start_ne_m: [0.0, 0.0],
        destination_ne_m: [1000.0, 0.0],
        target_depth_m: 30.0,
        cruise_speed_mps: 1.1,
        heading_rad: ROption::RNone,
        roll_rad: 0.0,
    };
    let c = Constraints {
        pitch_min_rad: -15f64.to_radians(),
        pitch_max_rad: 15f64.to_radians(),
        ..Constraints::DEFAULT
    };
    (goal, c)
}

/// On the track at 500 m north, at 30 m, level, heading north at 1.1 m/s, 70 m above the
/// seabed: every error of the chain is zero.
fn on_track(t: f64) -> NavState {
    NavState {
        time_s: t,
        position_ned_m: [500.0, 0.0, 30.0],
        velocity_body_mps: [1.1, 0.0, 0.0],
        altitude_m: ROption::RSome(70.0),
        ..NavState::AT_ORIGIN
    }
}

/// The modes AS5M062 flies: frontal disabled, flight depth, track following.
fn as5_modes(chain: &Chain) -> [usize; 3] {
    [
        mode(chain, "frontal_disabled"),
        mode(chain, "flight_depth"),
        mode(chain, "track_following"),
    ]
}

fn input(modes: [usize; 3], nav: NavState) -> ChainInput {
    let (goal, constraints) = goal();
    let mut available = [false; MAX_EFFECTORS];
    available[..N_EFFECTORS].fill(true);
    ChainInput {
        nav,
        goal,
        constraints,
        modes,
        available,
        fixed_inputs: [f64::NAN; MAX_EFFECTORS],
        dt_s: DT,
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// The wrench the commands produce reproduces the demand on the allocated DOFs X, M, N.
fn assert_allocated_reproduces_the_demand(out: &ChainOutput) {
    let (d, a) = (out.demand.as_array(), out.allocated.as_array());
    for k in [0, 4, 5] {
        assert!(
            close(a[k], d[k], 1e-9),
            "DOF {k}: allocated {} against demand {} ({a:?} vs {d:?})",
            a[k],
            d[k]
        );
    }
    assert!(!out.allocation.saturated, "{:?}", out.allocation);
}

/// ψ_d of (8)–(11) for a vehicle 10 m east of the northbound track with a 50 m look-ahead:
/// the target is 50 m ahead of its projection on the track, atan2(−10, 50), rad.
fn los_10_m_east() -> f64 {
    (-10.0f64).atan2(50.0)
}

#[test]
fn on_the_track_at_cruise_speed_and_depth_every_demand_and_command_is_zero() {
    let mut c = chain();
    let out = c.tick(&input(as5_modes(&c), on_track(0.0)));
    let sp = out.setpoints;
    // The planes' DOFs: horizontal surge at s_cr and heading along the track, vertical pitch
    // level (zero depth error); sway, heave and roll are not controlled on Autosub5.
    assert!(sp.linear[0].active && sp.linear[0].value == 1.1, "{sp:?}");
    assert!(sp.angular[2].active && sp.angular[2].value == 0.0, "{sp:?}");
    assert!(sp.angular[1].active && sp.angular[1].value == 0.0, "{sp:?}");
    assert!(!sp.linear[1].active && !sp.linear[2].active && !sp.angular[0].active);
    assert_eq!(out.feedback.depth_error_m, ROption::RSome(0.0));
    assert_eq!(out.feedback.cross_track_m, ROption::RSome(0.0));
    assert_eq!(out.feedback.range_to_go_m, ROption::RSome(500.0));
    // Zero error, zero integral: zero wrench, zero forces, every actuator at zero.
    assert_eq!(out.demand.as_array(), [0.0; 6]);
    assert_eq!(out.allocated.as_array(), [0.0; 6]);
    assert_eq!(out.commands, [0.0; MAX_EFFECTORS]);
    assert_eq!(out.avoidance, AvoidanceStatus::Clear);
    assert!(out.recommendation.is_none() && !out.plugin_failed);
    assert!(c.events.is_empty());
}

#[test]
fn a_surge_shortfall_is_pushed_by_both_propellers_alike() {
    // 0.1 m/s slow: X = k_p·0.1 + k_i·(0.1·Δt) = 30 + 0.15 = 30.15 N (13), shared by the two
    // propellers (the planes have no X column); each gives 15.075 N, n = √(15.075/0.05)
    // = 17.3638 rad/s; yaw and pitch moments cancel, so the planes stay at zero.
    let mut c = chain();
    let mut nav = on_track(0.0);
    nav.velocity_body_mps[0] = 1.0;
    let out = c.tick(&input(as5_modes(&c), nav));
    let d = out.demand.as_array();
    assert!(close(d[0], 30.15, 1e-12), "X = {}", d[0]);
    assert_eq!(&d[1..], &[0.0; 5]);
    let n = (15.075f64 / K_THRUST).sqrt();
    for p in [PORT, STARBOARD] {
        assert!(
            close(out.commands[p], n, 1e-9),
            "propeller {p}: {}",
            out.commands[p]
        );
    }
    for p in PLANES {
        assert!(
            out.commands[p].abs() < 1e-12,
            "plane {p}: {}",
            out.commands[p]
        );
    }
    assert_allocated_reproduces_the_demand(&out);
}

#[test]
fn a_heading_error_turns_with_a_yaw_moment_of_14_and_differential_thrust() {
    // Heading −10° on a northbound track (ψ_d = 0): ψ̃ = +10° = 0.174533 rad;
    // N = 1200·0.174533 + 5·(0.174533·Δt) = 209.4395 + 0.0873 = 209.5268 N·m (14), level so
    // T(Θ) = I. Positive N turns the bow to starboard, back onto the track: the port
    // propeller runs ahead and the starboard one astern, alike, so X stays zero.
    let mut c = chain();
    let mut nav = on_track(0.0);
    nav.euler_rad[2] = -10f64.to_radians();
    let out = c.tick(&input(as5_modes(&c), nav));
    assert_eq!(out.setpoints.angular[2].value, 0.0);
    let e = 10f64.to_radians();
    let n = 1200.0 * e + 5.0 * e * DT;
    let d = out.demand.as_array();
    assert!(close(d[5], n, 1e-12), "N = {}, worked {n}", d[5]);
    assert_eq!([d[0], d[4]], [0.0, 0.0]);
    assert_allocated_reproduces_the_demand(&out);
    let (port, starboard) = (out.commands[PORT], out.commands[STARBOARD]);
    assert!(
        port > 0.0 && close(starboard, -port, 1e-9),
        "{port} / {starboard}"
    );
}

#[test]
fn a_pitch_demand_from_the_depth_error_gives_the_pitch_moment_of_14() {
    // 5 m above the 30 m target, level: d̄ = 5, ∫d̄ = 0.5 m·s, ḋ = 0, so (2) and the PID give
    // θ_d = −0.05·(5 + 0.5/135) = −0.2501852 rad (nose down, within −15°), and
    // M = 2000·θ̃ + 20·(θ̃·Δt) with θ̃ = θ_d: −500.8707 N·m.
    let mut c = chain();
    let mut nav = on_track(0.0);
    nav.position_ned_m[2] = 25.0;
    let out = c.tick(&input(as5_modes(&c), nav));
    let theta = -0.05 * (5.0 + 0.5 / 135.0);
    assert!(close(out.setpoints.angular[1].value, theta, 1e-12));
    assert_eq!(out.feedback.depth_error_m, ROption::RSome(5.0));
    let m = 2000.0 * theta + 20.0 * theta * DT;
    let d = out.demand.as_array();
    assert!(close(d[4], m, 1e-12), "M = {}, worked {m}", d[4]);
    assert_allocated_reproduces_the_demand(&out);
    // The planes make the moment; the propellers, with no X or N asked, stay at zero.
    assert!(
        PLANES.iter().all(|&p| out.commands[p] != 0.0),
        "{:?}",
        out.commands
    );
    for p in [PORT, STARBOARD] {
        assert!(
            out.commands[p].abs() < 1e-12,
            "propeller {p}: {}",
            out.commands[p]
        );
    }
}

#[test]
fn an_inactive_set_point_leaves_its_dof_uncontrolled() {
    // The same state (5 m high, 10° off heading, 0.1 m/s slow) flown three ways.
    let mut c = chain_with(&["seahelm.guidance.vertical_disabled"]);
    let mut nav = on_track(0.0);
    nav.position_ned_m[2] = 25.0;
    nav.euler_rad[2] = -10f64.to_radians();
    nav.velocity_body_mps[0] = 1.0;
    let flown = c.tick(&input(as5_modes(&c), nav));
    let d = flown.demand.as_array();
    assert!(d[0] > 30.0 && d[4] < -500.0 && d[5] > 200.0, "{d:?}");

    // The vertical plane disabled: pitch and heave inactive, no pitch moment at all, and no
    // depth error reported; surge and yaw are controlled as before.
    let mut c = chain_with(&["seahelm.guidance.vertical_disabled"]);
    let mut i = input(as5_modes(&c), nav);
    i.modes[1] = mode(&c, "vertical_disabled");
    let out = c.tick(&i);
    assert!(!out.setpoints.angular[1].active && !out.setpoints.linear[2].active);
    assert_eq!(out.feedback.depth_error_m, ROption::RNone);
    let dv = out.demand.as_array();
    assert_eq!(dv[4], 0.0, "pitch moment with pitch uncontrolled: {dv:?}");
    assert_eq!([dv[0], dv[5]], [d[0], d[5]]);
    assert_allocated_reproduces_the_demand(&out);

    // No mode at all on any plane (an index past the mode table): nothing is controlled,
    // whatever the errors; every actuator rests at zero.
    let mut c = chain();
    let mut i = input(as5_modes(&c), nav);
    i.modes = [usize::MAX; 3];
    let out = c.tick(&i);
    let sp = out.setpoints;
    assert!(
        sp.linear.iter().chain(&sp.angular).all(|s| !s.active),
        "{sp:?}"
    );
    assert_eq!(out.demand.as_array(), [0.0; 6]);
    assert_eq!(out.commands, [0.0; MAX_EFFECTORS]);
    assert!(!out.plugin_failed);
}

#[test]
fn a_faulted_guidance_mode_is_replaced_by_its_fallback_on_the_same_tick() {
    // vehicles/autosub5.yaml: track_following falls back on integral_los, with its own
    // defaults: the mission's `integral_cross_track` reaches only modes that declare
    // `integral_gain_per_s`, so it runs ILOS with σ = 0.3 m/s. The fallback bounds the turn
    // rate of its demand (10°/s by default) and starts from where the vehicle points: its
    // first demand is −1° from the vehicle's heading of 0, then −2°, … and after the slew it
    // sits just to port of the primary's plain-LOS −11.31°, by its integral's correction.
    let mut c = chain_with_fault("track_following", 1.0);
    let modes = as5_modes(&c);
    let h = modes[2];
    let mut nav = on_track(0.9);
    nav.position_ned_m[1] = 10.0;
    let before = c.tick(&input(modes, nav));
    assert!(close(
        before.setpoints.angular[2].value,
        los_10_m_east(),
        1e-12
    ));
    assert!(c.events.is_empty());

    nav.time_s = 1.0;
    let after = c.tick(&input(modes, nav));
    let events: Vec<_> = c.events.drain().collect();
    assert_eq!(events.len(), 1, "{events:?}");
    let slot = SlotId::Mode(h);
    assert_eq!(events[0], Event::PluginFault { slot }.at(1.0));
    assert_eq!(
        events[0].event.detail(&c),
        "guidance.horizontal: `seahelm.guidance.track_following` faulted (injected plugin \
         fault (simulation)); fallback `seahelm.guidance.integral_los` takes over"
    );
    assert_eq!(c.mode_ids().nth(h), Some("seahelm.guidance.integral_los"));
    // The stage never went without guidance: the fallback answered the same call.
    assert!(!after.plugin_failed);
    let psi = after.setpoints.angular[2];
    assert!(
        psi.active && close(psi.value, -1f64.to_radians(), 1e-12),
        "{psi:?}"
    );
    assert!(after.setpoints.linear[0].active && after.setpoints.linear[0].value == 1.1);
    assert_eq!(after.feedback.cross_track_m, ROption::RSome(10.0));

    // It stays on the fallback, without another event, and turns on to the LOS heading.
    let mut psi = Vec::new();
    for k in 1..=12 {
        nav.time_s = 1.0 + k as f64 * DT;
        let later = c.tick(&input(modes, nav));
        assert!(!later.plugin_failed);
        psi.push(later.setpoints.angular[2].value.to_degrees());
    }
    assert!(c.events.is_empty());
    for (k, p) in psi.iter().take(10).enumerate() {
        assert!(close(*p, -(k as f64) - 2.0, 1e-9), "{psi:?}");
    }
    let los = los_10_m_east().to_degrees();
    assert!(
        psi[10] < los && psi[10] > los - 0.2 && psi[11] < psi[10],
        "after the slew {psi:?}, plain LOS {los}"
    );
}

#[test]
fn a_faulted_regulator_without_fallback_fails_its_stage_to_zero_force() {
    // The velocity regulator has no fallback: from its fault on, the chain reports the failure
    // (the helm's countermeasure) and uses the stage's safe output, zero force; the
    // orientation regulator still turns the vehicle, on differential thrust alone.
    let mut c = chain_with_fault("velocity_pid", 1.0);
    let mut nav = on_track(1.0);
    nav.velocity_body_mps[0] = 1.0;
    nav.euler_rad[2] = -10f64.to_radians();
    let out = c.tick(&input(as5_modes(&c), nav));
    let events: Vec<_> = c.events.drain().collect();
    assert_eq!(events.len(), 1, "{events:?}");
    let failed = Event::PluginFailed {
        slot: SlotId::VelocityRegulator,
        instance: Instance::Primary,
    };
    assert_eq!(events[0], failed.at(1.0));
    assert_eq!(
        failed.detail(&c),
        "regulator.velocity: `seahelm.regulator.velocity_pid` faulted (injected plugin fault \
         (simulation)); no fallback left"
    );
    assert!(out.plugin_failed);
    let d = out.demand.as_array();
    assert_eq!(&d[..3], &[0.0; 3]);
    let e = 10f64.to_radians();
    assert!(close(d[5], 1200.0 * e + 5.0 * e * DT, 1e-12), "{d:?}");
    assert_allocated_reproduces_the_demand(&out);
    assert!(close(out.commands[STARBOARD], -out.commands[PORT], 1e-9));

    nav.time_s = 1.1;
    let later = c.tick(&input(as5_modes(&c), nav));
    assert!(later.plugin_failed && later.demand.force_n == [0.0; 3]);
    assert!(c.events.is_empty(), "a failed slot is reported once");
}

#[test]
fn the_emergency_bypass_sends_the_vehicles_commands_and_calls_no_plugin() {
    let v = Vehicle::load(root().join("vehicles/autosub5.yaml")).expect("vehicle");
    let mut cmds = [0.0; MAX_EFFECTORS];
    for (o, c) in cmds.iter_mut().zip(v.emergency_commands()) {
        *o = c.unwrap_or(0.0);
    }
    // Propellers off, the planes at full rise: ±20°.
    let rise = 20f64.to_radians();
    assert_eq!(&cmds[..N_EFFECTORS], &[0.0, 0.0, rise, rise, -rise, -rise]);
    // A fault scheduled from t = 0 fires on the first plugin call: there is none in the
    // bypass.
    let mut c = chain_with_fault("track_following", 0.0);
    let mut nav = on_track(0.0);
    nav.position_ned_m[2] = 25.0;
    nav.euler_rad[2] = -10f64.to_radians();
    let i = input(as5_modes(&c), nav);
    let out = c.emergency_output(cmds, &i);
    assert_eq!(out.commands, cmds);
    let sp = out.setpoints;
    assert!(sp.linear.iter().chain(&sp.angular).all(|s| !s.active));
    assert_eq!(out.demand.as_array(), [0.0; 6]);
    assert_eq!(out.allocated.as_array(), [0.0; 6]);
    assert!(!out.plugin_failed && out.recommendation.is_none());
    assert!(c.events.is_empty(), "a plugin was called");
    assert_eq!(
        c.mode_ids().nth(mode(&c, "track_following")),
        Some("seahelm.guidance.track_following")
    );
    // The chain itself would have called it.
    let _ = c.tick(&i);
    assert_eq!(
        c.events.drain().map(|e| e.event.kind()).collect::<Vec<_>>(),
        ["plugin_fault"]
    );
}

#[test]
fn minimum_altitude_makes_the_depth_demand_shallower_before_guidance_sees_it() {
    // (6): d_out = min(d_des, max(0, d̂ + ĥ − h_des)). At 60 m, 20 m above the seabed, with a
    // 50 m minimum altitude and a 90 m demand: d_out = 60 + 20 − 50 = 30 m, and the depth
    // error guidance reports is against it: 30 − 60 = −30 m.
    let mut c = chain();
    let mut nav = on_track(0.0);
    nav.position_ned_m[2] = 60.0;
    nav.altitude_m = ROption::RSome(20.0);
    let mut i = input(as5_modes(&c), nav);
    i.goal.target_depth_m = 90.0;
    i.constraints.min_altitude_m = 50.0;
    let out = c.tick(&i);
    assert_eq!(out.avoidance, AvoidanceStatus::Modified);
    assert_eq!(out.goal.target_depth_m, 30.0);
    assert_eq!(out.feedback.depth_error_m, ROption::RSome(-30.0));
    // Climbing: nose up, at the +15° limit.
    assert!(close(
        out.setpoints.angular[1].value,
        15f64.to_radians(),
        1e-12
    ));

    // 5 m deep over 10 m of water: the safe depth would be above the surface, so the demand
    // is the surface and the strategy fails; Autosub5 has no deliberative strategy to ask.
    let mut nav = on_track(0.0);
    nav.position_ned_m[2] = 5.0;
    nav.altitude_m = ROption::RSome(5.0);
    let mut i = input(as5_modes(&c), nav);
    i.constraints.min_altitude_m = 50.0;
    let out = c.tick(&i);
    assert_eq!(out.avoidance, AvoidanceStatus::Failure);
    assert_eq!(out.goal.target_depth_m, 0.0);
    assert!(out.recommendation.is_none());
}

#[test]
fn an_unavailable_plane_gets_no_command_and_the_others_make_the_moments() {
    // The 10° heading error again (N = 209.5 N·m) with plane_a_minus45 unavailable: the TCM is
    // rebuilt without it (18) and the three others and the propellers still give [X, M, N].
    let mut c = chain();
    let mut nav = on_track(0.0);
    nav.euler_rad[2] = -10f64.to_radians();
    let mut i = input(as5_modes(&c), nav);
    i.available[PLANES[0]] = false;
    let out = c.tick(&i);
    assert_eq!(out.commands[PLANES[0]], 0.0);
    assert_eq!(out.allocation.forces_n[PLANES[0]], 0.0);
    assert!(PLANES[1..].iter().all(|&p| out.commands[p] != 0.0));
    assert_allocated_reproduces_the_demand(&out);
}

#[test]
fn at_steady_cruise_the_propellers_balance_the_hull_drag() {
    // The surge PI's integral carries the steady thrust the zero-error tick above does not
    // show. Flown: the first leg of missions/faults/plugin-fault.yaml (Autosub5 at 30 m,
    // 1.1 m/s, no current), 300–590 s in (the plugin fault comes at 600 s). Steady, the thrust
    // 2·k·|n|·n balances the hull's surge damping X_u·u_r + X_|u|u·u_r² at the speed through
    // the water: 26.7·1.1 + 81.51·1.1² = 128.0 N, n = √(64.0/0.05) = 35.78 rad/s.
    let m = Mission::load(&root().join("missions/faults/plugin-fault.yaml")).expect("mission");
    let v = Vehicle::load(root().join("vehicles/autosub5.yaml")).expect("vehicle");
    let mut flight = seahelm::run::simulated(&m, &v, &registry(), 1).expect("flight");
    let (xu, xuu) = (v.spec.damping.linear[0], v.spec.damping.quadratic[0]);
    let mut thrust = Vec::new();
    let mut drag = Vec::new();
    let mut n = Vec::new();
    let mut speed = Vec::new();
    while flight.time() < 590.0 {
        let Step::Flying(r) = flight.step(&mut |_| {}, &mut |_| {}) else {
            panic!("the mission ended before 590 s");
        };
        if r.t < 300.0 {
            continue;
        }
        let (p, s) = (r.chain.commands[PORT], r.chain.commands[STARBOARD]);
        thrust.push(K_THRUST * (p * p.abs() + s * s.abs()));
        let u = r.truth.velocity_water_body_mps[0];
        drag.push(xu * u + xuu * u * u.abs());
        speed.push(u);
        n.push(0.5 * (p + s));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (thrust, drag, n, u) = (mean(&thrust), mean(&drag), mean(&n), mean(&speed));
    // Measured: 129.9 N of thrust against 128.1 N of surge damping (the planes' trim and
    // the hull at its trim pitch take the rest), n = 36.04 rad/s, u_r = 1.100 m/s.
    let figures = format!("thrust {thrust:.1} N, drag {drag:.1} N, n {n:.2} rad/s, u_r {u:.3} m/s");
    assert!((u - 1.1).abs() < 0.01, "{figures}");
    assert!(thrust >= drag && thrust <= 1.03 * drag, "{figures}");
    let worked = ((xu * 1.1 + xuu * 1.21) / (2.0 * K_THRUST)).sqrt();
    assert!(close(worked, 35.78, 1e-3), "worked n {worked}");
    assert!(
        (n / worked - 1.0).abs() < 0.02,
        "{figures}, worked n {worked:.2}"
    );
}

/// The parameters the chain gives `seahelm.guidance.track_following` for the tutorial
/// mission with `defaults` lines `mission_lines` added, on Autosub5 with its slot's
/// `params` replaced by `vehicle_params`.
fn track_following_params(mission_lines: &str, vehicle_params: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(root().join("missions/tutorial/three-legs.yaml")).unwrap();
    let text = text.replacen(
        "  min_altitude: 10 m\n",
        &format!("  min_altitude: 10 m\n{mission_lines}"),
        1,
    );
    let m = Mission::from_str(&text, Path::new("m.yaml")).expect("mission");
    let v = std::fs::read_to_string(root().join("vehicles/autosub5.yaml")).unwrap();
    let own = "params: { look_ahead_m: 50.0, integral_gain_per_s: 0.0, integral_limit_m: 50.0 }";
    assert_eq!(
        v.matches(own).count(),
        1,
        "the shipped Autosub5 changed shape"
    );
    let v = Vehicle::from_yaml(
        &v.replacen(own, &format!("params: {{ {vehicle_params} }}"), 1),
        "autosub5.yaml",
    )
    .expect("vehicle");
    build::mode_params(&v, &m.plan, &registry(), "seahelm.guidance.track_following")
}

#[test]
fn the_mission_overrides_only_the_guidance_settings_it_states() {
    let vehicle = "look_ahead_m: 70.0, integral_gain_per_s: 0.002";
    // Silent mission: the vehicle file's parameters, as written.
    let p = track_following_params("", vehicle);
    assert_eq!(p["look_ahead_m"], 70.0);
    assert_eq!(p["integral_gain_per_s"], 0.002);
    // Stated: the mission's look-ahead; the integral term off sets the gain to 0.
    let p = track_following_params(
        "  look_ahead: 30 m\n  integral_cross_track: false\n",
        vehicle,
    );
    assert_eq!(p["look_ahead_m"], 30.0);
    assert_eq!(p["integral_gain_per_s"], 0.0);
    // On keeps the vehicle's gain ...
    let p = track_following_params("  integral_cross_track: true\n", vehicle);
    assert_eq!(p["integral_gain_per_s"], 0.002);
    assert_eq!(p["look_ahead_m"], 70.0);
    // ... or takes DEFAULT_K_ICT where the vehicle gives none.
    let p = track_following_params("  integral_cross_track: true\n", "look_ahead_m: 70.0");
    assert_eq!(p["integral_gain_per_s"], build::DEFAULT_K_ICT);
    // Neither states them: nothing is added, and the plugin's own defaults apply.
    let p = track_following_params("", "integral_limit_m: 40.0");
    assert!(p.get("look_ahead_m").is_none() && p.get("integral_gain_per_s").is_none());
}
