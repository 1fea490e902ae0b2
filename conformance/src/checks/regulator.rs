//! Regulators (paper Sec. 4.4): (13) for velocity, forces from body-velocity errors; (14)
//! for orientation, moments from attitude errors through J2ᵀ.

use super::super::child::Ctx;
use super::super::report::CheckResult;
use super::super::subject::{RegulatorSubject, Subject};
use seahelm_plugin_api::*;

fn construct(ctx: &Ctx, check: &str) -> Result<RegulatorSubject, CheckResult> {
    RegulatorSubject::construct(ctx.module, ctx.id, "{}")
        .map_err(|e| CheckResult::fail(check, format!("cannot construct with defaults: {e}")))
}

fn orientation(ctx: &Ctx) -> bool {
    ctx.role == PluginRole::RegulatorOrientation
}

/// A vehicle at 1.2 m/s forward, level, heading 0.5 rad, not rotating.
fn steady_nav() -> NavState {
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [100.0, -50.0, 30.0];
    nav.velocity_body_mps = [1.2, 0.05, -0.02];
    nav.euler_rad = [0.0, 0.0, 0.5];
    nav
}

/// Set-points `offset` away from the measured state on DOF `dof` (None: all three at zero
/// error), the other DOFs inactive unless `all`.
fn input(ctx: &Ctx, nav: &NavState, offsets: [Option<f64>; 3]) -> RegulatorInput {
    let mut setpoints = Setpoints::INACTIVE;
    let measured = if orientation(ctx) {
        nav.euler_rad
    } else {
        nav.velocity_body_mps
    };
    let sp = if orientation(ctx) {
        &mut setpoints.angular
    } else {
        &mut setpoints.linear
    };
    for (k, off) in offsets.iter().enumerate() {
        if let Some(o) = off {
            sp[k] = Setpoint::active(measured[k] + o);
        }
    }
    RegulatorInput {
        nav: *nav,
        setpoints,
        dt_s: 0.1,
    }
}

pub fn zero_error_zero_effort(ctx: &Ctx) -> CheckResult {
    const C: &str = "regulator_zero_error_zero_effort";
    let mut r = match construct(ctx, C) {
        Ok(r) => r,
        Err(x) => return x,
    };
    let i = input(ctx, &steady_nav(), [Some(0.0); 3]);
    for step in 0..10 {
        let mut tau = [f64::NAN; 3];
        if let Err(e) = r.call_finite(&i, &mut tau) {
            return CheckResult::fail(C, format!("step {step}: {e}"));
        }
        if tau.iter().any(|x| x.is_nan() || x.abs() > 1e-9) {
            return CheckResult::fail(C, format!("step {step}: set-points equal to the measured state from a zero integral gave {tau:?}, expected 0"));
        }
    }
    CheckResult::pass(
        C,
        "10 steps at zero error from a fresh (zero-integral) instance: output 0 on all three DOFs",
    )
}

pub fn sign(ctx: &Ctx) -> CheckResult {
    const C: &str = "regulator_sign";
    let nav = steady_nav();
    let what = if orientation(ctx) { "moment" } else { "force" };
    for dof in 0..3 {
        for sign in [1.0, -1.0] {
            let mut r = match construct(ctx, C) {
                Ok(r) => r,
                Err(x) => return x,
            };
            let mut offsets = [None; 3];
            offsets[dof] = Some(0.1 * sign);
            let mut tau = [f64::NAN; 3];
            if let Err(e) = r.call_finite(&input(ctx, &nav, offsets), &mut tau) {
                return CheckResult::fail(C, format!("DOF {dof}: {e}"));
            }
            if tau[dof].is_nan() || tau[dof] * sign <= 0.0 {
                return CheckResult::fail(C, format!("DOF {dof}: an error of {:+} gave a {what} of {} (expected the sign of the error)", 0.1 * sign, tau[dof]));
            }
            for (k, x) in tau.iter().enumerate() {
                if k != dof && *x != 0.0 {
                    return CheckResult::fail(
                        C,
                        format!("DOF {k} is inactive but its {what} is {x} (must be 0)"),
                    );
                }
            }
        }
    }
    if orientation(ctx) {
        // (14) wraps the heading error to (−π, π]: from ψ̂ = −3.0 to ψ_d = 3.0 the short way is
        // −0.283 rad (clockwise), so the yaw moment is negative.
        let mut r = match construct(ctx, C) {
            Ok(r) => r,
            Err(x) => return x,
        };
        let mut nav = steady_nav();
        nav.euler_rad[2] = -3.0;
        let mut i = input(ctx, &nav, [None; 3]);
        i.setpoints.angular[2] = Setpoint::active(3.0);
        let mut tau = [f64::NAN; 3];
        if let Err(e) = r.call_finite(&i, &mut tau) {
            return CheckResult::fail(C, format!("yaw wrap: {e}"));
        }
        if tau[2].is_nan() || tau[2] >= 0.0 {
            return CheckResult::fail(C, format!("heading −3.0 rad, demand 3.0 rad: the yaw moment is {} but the short way is negative (error wrapped to (−π, π], (14))", tau[2]));
        }
    }
    CheckResult::pass(C, format!("a positive error gives a positive {what} and a negative one a negative {what} on each DOF; inactive DOFs give 0{}", if orientation(ctx) { "; the yaw error is wrapped" } else { "" }))
}

pub fn integral_bounded(ctx: &Ctx) -> CheckResult {
    const C: &str = "regulator_integral_bounded";
    let mut r = match construct(ctx, C) {
        Ok(r) => r,
        Err(x) => return x,
    };
    let err = if orientation(ctx) { 0.2 } else { 0.5 };
    let i = input(ctx, &steady_nav(), [Some(err); 3]);
    let half = 1000 * usize::from(ctx.strictness.max(1));
    let mut mid = [0.0; 3];
    let mut tau = [0.0; 3];
    for step in 0..2 * half {
        if let Err(e) = r.call_finite(&i, &mut tau) {
            return CheckResult::fail(C, format!("step {step}: {e}"));
        }
        if step + 1 == half {
            mid = tau;
        }
    }
    let grew = (0..3).find(|&k| (tau[k] - mid[k]).abs() > 1e-6 * mid[k].abs().max(1.0));
    let secs = |n: usize| n as f64 * i.dt_s;
    match grew {
        Some(k) => CheckResult::fail(C, format!("under a sustained error of {err} the output of DOF {k} kept growing: {} after {} s, {} after {} s (no anti-windup)", mid[k], secs(half), tau[k], secs(2 * half))),
        None => CheckResult::pass(C, format!("under a sustained error of {err} on every DOF the output settled: {:?} after {} s and after {} s", tau, secs(half), secs(2 * half))),
    }
}
