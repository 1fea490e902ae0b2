//! Effector models f = h(u) (paper (16)) and their inverses.

use super::super::child::Ctx;
use super::super::report::CheckResult;
use super::super::subject::{rr, EffectorSubject, Subject};
use seahelm_common::rng::Rng;
use seahelm_plugin_api::*;

/// A force or command that must be finite: a non-finite one is what the executive faults on,
/// so it fails the check that reads it.
fn finite(r: abi_stable::std_types::RResult<f64, PluginError>) -> Result<f64, PluginError> {
    let x = rr(r)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PluginError::new(
            ErrorKind::Internal,
            format!("non-finite value {x} (a fault in the executive)"),
        ))
    }
}

fn setup(ctx: &Ctx, check: &str) -> Result<(EffectorSubject, [f64; 2]), CheckResult> {
    let mut e = EffectorSubject::construct(ctx.module, ctx.id, "{}")
        .map_err(|e| CheckResult::fail(check, format!("cannot construct with defaults: {e}")))?;
    let b = e
        .sample_bounds()
        .map_err(|err| CheckResult::fail(check, format!("input bounds: {err}")))?;
    Ok((e, b))
}

fn flow(rng: &mut Rng) -> FlowState {
    FlowState {
        speed_mps: rng.range(0.5, 3.0),
        density_kgpm3: rng.range(1000.0, 1030.0),
    }
}

pub fn inverse_roundtrip(ctx: &Ctx) -> CheckResult {
    const C: &str = "effector_inverse_roundtrip";
    let (mut e, [lo, hi]) = match setup(ctx, C) {
        Ok(x) => x,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let mut worst: f64 = 0.0;
    for k in 0..ctx.sweep {
        let fl = flow(&mut rng);
        // Both ends, then random commands inside the bounds.
        let u = match k {
            0 => lo,
            1 => hi,
            _ => rng.range(lo, hi),
        };
        let step = (|| -> Result<(f64, f64, f64), PluginError> {
            let f = finite(e.0.force(u, &fl))?;
            let u2 = finite(e.0.command(f, &fl))?;
            let f2 = finite(e.0.force(u2, &fl))?;
            Ok((f, u2, f2))
        })();
        let (f, u2, f2) = match step {
            Ok(x) => x,
            Err(err) => {
                return CheckResult::fail(C, format!("u = {u} at {:.2} m/s: {err}", fl.speed_mps))
            }
        };
        let err = (f2 - f).abs() / f.abs().max(1.0);
        worst = worst.max(err);
        if err.is_nan() || err > 1e-6 {
            return CheckResult::fail(C, format!("h(h⁻¹(f)) ≠ f: u = {u}, f = h(u) = {f} N, h⁻¹(f) = {u2}, h(h⁻¹(f)) = {f2} N at {:.2} m/s", fl.speed_mps));
        }
    }
    CheckResult::pass(C, format!("{} forces across [h(u_min), h(u_max)] at 0.5–3 m/s: h(h⁻¹(f)) = f within {worst:.1e} relative", ctx.sweep))
}

pub fn bounds(ctx: &Ctx) -> CheckResult {
    const C: &str = "effector_bounds";
    let (mut e, [lo, hi]) = match setup(ctx, C) {
        Ok(x) => x,
        Err(r) => return r,
    };
    let mut rng = Rng::for_purpose(ctx.seed, C);
    let slack = 1e-9 * (1.0 + lo.abs() + hi.abs());
    for k in 0..ctx.sweep {
        let fl = flow(&mut rng);
        let ends =
            finite(e.0.force(lo, &fl)).and_then(|a| finite(e.0.force(hi, &fl)).map(|b| (a, b)));
        let (f_lo, f_hi) = match ends {
            Ok(x) => x,
            Err(err) => return CheckResult::fail(C, format!("force at the bounds: {err}")),
        };
        let (fmin, fmax) = (f_lo.min(f_hi), f_lo.max(f_hi));
        let u = rng.range(lo, hi);
        match finite(e.0.force(u, &fl)) {
            Ok(f)
                if f < fmin - 1e-9 * fmax.abs().max(1.0)
                    || f > fmax + 1e-9 * fmax.abs().max(1.0) =>
            {
                return CheckResult::fail(C, format!("call {k}: h({u}) = {f} N is outside [h(u_min), h(u_max)] = [{fmin}, {fmax}] N: the allocation's force bounds would be wrong"));
            }
            Ok(_) => {}
            Err(err) => return CheckResult::fail(C, format!("call {k}: h({u}): {err}")),
        }
        let f = rng.range(fmin, fmax);
        match finite(e.0.command(f, &fl)) {
            Ok(u) if u < lo - slack || u > hi + slack => {
                return CheckResult::fail(
                    C,
                    format!("call {k}: h⁻¹({f} N) = {u} is outside the input bounds [{lo}, {hi}]"),
                );
            }
            Ok(_) => {}
            Err(err) => return CheckResult::fail(C, format!("call {k}: h⁻¹({f}): {err}")),
        }
    }
    CheckResult::pass(C, format!("input bounds [{lo}, {hi}]; over {} flows h stays within [h(u_min), h(u_max)] and h⁻¹ of that range within the bounds", ctx.sweep))
}
