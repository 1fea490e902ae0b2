// `#[sabi_trait]` expands to impls inside a const block, which rustc flags as non-local.
#![allow(non_local_definitions)]

//! The plugin kinds, twice: the safe Rust traits a plugin author implements, and the
//! `#[sabi_trait]` objects that cross the boundary.
//!
//! Authors never implement the `*Ffi` traits. The export macro wraps each author type in
//! [`Guarded`], which runs every call inside `catch_unwind` *in the plugin* and turns a panic
//! into a [`PluginError`] of kind `Panic`: a panic must never reach the FFI boundary, where
//! abi_stable would abort the whole process. After a panic the instance is poisoned and every
//! later call returns an error, because its state can no longer be trusted.
//!
//! Per-tick methods take inputs by reference and write into buffers the caller owns; the
//! wrapper allocates only on the error path.

use crate::describe::{ErrorKind, PluginError, PluginRole};
use crate::host::{Context, Logger};
use crate::params::{ParamSpec, Params};
use crate::types::*;
use abi_stable::{
    sabi_trait,
    std_types::{RBox, RResult},
};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Identity and construction, shared by every kind.
pub trait Plugin: Sized + Send + 'static {
    /// Lowercase dotted id, unique across all loaded files (`vendor.kind.name`).
    const ID: &'static str;
    const ROLE: PluginRole;
    /// Semantic version of this plugin.
    const VERSION: &'static str;
    /// One line.
    const DESCRIPTION: &'static str;
    /// Every parameter, with unit, default and range. The JSON Schema is derived from it.
    const PARAMS: &'static [ParamSpec];

    /// Builds an instance from validated parameters. Reject combinations that the per-field
    /// ranges cannot express here, with an error naming the parameter.
    fn new(params: &Params, ctx: &Context) -> Result<Self, PluginError>;
}

/// A guidance mode serving one plane (Sec. 4.3).
pub trait Guidance: Plugin {
    /// One guidance step. Writes only the DOFs of this mode's plane.
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError>;
    /// Forget all state (integrators, filters).
    /// Guidance `reset` is called only when a mode becomes active in its plane, before its `step`.
    /// A new track (S or D changed) is not announced: a mode whose state belongs to one
    /// track watches S and D itself.
    fn reset(&mut self) {}
}

/// A 3-DOF regulator (Sec. 4.4): forces (velocity role) or moments (orientation role) in {b}.
/// A component whose set-point is inactive must come out 0.
pub trait Regulator: Plugin {
    fn step(&mut self, input: &RegulatorInput) -> Result<Vec3, PluginError>;
    /// Forget the integral and derivative state.
    fn reset(&mut self) {}
}

/// An avoidance strategy (Sec. 4.2).
pub trait Avoidance: Plugin {
    /// Reactive pass: write a goal and constraints that are never less safe than the input.
    /// Deliberative strategies pass the input through unchanged with status `Clear`.
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> Result<(), PluginError>;
    /// Deliberative pass, called only after a reactive strategy signalled `Failure`. Writes a
    /// path and returns true when it has one to recommend to the helm.
    fn propose(&mut self, input: &AvoidanceInput, out: &mut Path) -> Result<bool, PluginError> {
        let _ = (input, out);
        Ok(false)
    }
    fn reset(&mut self) {}
}

/// A control allocation algorithm (Sec. 4.5).
pub trait Allocator: Plugin {
    fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> Result<(), PluginError>;
    fn reset(&mut self) {}
}

/// An effector model f = h(u) of (16), with its inverse.
pub trait Effector: Plugin {
    /// Force f = h(u), N, along the effector's positive direction f̄.
    fn force(&self, command: f64, flow: &FlowState) -> Result<f64, PluginError>;
    /// Command u = h⁻¹(f) that produces `force` (before clamping to the input bounds).
    fn command(&self, force: f64, flow: &FlowState) -> Result<f64, PluginError>;
    /// Input bounds [u_min, u_max] of the feasibility set 𝒰 (21).
    fn input_bounds(&self) -> [f64; 2];
}

#[sabi_trait]
pub trait GuidanceFfi: Send {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> RResult<(), PluginError>;
    #[sabi(last_prefix_field)]
    fn reset(&mut self) -> RResult<(), PluginError>;
}

#[sabi_trait]
pub trait RegulatorFfi: Send {
    fn step(&mut self, input: &RegulatorInput, out: &mut Vec3) -> RResult<(), PluginError>;
    #[sabi(last_prefix_field)]
    fn reset(&mut self) -> RResult<(), PluginError>;
}

#[sabi_trait]
pub trait AvoidanceFfi: Send {
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> RResult<(), PluginError>;
    fn propose(&mut self, input: &AvoidanceInput, out: &mut Path) -> RResult<bool, PluginError>;
    #[sabi(last_prefix_field)]
    fn reset(&mut self) -> RResult<(), PluginError>;
}

