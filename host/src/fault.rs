//! Fault containment on the tick path: plugin instances behind a thin wrapper that turns an
//! error value (including a panic the plugin's export layer caught) or a non-finite output
//! into a [`Fault`]. What to do about a fault — the configured fallback, or the helm's
//! countermeasure — is the tick chain's decision, not this module's.
//!
//! The success path allocates nothing: the checks are comparisons on the caller's buffers.
//! A fault carries the plugin id as a shared `Arc<str>` (a reference-count increment) and
//! stays a value with fields until it is printed into an event.

use crate::finite;
use abi_stable::std_types::RString;
use seahelm_plugin_api::{
    AllocationProblem, AllocationResult, AllocatorBox, AvoidanceBox, AvoidanceInput,
    AvoidanceOutput, EffectorBox, ErrorKind, FlowState, GuidanceBox, GuidanceInput, Path,
    PlaneOutput, PluginError, RegulatorBox, RegulatorInput, Vec3, MAX_PATH_POINTS,
};
use std::sync::Arc;

/// Why a plugin call did not produce a usable result.
#[derive(Debug, Clone, PartialEq)]
pub enum FaultCause {
    /// The plugin returned an error value (any kind but `Panic`).
    Error(PluginError),
    /// The plugin panicked; its export layer caught the panic and returned its message. The
    /// instance is poisoned: every later call on it fails too.
    Panicked(RString),
    /// The call succeeded but wrote NaN or ±∞ here (names the field, see [`crate::finite`]).
    NonFinite(&'static str),
    /// The call succeeded but this output breaks the contract (for example u_min > u_max).
    Invalid(&'static str),
    /// The call was not made: a simulated plugin fault was injected from this time on.
    Injected,
    /// The plugin's host process (an isolated slot) was killed by this signal: a segfault,
    /// an `abort()`, a forbidden system call (SIGSYS), ...
    Crashed { signal: i32 },
    /// The plugin's host process exited by itself with this status.
    Exited { code: i32 },
    /// The isolated call did not answer within its deadline; the host process was killed.
    DeadlineMissed { deadline_ms: u32 },
    /// The isolated call answered, but took longer than its time limit under an enforcing
    /// time watch (a real-time flight); the host process was killed.
    Overrun { took_us: u32, limit_us: u32 },
    /// The isolated call answered, but used more CPU time in its host than its time limit
    /// (the watch of a simulated or lockstep run); the host process was killed.
    CpuOverrun { used_us: u32, limit_us: u32 },
}

impl FaultCause {
    /// The cause of an error value returned across the boundary.
    pub fn from_error(e: PluginError) -> FaultCause {
        if e.kind == ErrorKind::Panic {
            FaultCause::Panicked(e.message)
        } else {
            FaultCause::Error(e)
        }
    }
}

/// A failed plugin call on the tick path.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    pub plugin_id: Arc<str>,
    /// The method called: "step", "react", "solve", "force", ...
    pub call: &'static str,
    pub cause: FaultCause,
}

impl Fault {
    /// The fault a simulated plugin failure stands for: no call is made, so none is named.
    pub fn injected(plugin_id: Arc<str>) -> Fault {
        Fault {
            plugin_id,
            call: "",
            cause: FaultCause::Injected,
        }
    }

    /// Whether the plugin panicked (the instance can no longer be used).
    pub fn is_panic(&self) -> bool {
        matches!(self.cause, FaultCause::Panicked(_))
    }

    /// What went wrong, without the plugin id: "non-finite pitch set-point from step", ...
    pub fn reason(&self) -> Reason<'_> {
        Reason(self)
    }
}

/// [`Fault::reason`]: the fault printed without its plugin id, for messages that name the
/// plugin themselves.
pub struct Reason<'a>(&'a Fault);

