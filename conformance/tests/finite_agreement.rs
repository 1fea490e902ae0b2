//! The conformance suite faults a plugin on exactly the outputs the executive faults on: for a
//! table of outputs of every kind, the suite's verdict (`Subject::non_finite`) and the
//! executive's checked call (`seahelm_host::Checked*`, on an instance that writes the output)
//! name the same field, or both accept it.

use abi_stable::sabi_trait::TD_Opaque;
use abi_stable::std_types::{RNone, ROk, RResult, RSome};
use seahelm_conformance::subject::{
    AllocatorSubject, AvoidanceSubject, EffectorSubject, GuidanceSubject, RegulatorSubject, Subject,
};
use seahelm_host::{
    CheckedAllocator, CheckedAvoidance, CheckedEffector, CheckedGuidance, CheckedRegulator, Fault,
    FaultCause,
};
use seahelm_plugin_api::traits::{
    AllocatorFfi, AllocatorFfi_TO, AvoidanceFfi, AvoidanceFfi_TO, EffectorFfi, EffectorFfi_TO,
    GuidanceFfi, GuidanceFfi_TO, RegulatorFfi, RegulatorFfi_TO,
};
use seahelm_plugin_api::*;

/// An instance that writes the output it holds, whatever the input.
#[derive(Clone, Copy)]
struct Canned<T>(T);

impl GuidanceFfi for Canned<PlaneOutput> {
    fn step(&mut self, _: &GuidanceInput, out: &mut PlaneOutput) -> RResult<(), PluginError> {
        *out = self.0;
        ROk(())
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        ROk(())
    }
}

impl RegulatorFfi for Canned<Vec3> {
    fn step(&mut self, _: &RegulatorInput, out: &mut Vec3) -> RResult<(), PluginError> {
        *out = self.0;
        ROk(())
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        ROk(())
    }
}

impl AvoidanceFfi for Canned<AvoidanceOutput> {
    fn react(&mut self, _: &AvoidanceInput, out: &mut AvoidanceOutput) -> RResult<(), PluginError> {
        *out = self.0;
        ROk(())
    }
    fn propose(&mut self, _: &AvoidanceInput, _: &mut Path) -> RResult<bool, PluginError> {
        ROk(false)
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        ROk(())
    }
}

impl AllocatorFfi for Canned<AllocationResult> {
    fn solve(
        &mut self,
        _: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> RResult<(), PluginError> {
        *out = self.0;
        ROk(())
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        ROk(())
    }
}

impl EffectorFfi for Canned<f64> {
    fn force(&mut self, _: f64, _: &FlowState) -> RResult<f64, PluginError> {
        ROk(self.0)
    }
    fn command(&mut self, _: f64, _: &FlowState) -> RResult<f64, PluginError> {
        ROk(self.0)
    }
    fn input_bounds(&mut self) -> RResult<[f64; 2], PluginError> {
        ROk([-1.0, 1.0])
    }
}

const ID: &str = "test.canned";
const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// The executive's verdict: `None` when the call succeeded, the field it names otherwise.
fn executive(r: Result<(), Fault>) -> Option<&'static str> {
    match r {
        Ok(()) => None,
        Err(Fault {
            cause: FaultCause::NonFinite(what),
            ..
        }) => Some(what),
        Err(other) => panic!("expected a non-finite fault, got {other}"),
    }
}

fn agree<S: Subject>(table: &[S::Out], mut run: impl FnMut(S::Out) -> Option<&'static str>)
where
    S::Out: std::fmt::Debug,
{
    let mut faults = 0;
    for o in table {
        let suite = S::non_finite(o);
        assert_eq!(suite, run(*o), "on {o:?}");
        faults += usize::from(suite.is_some());
    }
    // The table exercises both verdicts.
    assert!(
        faults > 0 && faults < table.len(),
        "{faults} of {}",
        table.len()
    );
}

#[test]
fn guidance_outputs() {
    let mut table = vec![PlaneOutput::INACTIVE];
    for dof in 0..6 {
        for x in BAD.into_iter().chain([0.5]) {
            for active in [false, true] {
                let mut o = PlaneOutput::INACTIVE;
                let sp = if dof < 3 {
                    &mut o.setpoints.linear[dof]
                } else {
                    &mut o.setpoints.angular[dof - 3]
                };
                *sp = Setpoint { value: x, active };
                table.push(o);
            }
        }
    }
    for x in BAD.into_iter().chain([-3.0]) {
        for k in 0..3 {
            let mut o = PlaneOutput::INACTIVE;
            let fb = &mut o.feedback;
            *[
                &mut fb.depth_error_m,
                &mut fb.range_to_go_m,
                &mut fb.cross_track_m,
            ][k] = RSome(x);
            table.push(o);
        }
    }
    let mut none = PlaneOutput::INACTIVE;
    none.feedback.cross_track_m = RNone;
    table.push(none);
    let input = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    };
    agree::<GuidanceSubject>(&table, |o| {
        let b = GuidanceFfi_TO::from_value(Canned(o), TD_Opaque);
        let mut out = PlaneOutput::INACTIVE;
        executive(CheckedGuidance::new(ID, b).step(&input, &mut out))
    });
}

