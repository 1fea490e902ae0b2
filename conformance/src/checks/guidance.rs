//! Guidance modes (paper Sec. 4.3): the horizontal plane follows the track and reports the
//! range to go (3); every plane respects the behaviour's pitch and heave limits and writes
//! only its own DOFs.

use super::super::child::Ctx;
use super::super::report::CheckResult;
use super::super::subject::{random_constraints, GuidanceSubject, Subject};
use super::common::show;
use abi_stable::std_types::ROption;
use seahelm_common::rng::Rng;
use seahelm_plugin_api::*;
use std::f64::consts::PI;

fn construct(ctx: &Ctx, check: &str) -> Result<GuidanceSubject, CheckResult> {
    GuidanceSubject::construct(ctx.module, ctx.id, "{}")
        .map_err(|e| CheckResult::fail(check, format!("cannot construct with defaults: {e}")))
}

fn wrap(a: f64) -> f64 {
    let r = (a + PI).rem_euclid(2.0 * PI) - PI;
    if r <= -PI {
        r + 2.0 * PI
    } else {
        r
    }
}

/// A level vehicle at `p`, 50 m deep, heading `yaw`, at 1.5 m/s, on track S→D.
fn on_leg(s: [f64; 2], d: [f64; 2], p: [f64; 2], yaw: f64, t: f64) -> GuidanceInput {
    let mut nav = NavState::AT_ORIGIN;
    nav.time_s = t;
    nav.position_ned_m = [p[0], p[1], 50.0];
    nav.euler_rad = [0.0, 0.0, yaw];
    nav.velocity_body_mps = [1.5, 0.0, 0.0];
    GuidanceInput {
        nav,
        goal: Goal {
            start_ne_m: s,
            destination_ne_m: d,
            target_depth_m: 50.0,
            cruise_speed_mps: 1.5,
            heading_rad: ROption::RNone,
            roll_rad: 0.0,
        },
        constraints: Constraints::DEFAULT,
        dt_s: 0.5,
    }
}

fn random_leg(rng: &mut Rng) -> ([f64; 2], [f64; 2]) {
    let s = [rng.range(-2000.0, 2000.0), rng.range(-2000.0, 2000.0)];
    let bearing = rng.range(-PI, PI);
    let len = rng.range(500.0, 3000.0);
    (s, [s[0] + len * bearing.cos(), s[1] + len * bearing.sin()])
}

/// Course over ground the set-points ask for, rad: ψ_d, or ψ̂ + atan2(v_d, u_d) when the mode
/// also demands sway (strafe, (12)).
fn course(input: &GuidanceInput, out: &PlaneOutput) -> Option<f64> {
    let [u, v, _] = out.setpoints.linear;
    let yaw = out.setpoints.angular[2];
    if u.active && v.active && (u.value != 0.0 || v.value != 0.0) {
        Some(input.nav.euler_rad[2] + v.value.atan2(u.value))
    } else if yaw.active {
        Some(yaw.value)
    } else {
        None
    }
}

pub fn heading_along_track(ctx: &Ctx) -> CheckResult {
    const C: &str = "guidance_heading_along_track";
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let trials = (ctx.sweep / 10).max(5);
    let mut worst: f64 = 0.0;
    for k in 0..trials {
        let mut g = match construct(ctx, C) {
            Ok(g) => g,
            Err(r) => return r,
        };
        let (s, d) = random_leg(&mut rng);
        let t = rng.range(0.1, 0.5);
        let p = [s[0] + t * (d[0] - s[0]), s[1] + t * (d[1] - s[1])];
        let chi = (d[1] - s[1]).atan2(d[0] - s[0]);
        let input = on_leg(s, d, p, chi, 1.0);
        let mut out = PlaneOutput::INACTIVE;
        if let Err(e) = g.call_finite(&input, &mut out) {
            return CheckResult::fail(C, format!("trial {k}: step failed on the track: {e}"));
        }
        if out == PlaneOutput::INACTIVE {
            return CheckResult::skip(
                C,
                "not applicable: the mode writes no set-points and no feedback (a disabled mode)",
            );
        }
        let Some(c) = course(&input, &out) else {
            return CheckResult::fail(C, format!("trial {k}: a horizontal mode wrote no yaw (or surge and sway) demand on the track"));
        };
        let err = wrap(c - chi).abs();
        worst = worst.max(err);
        if err > 1e-3 {
            return CheckResult::fail(
                C,
                format!("trial {k}: on the track S={s:?} → D={d:?} at P={p:?}, heading along it ({chi:.6} rad), the demanded course is {c:.6} rad ({err:.2e} rad off, tolerance 1e-3)"),
            );
        }
    }
    CheckResult::pass(C, format!("{trials} vehicles on random tracks, heading along them: course demand within {worst:.1e} rad of the track bearing"))
}