impl std::fmt::Display for Reason<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let call = self.0.call;
        match &self.0.cause {
            FaultCause::Error(e) => write!(f, "error in {call}: {e}"),
            // The export layer's message already reads "panicked in <call>: ...".
            FaultCause::Panicked(m) => write!(f, "panic: {m}"),
            FaultCause::NonFinite(what) => write!(f, "non-finite {what} from {call}"),
            FaultCause::Invalid(what) => write!(f, "invalid {what} from {call}"),
            FaultCause::Injected => f.write_str("injected plugin fault (simulation)"),
            FaultCause::Crashed { signal } => write!(
                f,
                "plugin host process killed by {} (signal {signal}) in {call}",
                crate::isolate::signal_name(*signal)
            ),
            FaultCause::Exited { code } => {
                write!(f, "plugin host process exited with status {code} in {call}")
            }
            FaultCause::DeadlineMissed { deadline_ms } => write!(
                f,
                "no answer from {call} within its {deadline_ms} ms deadline; plugin host process killed"
            ),
            FaultCause::Overrun { took_us, limit_us } => write!(
                f,
                "{call} took {took_us} µs, over its {limit_us} µs limit; plugin host process killed"
            ),
            FaultCause::CpuOverrun { used_us, limit_us } => write!(
                f,
                "{call} used {used_us} µs of CPU time, over its {limit_us} µs limit; plugin host process killed"
            ),
        }
    }
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (id, call) = (&self.plugin_id, self.call);
        match &self.cause {
            FaultCause::Error(e) => write!(f, "plugin `{id}` faulted in {call}: {e}"),
            FaultCause::Panicked(m) => write!(f, "plugin `{id}` faulted in {call}: panic: {m}"),
            FaultCause::NonFinite(what) => {
                write!(f, "plugin `{id}` returned a non-finite {what} from {call}")
            }
            FaultCause::Invalid(what) => {
                write!(f, "plugin `{id}` returned an invalid {what} from {call}")
            }
            FaultCause::Injected
            | FaultCause::Crashed { .. }
            | FaultCause::Exited { .. }
            | FaultCause::DeadlineMissed { .. }
            | FaultCause::Overrun { .. }
            | FaultCause::CpuOverrun { .. } => {
                write!(f, "plugin `{id}` faulted: {}", self.reason())
            }
        }
    }
}

impl std::error::Error for Fault {}

macro_rules! checked {
    ($(#[$doc:meta])* $name:ident, $boxty:ty) => {
        $(#[$doc])*
        pub struct $name {
            id: Arc<str>,
            inner: $boxty,
            /// For an isolated instance: what became of its host process.
            host: Option<Arc<crate::isolate::HostStatus>>,
        }

        impl $name {
            pub fn new(id: impl Into<Arc<str>>, inner: $boxty) -> $name {
                $name {
                    id: id.into(),
                    inner,
                    host: None,
                }
            }

            /// An instance served by a host process whose fate `host` records: a call that
            /// fails because the host is gone faults with the host's cause.
            pub fn isolated(
                id: impl Into<Arc<str>>,
                inner: $boxty,
                host: Arc<crate::isolate::HostStatus>,
            ) -> $name {
                $name {
                    id: id.into(),
                    inner,
                    host: Some(host),
                }
            }

            /// For an isolated instance: its host's status and time watch.
            pub fn host(&self) -> Option<&crate::isolate::HostStatus> {
                self.host.as_deref()
            }

            /// Where this instance runs.
            pub fn placement(&self) -> crate::isolate::Isolation {
                match self.host {
                    Some(_) => crate::isolate::Isolation::Process,
                    None => crate::isolate::Isolation::InProcess,
                }
            }

            /// The plugin id this instance was constructed from.
            pub fn id(&self) -> &str {
                &self.id
            }

            /// The raw instance, for callers that do their own checking.
            pub fn into_inner(self) -> $boxty {
                self.inner
            }

            fn fault(&self, call: &'static str, cause: FaultCause) -> Fault {
                Fault {
                    plugin_id: Arc::clone(&self.id),
                    call,
                    cause,
                }
            }

            fn check<T>(
                &self,
                call: &'static str,
                r: abi_stable::std_types::RResult<T, PluginError>,
            ) -> Result<T, Fault> {
                r.into_result().map_err(|e| {
                    let lost = self.host.as_ref().and_then(|h| h.cause());
                    self.fault(call, lost.unwrap_or_else(|| FaultCause::from_error(e)))
                })
            }

            /// `non_finite` is what [`crate::finite`] found, if anything.
            fn finite(&self, call: &'static str, non_finite: Option<&'static str>) -> Result<(), Fault> {
                match non_finite {
                    None => Ok(()),
                    Some(what) => Err(self.fault(call, FaultCause::NonFinite(what))),
                }
            }
        }

        impl std::fmt::Debug for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($name)).field("id", &self.id).finish_non_exhaustive()
            }
        }
    };
}

checked!(
    /// A guidance mode instance. `step` faults on an error or on a non-finite active
    /// set-point or feedback value.
    CheckedGuidance,
    GuidanceBox
);
checked!(
    /// A regulator instance. `step` faults on an error or a non-finite output component.
    CheckedRegulator,
    RegulatorBox
);
checked!(
    /// An avoidance strategy instance. Faults on an error or a non-finite goal, constraint
    /// (the timeout may be +∞) or path point.
    CheckedAvoidance,
    AvoidanceBox
);
checked!(
    /// An allocation algorithm instance. Faults on an error or a non-finite force or
    /// achieved wrench.
    CheckedAllocator,
    AllocatorBox
);
checked!(
    /// An effector model instance. Faults on an error, a non-finite force or command, or
    /// input bounds that are NaN or out of order.
    CheckedEffector,
    EffectorBox
);