#[test]
fn regulator_outputs() {
    let mut table = vec![[0.0, 1.0, -2.0]];
    for k in 0..3 {
        for x in BAD {
            let mut o = [1.0; 3];
            o[k] = x;
            table.push(o);
        }
    }
    let input = RegulatorInput {
        nav: NavState::AT_ORIGIN,
        setpoints: Setpoints::INACTIVE,
        dt_s: 0.1,
    };
    agree::<RegulatorSubject>(&table, |o| {
        let b = RegulatorFfi_TO::from_value(Canned(o), TD_Opaque);
        executive(CheckedRegulator::new(ID, b).step(&input, &mut [0.0; 3]))
    });
}

#[test]
fn avoidance_outputs() {
    let base = AvoidanceOutput {
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        status: AvoidanceStatus::Clear,
    };
    type Set = fn(&mut AvoidanceOutput, f64);
    let fields: [Set; 15] = [
        |o, x| o.goal.start_ne_m[0] = x,
        |o, x| o.goal.destination_ne_m[1] = x,
        |o, x| o.goal.target_depth_m = x,
        |o, x| o.goal.cruise_speed_mps = x,
        |o, x| o.goal.heading_rad = RSome(x),
        |o, x| o.goal.roll_rad = x,
        |o, x| o.constraints.timeout_s = x,
        |o, x| o.constraints.depth_tolerance_m = x,
        |o, x| o.constraints.acceptance_radius_m = x,
        |o, x| o.constraints.pitch_min_rad = x,
        |o, x| o.constraints.pitch_max_rad = x,
        |o, x| o.constraints.heave_min_mps = x,
        |o, x| o.constraints.heave_max_mps = x,
        |o, x| o.constraints.min_altitude_m = x,
        |o, _| o.goal.heading_rad = RNone,
    ];
    let mut table = vec![base];
    for set in fields {
        for x in BAD.into_iter().chain([0.25]) {
            let mut o = base;
            set(&mut o, x);
            table.push(o);
        }
    }
    let input = AvoidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
    };
    agree::<AvoidanceSubject>(&table, |o| {
        let b = AvoidanceFfi_TO::from_value(Canned(o), TD_Opaque);
        let mut out = base;
        executive(CheckedAvoidance::new(ID, b).react(&input, &mut out))
    });
}

#[test]
fn allocation_results() {
    let mut table = vec![AllocationResult::ZERO];
    for x in BAD.into_iter().chain([12.0]) {
        for k in [0, 5, MAX_EFFECTORS - 1] {
            let mut o = AllocationResult::ZERO;
            o.forces_n[k] = x;
            table.push(o);
        }
        for k in [0, 5] {
            let mut o = AllocationResult::ZERO;
            o.achieved[k] = x;
            table.push(o);
        }
    }
    agree::<AllocatorSubject>(&table, |o| {
        let b = AllocatorFfi_TO::from_value(Canned(o), TD_Opaque);
        let mut out = AllocationResult::ZERO;
        executive(CheckedAllocator::new(ID, b).solve(&AllocationProblem::EMPTY, &mut out))
    });
}

#[test]
fn effector_outputs() {
    let flow = FlowState {
        speed_mps: 1.0,
        density_kgpm3: 1025.0,
    };
    let table = [
        0.0,
        -40.0,
        1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for inverse in [false, true] {
        agree::<EffectorSubject>(&table, |x| {
            let b = EffectorFfi_TO::from_value(Canned(x), TD_Opaque);
            let mut e = CheckedEffector::new(ID, b);
            let r = if inverse {
                e.command(1.0, &flow)
            } else {
                e.force(1.0, &flow)
            };
            // The suite calls the result of either direction "result".
            executive(r.map(|_| ())).map(|_| "result")
        });
    }
}
