//! The default allocation algorithm of the paper (Sec. 4.5): weighted pseudo-inverse (20) on
//! the reduced system (22) of the available effectors, then clamp (21).
//!
//! ```text
//! T      = [t_i : ε_i = 1]                         (18), available columns only
//! T_red  = E_DOF·T,  τ_red = E_DOF·τ_d             (22)
//! f_∞    = W⁻¹·T_redᵀ·(T_red·W⁻¹·T_redᵀ)⁻¹·τ_red   (20)
//! f*     = clamp(f_∞, [f_min, f_max])              (21)
//! ```
//!
//! Frames and units: {b}, SNAME; τ = [X, Y, Z, K, M, N] in N and N·m; f_i in N along f̄_i.
//!
//! Choices, where the paper leaves one open:
//! - (20) is computed as the weighted Moore–Penrose inverse W^{-½}·(T_red·W^{-½})⁺ from an SVD
//!   (`seahelm_gnc::pinv`), which equals (20) whenever T_red·W⁻¹·T_redᵀ is invertible and stays
//!   defined when it is not — an actuator lost, a selected DOF with no effector left. Then the
//!   reachable part of the demand is produced, the rest dropped, and the selected DOFs with
//!   no authority at all are reported in `dof_lost`.
//! - (21) clamps actuator *commands* u to 𝒰. Here the clamp acts on forces, against the bounds
//!   [h(u_min), h(u_max)] the executive computes from the effector models at the current
//!   flow. For the monotone models of (16) the two are the same clamp, and the executive maps
//!   f* through h⁻¹ afterwards. `saturated` is set when any force was clamped.
//! - (19) writes the effort cost as ‖W·u‖, (20) minimises fᵀ·W·f: `weights` is the diagonal of
//!   the W of (20), on forces. The two agree only for feasible demands; after clamping, the
//!   result is the clamp of the (20) solution, not the optimum of (19).
//! - The pseudo-inverse depends only on T, availability, DOF selection and weights. It is
//!   computed when `configuration_epoch` differs from the one it was computed for (and on the
//!   first call), and cached: a tick in between is one 16×6 product and a clamp, with no heap
//!   allocation. The executive must bump the epoch whenever any of those inputs change.
//! - Unavailable effectors, and slots at or beyond `n`, get exactly 0 N.

use seahelm_gnc::dof::lost_dofs;
use seahelm_gnc::pinv::{weighted_pseudo_inverse, AllocationMatrix};
use seahelm_gnc::tcm::{tcm_matrix, Tcm};
use seahelm_plugin_api::*;

/// What is cached per configuration epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Configuration {
    epoch: u64,
    tcm: Tcm,
    pinv: AllocationMatrix,
    lost: [bool; 6],
}

pub struct PseudoInverse {
    config: Option<Box<Configuration>>,
    recomputations: u64,
}

impl PseudoInverse {
    /// How many times the pseudo-inverse has been computed (tests, telemetry).
    pub fn recomputations(&self) -> u64 {
        self.recomputations
    }

    fn configure(&mut self, p: &AllocationProblem) -> Result<(), PluginError> {
        let n = p.n as usize;
        for i in 0..n {
            if !p.available[i] {
                continue;
            }
            if p.tcm_columns[i].iter().any(|x| !x.is_finite()) {
                return Err(PluginError::invalid_input(format!(
                    "TCM column {i} is not finite: {:?}",
                    p.tcm_columns[i]
                )));
            }
            if !(p.weights[i].is_finite() && p.weights[i] > 0.0) {
                return Err(PluginError::invalid_input(format!(
                    "weight of effector {i} must be finite and > 0, found {}",
                    p.weights[i]
                )));
            }
        }
        let mut available = p.available;
        for a in available.iter_mut().skip(n) {
            *a = false;
        }
        let tcm = tcm_matrix(&p.tcm_columns, &available, n);
        let pinv = weighted_pseudo_inverse(&tcm, &available, &p.dof_selected, &p.weights)
            .ok_or_else(|| {
                PluginError::invalid_input(
                    "the weighted TCM has no pseudo-inverse (non-finite entries or no SVD convergence)",
                )
            })?
            .matrix;
        let lost = lost_dofs(&p.dof_selected, &tcm);
        let c = Configuration {
            epoch: p.configuration_epoch,
            tcm,
            pinv,
            lost,
        };
        match &mut self.config {
            Some(b) => **b = c,
            None => self.config = Some(Box::new(c)),
        }
        self.recomputations += 1;
        Ok(())
    }
}