#[sabi_trait]
pub trait AllocatorFfi: Send {
    fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> RResult<(), PluginError>;
    #[sabi(last_prefix_field)]
    fn reset(&mut self) -> RResult<(), PluginError>;
}

#[sabi_trait]
pub trait EffectorFfi: Send {
    fn force(&mut self, command: f64, flow: &FlowState) -> RResult<f64, PluginError>;
    fn command(&mut self, force: f64, flow: &FlowState) -> RResult<f64, PluginError>;
    #[sabi(last_prefix_field)]
    fn input_bounds(&mut self) -> RResult<[f64; 2], PluginError>;
}

/// A guidance instance owned by the executive.
pub type GuidanceBox = GuidanceFfi_TO<'static, RBox<()>>;
pub type RegulatorBox = RegulatorFfi_TO<'static, RBox<()>>;
pub type AvoidanceBox = AvoidanceFfi_TO<'static, RBox<()>>;
pub type AllocatorBox = AllocatorFfi_TO<'static, RBox<()>>;
pub type EffectorBox = EffectorFfi_TO<'static, RBox<()>>;

/// An author's plugin behind the panic guard. See the module docs.
pub struct Guarded<T> {
    inner: T,
    log: Logger,
    poisoned: bool,
}

impl<T: Plugin> Guarded<T> {
    pub fn new(inner: T, log: Logger) -> Guarded<T> {
        Guarded {
            inner,
            log,
            poisoned: false,
        }
    }

    fn call<R>(
        &mut self,
        what: &str,
        f: impl FnOnce(&mut T) -> Result<R, PluginError>,
    ) -> RResult<R, PluginError> {
        contain(
            T::ID,
            &mut self.poisoned,
            self.log,
            what,
            || f(&mut self.inner),
            |m| PluginError::new(ErrorKind::Panic, m),
        )
    }
}

/// Runs one call of plugin `id` under `catch_unwind`: refused once `poisoned`; a panic
/// poisons the instance, is logged, and becomes the error `panicked` makes of its message.
pub(crate) fn contain<R, E>(
    id: &str,
    poisoned: &mut bool,
    log: Logger,
    what: &str,
    f: impl FnOnce() -> Result<R, E>,
    panicked: impl FnOnce(String) -> E,
) -> RResult<R, E> {
    if *poisoned {
        return RResult::RErr(panicked(format!("{id}: unusable after an earlier panic")));
    }
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r.into(),
        Err(payload) => {
            *poisoned = true;
            let msg = format!("{id} panicked in {what}: {}", panic_message(&*payload));
            log.error(&msg);
            RResult::RErr(panicked(msg))
        }
    }
}

/// The text of a panic payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".to_string()
    }
}

/// Runs `f` and turns a panic into a `PluginError` (for calls outside an instance, such as
/// construction and the catalogue).
pub fn guard<R>(what: &str, f: impl FnOnce() -> Result<R, PluginError>) -> RResult<R, PluginError> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r.into(),
        Err(payload) => RResult::RErr(PluginError::new(
            ErrorKind::Panic,
            format!("panicked in {what}: {}", panic_message(&*payload)),
        )),
    }
}

impl<T: Guidance> GuidanceFfi for Guarded<T> {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> RResult<(), PluginError> {
        self.call("step", |p| p.step(input, out))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        self.call("reset", |p| {
            p.reset();
            Ok(())
        })
    }
}

impl<T: Regulator> RegulatorFfi for Guarded<T> {
    fn step(&mut self, input: &RegulatorInput, out: &mut Vec3) -> RResult<(), PluginError> {
        self.call("step", |p| {
            *out = p.step(input)?;
            Ok(())
        })
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        self.call("reset", |p| {
            p.reset();
            Ok(())
        })
    }
}

impl<T: Avoidance> AvoidanceFfi for Guarded<T> {
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> RResult<(), PluginError> {
        self.call("react", |p| p.react(input, out))
    }
    fn propose(&mut self, input: &AvoidanceInput, out: &mut Path) -> RResult<bool, PluginError> {
        self.call("propose", |p| p.propose(input, out))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        self.call("reset", |p| {
            p.reset();
            Ok(())
        })
    }
}

impl<T: Allocator> AllocatorFfi for Guarded<T> {
    fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> RResult<(), PluginError> {
        self.call("solve", |p| p.solve(problem, out))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        self.call("reset", |p| {
            p.reset();
            Ok(())
        })
    }
}

impl<T: Effector> EffectorFfi for Guarded<T> {
    fn force(&mut self, command: f64, flow: &FlowState) -> RResult<f64, PluginError> {
        self.call("force", |p| p.force(command, flow))
    }
    fn command(&mut self, force: f64, flow: &FlowState) -> RResult<f64, PluginError> {
        self.call("command", |p| p.command(force, flow))
    }
    fn input_bounds(&mut self) -> RResult<[f64; 2], PluginError> {
        self.call("input_bounds", |p| Ok(p.input_bounds()))
    }
}