impl CheckedGuidance {
    #[inline]
    pub fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), Fault> {
        let r = self.inner.step(input, out);
        self.check("step", r)?;
        self.finite("step", finite::plane_output(out))
    }

    #[inline]
    pub fn reset(&mut self) -> Result<(), Fault> {
        let r = self.inner.reset();
        self.check("reset", r)
    }
}

impl CheckedRegulator {
    #[inline]
    pub fn step(&mut self, input: &RegulatorInput, out: &mut Vec3) -> Result<(), Fault> {
        let r = self.inner.step(input, out);
        self.check("step", r)?;
        self.finite("step", finite::regulator_output(out))
    }

    #[inline]
    pub fn reset(&mut self) -> Result<(), Fault> {
        let r = self.inner.reset();
        self.check("reset", r)
    }
}

impl CheckedAvoidance {
    #[inline]
    pub fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> Result<(), Fault> {
        let r = self.inner.react(input, out);
        self.check("react", r)?;
        self.finite("react", finite::avoidance_output(out))
    }

    #[inline]
    pub fn propose(&mut self, input: &AvoidanceInput, out: &mut Path) -> Result<bool, Fault> {
        let r = self.inner.propose(input, out);
        let has_path = self.check("propose", r)?;
        if has_path {
            if out.len as usize > MAX_PATH_POINTS {
                return Err(self.fault("propose", FaultCause::Invalid("path length")));
            }
            self.finite("propose", finite::path(out))?;
        }
        Ok(has_path)
    }

    #[inline]
    pub fn reset(&mut self) -> Result<(), Fault> {
        let r = self.inner.reset();
        self.check("reset", r)
    }
}

impl CheckedAllocator {
    #[inline]
    pub fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> Result<(), Fault> {
        let r = self.inner.solve(problem, out);
        self.check("solve", r)?;
        self.finite("solve", finite::allocation_result(out))
    }

    #[inline]
    pub fn reset(&mut self) -> Result<(), Fault> {
        let r = self.inner.reset();
        self.check("reset", r)
    }
}

impl CheckedEffector {
    /// f = h(u), N.
    #[inline]
    pub fn force(&mut self, command: f64, flow: &FlowState) -> Result<f64, Fault> {
        let r = self.inner.force(command, flow);
        let f = self.check("force", r)?;
        self.finite("force", finite::effector_output(f, "force"))?;
        Ok(f)
    }

    /// u = h⁻¹(f).
    #[inline]
    pub fn command(&mut self, force: f64, flow: &FlowState) -> Result<f64, Fault> {
        let r = self.inner.command(force, flow);
        let u = self.check("command", r)?;
        self.finite("command", finite::effector_output(u, "command"))?;
        Ok(u)
    }

