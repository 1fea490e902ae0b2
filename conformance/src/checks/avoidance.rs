//! Avoidance strategies (paper Sec. 4.2): a reactive pass may only make the goal safer; a
//! deliberative strategy acts only when asked, through `propose`.

use super::super::child::Ctx;
use super::super::report::CheckResult;
use super::super::subject::{rr, AvoidanceSubject, Subject, AVOIDANCE_BLANK};
use abi_stable::std_types::ROption;
use seahelm_common::rng::Rng;
use seahelm_plugin_api::*;

fn setup(ctx: &Ctx, check: &str) -> Result<(AvoidanceSubject, Vec<AvoidanceInput>), CheckResult> {
    let mut a = AvoidanceSubject::construct(ctx.module, ctx.id, "{}")
        .map_err(|e| CheckResult::fail(check, format!("cannot construct with defaults: {e}")))?;
    let mut rng = Rng::for_purpose(ctx.seed, check);
    let mut seq = a
        .inputs(&mut rng, ctx.role, ctx.sweep)
        .map_err(|e| CheckResult::fail(check, format!("could not prepare inputs: {e}")))?;
    // Half the inputs close to the seabed under an altitude constraint, so that a
    // minimum-altitude strategy (6) has to act, some of them with the seabed above h_des.
    for i in seq.iter_mut().step_by(2) {
        i.nav.altitude_m = ROption::RSome(rng.range(0.5, 20.0));
        i.constraints.min_altitude_m = rng.range(5.0, 30.0);
        i.goal.target_depth_m = i.nav.position_ned_m[2] + rng.range(-10.0, 50.0);
    }
    Ok((a, seq))
}

pub fn never_less_safe(ctx: &Ctx) -> CheckResult {
    const C: &str = "avoidance_never_less_safe";
    let (mut a, seq) = match setup(ctx, C) {
        Ok(x) => x,
        Err(r) => return r,
    };
    let mut modified = 0;
    for (k, i) in seq.iter().enumerate() {
        let mut o = AVOIDANCE_BLANK;
        if let Err(e) = a.call_finite(i, &mut o) {
            return CheckResult::fail(C, format!("call {k}: {e}"));
        }
        if o.goal.target_depth_m > i.goal.target_depth_m {
            return CheckResult::fail(
                C,
                format!(
                    "call {k}: the depth demand went deeper, {} m → {} m",
                    i.goal.target_depth_m, o.goal.target_depth_m
                ),
            );
        }
        if o.constraints.min_altitude_m < i.constraints.min_altitude_m {
            return CheckResult::fail(
                C,
                format!(
                    "call {k}: the minimum altitude shrank, {} m → {} m",
                    i.constraints.min_altitude_m, o.constraints.min_altitude_m
                ),
            );
        }
        if o.goal != i.goal || o.constraints != i.constraints {
            modified += 1;
        }
    }
    CheckResult::pass(C, format!("{} calls ({modified} modified the goal): the depth demand never deeper, the minimum altitude never smaller", seq.len()))
}

pub fn proposes_only_when_asked(ctx: &Ctx) -> CheckResult {
    const C: &str = "avoidance_proposes_only_when_asked";
    let (mut a, seq) = match setup(ctx, C) {
        Ok(x) => x,
        Err(r) => return r,
    };
    let deliberative = ctx.role == PluginRole::AvoidanceDeliberative;
    let mut proposals = 0;
    for (k, i) in seq.iter().enumerate() {
        if deliberative {
            let mut o = AVOIDANCE_BLANK;
            if let Err(e) = a.call_finite(i, &mut o) {
                return CheckResult::fail(C, format!("react, call {k}: {e}"));
            }
            if o.goal != i.goal
                || o.constraints != i.constraints
                || o.status != AvoidanceStatus::Clear
            {
                return CheckResult::fail(C, format!("react, call {k}: a deliberative strategy must pass the goal through unchanged with status Clear in the reactive pass; it returned status {:?}", o.status));
            }
        }
        let mut path = Path::EMPTY;
        match rr(a.0.propose(i, &mut path)) {
            Err(e) => return CheckResult::fail(C, format!("propose, call {k}: {e}")),
            Ok(false) => {}
            Ok(true) if !deliberative => {
                return CheckResult::fail(C, format!("propose, call {k}: a reactive strategy proposed a path (only deliberative strategies propose)"))
            }
            Ok(true) => {
                proposals += 1;
                let n = path.len as usize;
                if n == 0 || n > MAX_PATH_POINTS {
                    return CheckResult::fail(C, format!("propose, call {k}: path length {n} (must be 1..={MAX_PATH_POINTS})"));
                }
                let pts = path.points();
                if seahelm_host::finite::path(&path).is_some() {
                    return CheckResult::fail(C, format!("propose, call {k}: a path point is not finite"));
                }
                if pts[n - 1] != i.goal.destination_ne_m {
                    return CheckResult::fail(C, format!("propose, call {k}: the path ends at {:?}, not at the destination {:?}", pts[n - 1], i.goal.destination_ne_m));
                }
            }
        }
    }
    if deliberative {
        CheckResult::pass(C, format!("{} calls: the reactive pass left the goal alone; {proposals} proposed paths, each finite and ending at D", seq.len()))
    } else {
        CheckResult::pass(
            C,
            format!(
                "{} calls: a reactive strategy never proposed a path",
                seq.len()
            ),
        )
    }
}