impl Plugin for PseudoInverse {
    const ID: &'static str = "seahelm.allocation.pseudo_inverse";
    const ROLE: PluginRole = PluginRole::Allocation;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Weighted pseudo-inverse (20) on the selected DOFs (22) of the available effectors, then clamp (21)";
    const PARAMS: &'static [ParamSpec] = &[];

    fn new(_: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(PseudoInverse {
            config: None,
            recomputations: 0,
        })
    }
}

impl Allocator for PseudoInverse {
    fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> Result<(), PluginError> {
        let n = problem.n as usize;
        if n > MAX_EFFECTORS {
            return Err(PluginError::invalid_input(format!(
                "n = {n} effectors, at most {MAX_EFFECTORS}"
            )));
        }
        if problem.demand.iter().any(|x| !x.is_finite()) {
            return Err(PluginError::invalid_input(format!(
                "demanded wrench is not finite: {:?}",
                problem.demand
            )));
        }
        if self.config.as_ref().map(|c| c.epoch) != Some(problem.configuration_epoch) {
            self.configure(problem)?;
        }
        let Some(c) = self.config.as_deref() else {
            // configure() either stored a configuration or returned an error above.
            return Err(PluginError::new(
                ErrorKind::Internal,
                "no allocation configuration",
            ));
        };
        // (20)–(22): the masks are inside P (zero rows for unavailable effectors, zero columns
        // for unselected DOFs). Only the first n rows are used: the rest are zero by
        // construction, and skipping them keeps the tick cost proportional to n.
        let tau = problem.demand;
        let mut forces = [0.0; MAX_EFFECTORS];
        let mut achieved = [0.0; 6];
        let mut saturated = false;
        for (i, force) in forces.iter_mut().enumerate().take(n) {
            if !problem.available[i] {
                continue;
            }
            let (lo, hi) = (problem.force_min_n[i], problem.force_max_n[i]);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(PluginError::invalid_input(format!(
                    "force bounds of effector {i} must be finite with min ≤ max, found [{lo}, {hi}] N"
                )));
            }
            let mut f_inf = 0.0;
            for (j, t) in tau.iter().enumerate() {
                f_inf += c.pinv[(i, j)] * t;
            }
            // (21)
            let f = f_inf.max(lo).min(hi);
            saturated |= f != f_inf;
            *force = f;
            // (18): achieved τ = T·f, column by column.
            for (j, a) in achieved.iter_mut().enumerate() {
                *a += c.tcm[(j, i)] * f;
            }
        }
        out.forces_n = forces;
        out.achieved = achieved;
        out.dof_lost = c.lost;
        out.saturated = saturated;
        Ok(())
    }

    fn reset(&mut self) {
        self.config = None;
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop, clippy::manual_memcpy)] // index loops read like the maths
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use seahelm_gnc::dof::{ALL_DOFS, SURGE_PITCH_YAW};
    use seahelm_gnc::tcm::tcm_columns;
    use seahelm_testkit::allocation::vehicle_file;
    use seahelm_vehicle::Vehicle;

    /// The effector geometry of `vehicles/<name>.yaml`, in file order.
    fn vehicle(name: &str) -> Vec<EffectorGeometry> {
        let v = Vehicle::load(vehicle_file(name)).unwrap_or_else(|e| panic!("{e}"));
        v.effectors.iter().map(|e| e.geometry()).collect()
    }

    fn problem(geometry: &[EffectorGeometry], sel: [bool; 6], bound: f64) -> AllocationProblem {
        let mut p = AllocationProblem::EMPTY;
        p.n = geometry.len() as u32;
        p.tcm_columns = tcm_columns(geometry).unwrap();
        for i in 0..geometry.len() {
            p.available[i] = true;
            p.force_min_n[i] = -bound;
            p.force_max_n[i] = bound;
        }
        p.dof_selected = sel;
        p
    }

    fn solve(a: &mut PseudoInverse, p: &AllocationProblem) -> AllocationResult {
        let mut out = AllocationResult::ZERO;
        a.solve(p, &mut out).unwrap();
        out
    }

    fn new() -> PseudoInverse {
        PseudoInverse::new(&Params::parse("", &[]).unwrap(), &ctx()).unwrap()
    }

    fn ctx() -> Context {
        Context {
            log: Logger::new(HostServices::SILENT, "test"),
        }
    }

    #[test]
    fn eq20_eq22_alr_feasible_demand_reproduced_and_selection_honoured() {
        // ALR on {X, M, N}: τ_d = [X 50, Y 7, Z −9, K 3, M 17, N −3.4]. Y, Z, K are not selected
        // and ignored. Propeller 50 N; sternplane 17/1.7 = 10 N; rudder −3.4/(−1.7) = 2 N.
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.demand = [50.0, 7.0, -9.0, 3.0, 17.0, -3.4];
        let mut a = new();
        let r = solve(&mut a, &p);
        assert_relative_eq!(r.forces_n[0], 50.0, epsilon = 1e-9);
        assert_relative_eq!(r.forces_n[1], 2.0, epsilon = 1e-9);
        assert_relative_eq!(r.forces_n[2], 10.0, epsilon = 1e-9);
        // achieved = T·f on all six DOFs: [50, 2, 10, 0, 17, −3.4].
        let e = [50.0, 2.0, 10.0, 0.0, 17.0, -3.4];
        for j in 0..6 {
            assert_relative_eq!(r.achieved[j], e[j], epsilon = 1e-9);
        }
        assert!(!r.saturated);
        assert_eq!(r.dof_lost, [false; 6]);
    }

    #[test]
    fn eq20_eq23_autosub5_feasible_demand_reproduced() {
        // (23) on Autosub5, τ = [X 100, M 13.52, N 0]: f = [50, 50, b, b, −b, −b], b = 1.8384776
        // (see seahelm-vehicle's tests/paper_vehicles.rs for the arithmetic); achieved X, M, N
        // equal the demand.
        let mut p = problem(&vehicle("autosub5"), SURGE_PITCH_YAW, 200.0);
        p.demand = [100.0, 0.0, 0.0, 0.0, 13.52, 0.0];
        let r = solve(&mut new(), &p);
        let b = 1.838_477_631_085_023_5;
        let e = [50.0, 50.0, b, b, -b, -b];
        for i in 0..6 {
            assert_relative_eq!(r.forces_n[i], e[i], epsilon = 1e-9);
        }
        for j in [0, 4, 5] {
            assert_relative_eq!(r.achieved[j], p.demand[j], epsilon = 1e-9);
        }
    }

    #[test]
    fn eq20_ah1_six_dof_demand_reproduced() {
        // AH-1 is fully actuated: T is square and invertible, f = T⁻¹τ.
        // τ = [X 20, 0, 0, 0, 0, N 3] (columns 1-based): forward pair f₅ + f₆ = 20,
        // N = 0.7·f₄ + 0.3·(f₅ − f₆) = 3 with lateral f₄ = 0 (Y = 0) → f₅ − f₆ = 10
        // → f₅ = 15, f₆ = 5; verticals 0.
        let mut p = problem(&vehicle("ah1"), ALL_DOFS, 50.0);
        p.demand = [20.0, 0.0, 0.0, 0.0, 0.0, 3.0];
        let r = solve(&mut new(), &p);
        let e = [0.0, 0.0, 0.0, 0.0, 15.0, 5.0];
        for i in 0..6 {
            assert_relative_eq!(r.forces_n[i], e[i], epsilon = 1e-9);
        }
    }

    #[test]
    fn eq21_infeasible_demand_is_clamped_to_the_bounds() {
        // ALR, X = 500 N with the propeller limited to [−20, 80] N: f = 80, saturated.
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.force_min_n[0] = -20.0;
        p.force_max_n[0] = 80.0;
        p.demand = [500.0, 0.0, 0.0, 0.0, 1.7, 0.0];
        let r = solve(&mut new(), &p);
        assert_eq!(r.forces_n[0], 80.0);
        assert_relative_eq!(r.forces_n[2], 1.0, epsilon = 1e-9);
        assert!(r.saturated);
        assert_relative_eq!(r.achieved[0], 80.0);
    }

    #[test]
    fn rudder_lost_reports_n_and_keeps_x_and_m() {
        // ALR rudder unavailable: nothing acts on N any more. X and M are still produced, the
        // rudder gets exactly 0, N is reported lost, and the pseudo-inverse stays defined.
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.available[1] = false;
        p.demand = [50.0, 0.0, 0.0, 0.0, 17.0, -3.4];
        let r = solve(&mut new(), &p);
        assert_eq!(r.dof_lost, [false, false, false, false, false, true]);
        assert_relative_eq!(r.forces_n[0], 50.0, epsilon = 1e-9);
        assert_eq!(r.forces_n[1], 0.0);
        assert_relative_eq!(r.forces_n[2], 10.0, epsilon = 1e-9);
        assert_eq!(r.achieved[5], 0.0);
    }

    #[test]
    fn eq18_unavailable_effector_gets_zero_and_the_others_take_over() {
        // Autosub5 port propeller (column 0) lost: X comes from the starboard one alone,
        // f₁ = 100 N, which also yaws by −0.25·100 = −25 N·m; the planes cancel it (N = 0).
        // The lost propeller gets exactly 0 N.
        let mut p = problem(&vehicle("autosub5"), SURGE_PITCH_YAW, 500.0);
        p.available[0] = false;
        p.demand = [100.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let r = solve(&mut new(), &p);
        assert_eq!(r.forces_n[0], 0.0);
        assert_relative_eq!(r.forces_n[1], 100.0, epsilon = 1e-9);
        for j in [0, 4, 5] {
            assert_relative_eq!(r.achieved[j], p.demand[j], epsilon = 1e-9);
        }
        assert_eq!(r.dof_lost, [false; 6]);
    }

    #[test]
    fn all_dofs_on_alr_is_defined_and_reports_roll() {
        // Selecting all six DOFs on ALR: K has no effector (lost); Y/N and Z/M are coupled
        // (rank 3 < 6). The result is finite, least-squares, and K is reported.
        let mut p = problem(&vehicle("alr"), ALL_DOFS, 100.0);
        p.demand = [10.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        let r = solve(&mut new(), &p);
        assert!(r.forces_n.iter().all(|f| f.is_finite()));
        assert_eq!(r.dof_lost, [false, false, false, true, false, false]);
    }

    #[test]
    fn recomputed_only_when_the_epoch_changes() {
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.demand = [10.0, 0.0, 0.0, 0.0, 0.0, -1.7];
        let mut a = new();
        for _ in 0..10 {
            solve(&mut a, &p);
        }
        assert_eq!(a.recomputations(), 1);
        // The rudder fails and the executive bumps the epoch: recomputed, rudder 0, N lost.
        p.available[1] = false;
        p.configuration_epoch += 1;
        let r = solve(&mut a, &p);
        assert_eq!(a.recomputations(), 2);
        assert_eq!(r.forces_n[1], 0.0);
        assert!(r.dof_lost[5]);
        // reset() forgets the cache.
        a.reset();
        solve(&mut a, &p);
        assert_eq!(a.recomputations(), 3);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        let mut a = new();
        let mut out = AllocationResult::ZERO;
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.demand[0] = f64::NAN;
        assert!(a.solve(&p, &mut out).is_err());
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.force_min_n[2] = 5.0;
        p.force_max_n[2] = -5.0;
        assert!(a.solve(&p, &mut out).is_err());
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.weights[0] = 0.0;
        p.configuration_epoch = 7;
        assert!(a
            .solve(&p, &mut out)
            .unwrap_err()
            .message
            .contains("weight"));
        let mut p = problem(&vehicle("alr"), SURGE_PITCH_YAW, 100.0);
        p.n = 17;
        assert!(a.solve(&p, &mut out).is_err());
    }

    proptest! {
        /// Forces always lie within their bounds, unavailable ones are 0, nothing is NaN,
        /// whatever the demand, availability and selection.
        #[test]
        fn clamp_respects_bounds_and_availability(
            demand in prop::array::uniform6(-1000.0f64..1000.0),
            avail in prop::array::uniform6(any::<bool>()),
            sel in prop::array::uniform6(any::<bool>()),
            lo in prop::array::uniform6(-50.0f64..0.0),
            hi in prop::array::uniform6(0.0f64..50.0),
            w in prop::array::uniform6(0.1f64..10.0),
        ) {
            let mut p = problem(&vehicle("autosub5"), sel, 1.0);
            for i in 0..6 {
                p.available[i] = avail[i];
                p.force_min_n[i] = lo[i];
                p.force_max_n[i] = hi[i];
                p.weights[i] = w[i];
            }
            p.demand = demand;
            let r = solve(&mut new(), &p);
            for i in 0..MAX_EFFECTORS {
                let f = r.forces_n[i];
                prop_assert!(f.is_finite());
                if i < 6 && avail[i] {
                    prop_assert!(f >= lo[i] && f <= hi[i]);
                } else {
                    prop_assert_eq!(f, 0.0);
                }
            }
            // Lost DOFs are selected ones.
            for j in 0..6 {
                prop_assert!(!r.dof_lost[j] || sel[j]);
            }
        }

        /// With bounds wide enough, any AH-1 demand is reproduced exactly and nothing saturates.
        #[test]
        fn ah1_feasible_demands_are_reproduced(demand in prop::array::uniform6(-20.0f64..20.0)) {
            let mut p = problem(&vehicle("ah1"), ALL_DOFS, 1.0e6);
            p.demand = demand;
            let r = solve(&mut new(), &p);
            prop_assert!(!r.saturated);
            for j in 0..6 {
                prop_assert!((r.achieved[j] - demand[j]).abs() < 1e-8);
            }
        }
    }
}