    /// [u_min, u_max]; may be infinite but not NaN, and u_min ≤ u_max.
    #[inline]
    pub fn input_bounds(&mut self) -> Result<[f64; 2], Fault> {
        let r = self.inner.input_bounds();
        let b = self.check("input_bounds", r)?;
        if b[0].is_nan() || b[1].is_nan() || b[0] > b[1] {
            return Err(self.fault("input_bounds", FaultCause::Invalid("input bounds")));
        }
        Ok(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use abi_stable::sabi_trait::TD_Opaque;
    use seahelm_plugin_api::traits::{AllocatorFfi_TO, EffectorFfi_TO, Guarded, GuidanceFfi_TO};
    use seahelm_plugin_api::*;

    /// A plugin whose output is chosen at construction by the `mode` parameter.
    struct Scripted {
        mode: String,
    }

    impl Plugin for Scripted {
        const ID: &'static str = "test.scripted";
        const ROLE: PluginRole = PluginRole::GuidanceVertical;
        const VERSION: &'static str = "0.0.0";
        const DESCRIPTION: &'static str = "writes what it is told to";
        const PARAMS: &'static [ParamSpec] = &[ParamSpec {
            name: "mode",
            unit: "1",
            description: "what to write",
            ty: ParamType::Choice {
                default: "ok",
                choices: &["ok", "nan", "inactive_nan", "inf", "bad_bounds"],
            },
        }];
        fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
            Ok(Scripted {
                mode: params.str("mode")?.to_string(),
            })
        }
    }

    impl Scripted {
        fn value(&self) -> f64 {
            match self.mode.as_str() {
                "nan" | "inactive_nan" => f64::NAN,
                "inf" => f64::INFINITY,
                _ => 0.25,
            }
        }
    }

    impl Guidance for Scripted {
        fn step(&mut self, _: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
            *out = PlaneOutput::INACTIVE;
            out.setpoints.angular[1] = Setpoint {
                value: self.value(),
                active: self.mode != "inactive_nan",
            };
            Ok(())
        }
    }

    impl Allocator for Scripted {
        fn solve(
            &mut self,
            _: &AllocationProblem,
            out: &mut AllocationResult,
        ) -> Result<(), PluginError> {
            *out = AllocationResult::ZERO;
            out.forces_n[3] = self.value();
            Ok(())
        }
    }

    impl Effector for Scripted {
        fn force(&self, u: f64, _: &FlowState) -> Result<f64, PluginError> {
            Ok(u * self.value())
        }
        fn command(&self, f: f64, _: &FlowState) -> Result<f64, PluginError> {
            Ok(f / self.value())
        }
        fn input_bounds(&self) -> [f64; 2] {
            if self.mode == "bad_bounds" {
                [1.0, -1.0]
            } else {
                [-1.0, 1.0]
            }
        }
    }

    fn scripted(mode: &str) -> Scripted {
        let p = Params::parse(&format!(r#"{{"mode": "{mode}"}}"#), Scripted::PARAMS).unwrap();
        let ctx = Context {
            log: Logger::new(HostServices::SILENT, Scripted::ID),
        };
        Scripted::new(&p, &ctx).unwrap()
    }

    fn log() -> Logger {
        Logger::new(HostServices::SILENT, Scripted::ID)
    }

    fn guidance(mode: &str) -> CheckedGuidance {
        let b = GuidanceFfi_TO::from_value(Guarded::new(scripted(mode), log()), TD_Opaque);
        CheckedGuidance::new(Scripted::ID, b)
    }

    const INPUT: GuidanceInput = GuidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    };

    #[test]
    fn a_nan_in_an_active_set_point_is_a_fault_naming_the_dof() {
        let mut out = PlaneOutput::INACTIVE;
        guidance("ok").step(&INPUT, &mut out).unwrap();
        assert_eq!(out.setpoints.angular[1].value, 0.25);
        let f = guidance("nan").step(&INPUT, &mut out).unwrap_err();
        assert_eq!(f.cause, FaultCause::NonFinite("pitch set-point"));
        assert_eq!(&*f.plugin_id, "test.scripted");
        assert_eq!(
            f.to_string(),
            "plugin `test.scripted` returned a non-finite pitch set-point from step"
        );
    }

    #[test]
    fn a_panic_is_its_own_cause_and_its_message_is_printed_once() {
        let e = PluginError::new(ErrorKind::Panic, "panicked in step: boom");
        let f = Fault {
            plugin_id: Arc::from("p"),
            call: "step",
            cause: FaultCause::from_error(e),
        };
        assert!(f.is_panic());
        assert_eq!(
            f.to_string(),
            "plugin `p` faulted in step: panic: panicked in step: boom"
        );
        assert_eq!(f.reason().to_string(), "panic: panicked in step: boom");
    }

    #[test]
    fn a_nan_in_an_inactive_set_point_is_ignored() {
        let mut out = PlaneOutput::INACTIVE;
        guidance("inactive_nan").step(&INPUT, &mut out).unwrap();
    }

    #[test]
    fn an_infinite_force_from_an_allocator_is_a_fault() {
        let b = AllocatorFfi_TO::from_value(Guarded::new(scripted("inf"), log()), TD_Opaque);
        let mut a = CheckedAllocator::new(Scripted::ID, b);
        let mut out = AllocationResult::ZERO;
        let f = a.solve(&AllocationProblem::EMPTY, &mut out).unwrap_err();
        assert_eq!(f.cause, FaultCause::NonFinite("effector force"));
    }

    #[test]
    fn effector_outputs_and_bounds_are_checked() {
        let flow = FlowState {
            speed_mps: 1.0,
            density_kgpm3: 1025.0,
        };
        let mk = |mode| {
            let b = EffectorFfi_TO::from_value(Guarded::new(scripted(mode), log()), TD_Opaque);
            CheckedEffector::new(Scripted::ID, b)
        };
        let mut ok = mk("ok");
        assert_eq!(ok.force(2.0, &flow).unwrap(), 0.5);
        assert_eq!(ok.command(0.5, &flow).unwrap(), 2.0);
        assert_eq!(ok.input_bounds().unwrap(), [-1.0, 1.0]);
        let f = mk("nan").force(2.0, &flow).unwrap_err();
        assert_eq!(f.cause, FaultCause::NonFinite("force"));
        let f = mk("bad_bounds").input_bounds().unwrap_err();
        assert_eq!(f.cause, FaultCause::Invalid("input bounds"));
    }
}
