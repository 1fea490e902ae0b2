//! `profile` (Sec. 5.2): along the track S→D, alternate the depth demand between `upper` and
//! `lower`. Once a demand is achieved (2), |d_des − d̂| ≤ d_tol, it is held for `hold` seconds,
//! then the other depth is demanded. While changing depth both pitch limits are set to the
//! same value — +`pitch` (nose up) ascending, −`pitch` descending — overriding the depth
//! regulator for a constant vertical rate; while holding, the behaviour's own limits apply.
//! The first demand is `lower` when the vehicle starts above the mid depth, else `upper`.
//! SUCCESS when the track is completed (3), r_togo ≤ R_tol.
//!
//! d̄ is computed here as d_des − d̂ rather than taken from guidance feedback: the demand
//! changes at each switch and the feedback would still refer to the previous one.

use super::{range_to_go, BehaviourState};
use crate::tree::Ctx;
use crate::Status;
use seahelm_mission::plan::{Behaviour, BehaviourKind};
use seahelm_plugin_api::{Constraints, Goal};

fn params(b: &Behaviour) -> (f64, f64, f64, f64) {
    match b.kind {
        BehaviourKind::Profile {
            upper_m,
            lower_m,
            hold_s,
            pitch_rad,
            ..
        } => (upper_m, lower_m, hold_s, pitch_rad),
        _ => (b.depth_m, b.depth_m, 0.0, 0.0),
    }
}

pub(crate) fn start(b: &Behaviour, st: &mut BehaviourState, ctx: &Ctx) {
    let (upper, lower, _, _) = params(b);
    st.descending = ctx.inp.nav.depth_m() < 0.5 * (upper + lower);
    st.target_m = if st.descending { lower } else { upper };
    st.holding_since = f64::NAN;
}

pub(crate) fn step(
    b: &Behaviour,
    st: &mut BehaviourState,
    ctx: &mut Ctx,
    goal: &mut Goal,
    c: &mut Constraints,
) -> Option<Status> {
    let (upper, lower, hold_s, pitch) = params(b);
    let t = ctx.inp.t;
    let err = st.target_m - ctx.inp.nav.depth_m();
    if st.holding_since.is_nan() {
        if err.abs() <= c.depth_tolerance_m {
            st.holding_since = t;
        }
    } else if t - st.holding_since >= hold_s {
        st.descending = !st.descending;
        st.target_m = if st.descending { lower } else { upper };
        st.holding_since = f64::NAN;
    }
    if st.holding_since.is_nan() {
        let p = if st.descending { -pitch } else { pitch };
        c.pitch_min_rad = p;
        c.pitch_max_rad = p;
    }
    goal.target_depth_m = st.target_m;
    (range_to_go(ctx, st.to) <= c.acceptance_radius_m).then_some(Status::Success)
}