pub fn range_to_go_falls(ctx: &Ctx) -> CheckResult {
    const C: &str = "guidance_range_to_go_falls";
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let trials = (ctx.sweep / 25).max(3);
    for k in 0..trials {
        let mut g = match construct(ctx, C) {
            Ok(g) => g,
            Err(r) => return r,
        };
        let (s, d) = random_leg(&mut rng);
        let p0 = [
            s[0] + rng.range(-100.0, 100.0),
            s[1] + rng.range(-100.0, 100.0),
        ];
        let mut previous = f64::INFINITY;
        for j in 0..=10 {
            let f = 0.09 * j as f64;
            let p = [p0[0] + f * (d[0] - p0[0]), p0[1] + f * (d[1] - p0[1])];
            let yaw = (d[1] - p[1]).atan2(d[0] - p[0]);
            let input = on_leg(s, d, p, yaw, j as f64);
            let mut out = PlaneOutput::INACTIVE;
            if let Err(e) = g.call_finite(&input, &mut out) {
                return CheckResult::fail(C, format!("trial {k} step {j}: {e}"));
            }
            if out == PlaneOutput::INACTIVE {
                return CheckResult::skip(C, "not applicable: the mode writes no set-points and no feedback (a disabled mode)");
            }
            let ROption::RSome(r) = out.feedback.range_to_go_m else {
                return CheckResult::fail(C, format!("trial {k}: no range to go reported (the helm needs it for completion, (3))"));
            };
            let expect = ((d[0] - p[0]).powi(2) + (d[1] - p[1]).powi(2)).sqrt();
            if (r - expect).abs() > 1e-6 * (1.0 + expect) {
                return CheckResult::fail(
                    C,
                    format!(
                        "trial {k} step {j}: range to go {r} m, but ‖p_D − p̂‖ = {expect} m (3)"
                    ),
                );
            }
            if r >= previous {
                return CheckResult::fail(C, format!("trial {k} step {j}: moving towards D, the range to go rose from {previous} m to {r} m"));
            }
            previous = r;
        }
    }
    CheckResult::pass(C, format!("{trials} approaches to D in 11 steps: range to go fell at every step and equals ‖p_D − p̂‖ (3)"))
}

pub fn respects_limits(ctx: &Ctx) -> CheckResult {
    const C: &str = "guidance_respects_limits";
    let mut g = match construct(ctx, C) {
        Ok(g) => g,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let mut seq = match g.inputs(&mut rng, ctx.role, ctx.sweep) {
        Ok(v) => v,
        Err(e) => return CheckResult::fail(C, format!("could not prepare inputs: {e}")),
    };
    // Depth errors up to ±200 m so that every limit is reached.
    for i in &mut seq {
        i.goal.target_depth_m = (i.nav.position_ned_m[2] + rng.range(-200.0, 200.0)).max(0.0);
        i.constraints = random_constraints(&mut rng);
    }
    let (mut pitch_n, mut heave_n) = (0, 0);
    for (k, i) in seq.iter().enumerate() {
        let mut out = PlaneOutput::INACTIVE;
        if let Err(e) = g.call_finite(i, &mut out) {
            return CheckResult::fail(C, format!("call {k}: {e}; input {}", show(i)));
        }
        let c = &i.constraints;
        let pitch = out.setpoints.angular[1];
        if pitch.active {
            pitch_n += 1;
            if !(c.pitch_min_rad..=c.pitch_max_rad).contains(&pitch.value) {
                return CheckResult::fail(
                    C,
                    format!(
                        "call {k}: pitch demand {} rad outside the limits [{}, {}] rad",
                        pitch.value, c.pitch_min_rad, c.pitch_max_rad
                    ),
                );
            }
        }
        let heave = out.setpoints.linear[2];
        if heave.active {
            heave_n += 1;
            if !(c.heave_min_mps..=c.heave_max_mps).contains(&heave.value) {
                return CheckResult::fail(
                    C,
                    format!(
                        "call {k}: heave demand {} m/s outside the limits [{}, {}] m/s",
                        heave.value, c.heave_min_mps, c.heave_max_mps
                    ),
                );
            }
        }
    }
    CheckResult::pass(C, format!("{} calls with depth errors up to ±200 m: {pitch_n} pitch and {heave_n} heave demands, all within the behaviour's limits", seq.len()))
}

pub fn writes_own_plane(ctx: &Ctx) -> CheckResult {
    const C: &str = "guidance_writes_own_plane";
    // [surge, sway, heave, roll, pitch, yaw] each plane may write.
    let allowed: [bool; 6] = match ctx.role {
        PluginRole::GuidanceFrontal => [false, false, false, true, false, false],
        PluginRole::GuidanceVertical => [false, false, true, false, true, false],
        _ => [true, true, false, false, false, true],
    };
    let names = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let mut g = match construct(ctx, C) {
        Ok(g) => g,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let seq = match g.inputs(&mut rng, ctx.role, ctx.sweep) {
        Ok(v) => v,
        Err(e) => return CheckResult::fail(C, format!("could not prepare inputs: {e}")),
    };
    for (k, i) in seq.iter().enumerate() {
        let mut out = PlaneOutput::INACTIVE;
        if let Err(e) = g.call_finite(i, &mut out) {
            return CheckResult::fail(C, format!("call {k}: {e}"));
        }
        let sp = out.setpoints.linear.iter().chain(&out.setpoints.angular);
        for ((s, ok), name) in sp.zip(allowed).zip(names) {
            if s.active && !ok {
                return CheckResult::fail(
                    C,
                    format!(
                        "call {k}: a {} mode set an active {name} demand",
                        ctx.role.as_str()
                    ),
                );
            }
        }
    }
    CheckResult::pass(
        C,
        format!(
            "{} calls: only the {} plane's DOFs were written",
            seq.len(),
            ctx.role.as_str()
        ),
    )
}
