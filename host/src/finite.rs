//! What counts as a finite plugin output: one definition, used by the executive's checked
//! calls ([`crate::fault`]) and by the conformance suite, so that a plugin passes the suite
//! exactly when the executive would not fault on its outputs.
//!
//! Each function returns the name of the first field holding NaN or ±∞, or `None` when the
//! output is finite. Inactive set-points are free (their value is never read); a constraint's
//! timeout may be +∞ (no timeout) but not NaN.

use abi_stable::std_types::ROption;
use seahelm_plugin_api::{AllocationResult, AvoidanceOutput, Path, PlaneOutput, Vec3};

fn check(x: f64, what: &'static str) -> Option<&'static str> {
    (!x.is_finite()).then_some(what)
}

fn check_opt(x: &ROption<f64>, what: &'static str) -> Option<&'static str> {
    match x {
        ROption::RSome(v) => check(*v, what),
        ROption::RNone => None,
    }
}

const LINEAR: [&str; 3] = ["surge set-point", "sway set-point", "heave set-point"];
const ANGULAR: [&str; 3] = ["roll set-point", "pitch set-point", "yaw set-point"];
const COMPONENT: [&str; 3] = [
    "output component 0",
    "output component 1",
    "output component 2",
];

/// A guidance mode's output: its active set-points and its feedback values.
#[inline]
pub fn plane_output(out: &PlaneOutput) -> Option<&'static str> {
    let sp = &out.setpoints;
    let setpoints = sp.linear.iter().zip(LINEAR);
    let setpoints = setpoints.chain(sp.angular.iter().zip(ANGULAR));
    for (s, what) in setpoints {
        if s.active {
            if let Some(w) = check(s.value, what) {
                return Some(w);
            }
        }
    }
    let fb = &out.feedback;
    check_opt(&fb.depth_error_m, "depth error")
        .or_else(|| check_opt(&fb.range_to_go_m, "range to go"))
        .or_else(|| check_opt(&fb.cross_track_m, "cross-track error"))
}

/// A regulator's forces or moments.
#[inline]
pub fn regulator_output(out: &Vec3) -> Option<&'static str> {
    out.iter().zip(COMPONENT).find_map(|(x, w)| check(*x, w))
}

/// A reactive avoidance strategy's goal and constraints.
#[inline]
pub fn avoidance_output(out: &AvoidanceOutput) -> Option<&'static str> {
    let g = &out.goal;
    if let Some(w) = g
        .start_ne_m
        .iter()
        .chain(&g.destination_ne_m)
        .find_map(|x| check(*x, "goal track point"))
    {
        return Some(w);
    }
    let goal = check(g.target_depth_m, "goal target depth")
        .or_else(|| check(g.cruise_speed_mps, "goal cruise speed"))
        .or_else(|| check_opt(&g.heading_rad, "goal heading"))
        .or_else(|| check(g.roll_rad, "goal roll"));
    if goal.is_some() {
        return goal;
    }
    let c = &out.constraints;
    if c.timeout_s.is_nan() {
        return Some("timeout");
    }
    [
        c.depth_tolerance_m,
        c.acceptance_radius_m,
        c.pitch_min_rad,
        c.pitch_max_rad,
        c.heave_min_mps,
        c.heave_max_mps,
        c.min_altitude_m,
    ]
    .into_iter()
    .find_map(|x| check(x, "constraint"))
}

/// The used points of a deliberative strategy's path (its length checked by the caller).
#[inline]
pub fn path(out: &Path) -> Option<&'static str> {
    out.points()
        .iter()
        .flatten()
        .find_map(|x| check(*x, "path point"))
}

/// An allocation result: every effector force (including the unused tail, which must be 0)
/// and the achieved wrench.
#[inline]
pub fn allocation_result(out: &AllocationResult) -> Option<&'static str> {
    let forces = out
        .forces_n
        .iter()
        .find_map(|x| check(*x, "effector force"));
    forces.or_else(|| {
        out.achieved
            .iter()
            .find_map(|x| check(*x, "achieved wrench"))
    })
}

/// An effector model's force h(u) (`what` = "force") or command h⁻¹(f) ("command").
#[inline]
pub fn effector_output(x: f64, what: &'static str) -> Option<&'static str> {
    check(x, what)
}

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_plugin_api::{Constraints, Goal, Setpoint};

    #[test]
    fn inactive_set_points_and_an_infinite_timeout_are_free() {
        let mut g = PlaneOutput::INACTIVE;
        g.setpoints.angular[1] = Setpoint {
            value: f64::NAN,
            active: false,
        };
        assert_eq!(plane_output(&g), None);
        g.setpoints.angular[1].active = true;
        assert_eq!(plane_output(&g), Some("pitch set-point"));

        let mut a = AvoidanceOutput {
            goal: Goal::IDLE,
            constraints: Constraints::DEFAULT,
            status: seahelm_plugin_api::AvoidanceStatus::Clear,
        };
        a.constraints.timeout_s = f64::INFINITY;
        assert_eq!(avoidance_output(&a), None);
        a.constraints.timeout_s = f64::NAN;
        assert_eq!(avoidance_output(&a), Some("timeout"));
    }
}
