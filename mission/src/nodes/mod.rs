//! Mission node kinds, one file each (a family of kinds that share one YAML form, one file
//! for the family): the kind's YAML form (its `…Spec`, whose doc comments are the schema's
//! and the reference's text), the unit, range and default of each of its numeric fields
//! ([`Declared::FIELDS`]), and its expansion into a plan node ([`NodeKind::expand`], or
//! [`SharedKind::expand`] for a shared form).
//!
//! A kind is registered by one line of [`registered!`] below: its category, its variant of
//! [`NodeSpec`] with its form, its YAML key, and the doc comment that describes it. From
//! that line come the mission file's `NodeSpec` (serde reads the key from it, the schema the
//! description and the `x-category`), the expander's call, the node's default name, and the
//! schema's `minimum`/`maximum`/`default` ([`declared`]).

use crate::error::MissionError;
use crate::expand::{Args, Expander};
pub(crate) use crate::fields::Declared;
use crate::fields::Desc;
use crate::plan::{PlanKind, PlanNode};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;
use std::borrow::Cow;

pub mod actuators_available;
pub mod control;
pub mod count;
pub mod decorator;
pub mod distance_from;
pub mod dive;
pub mod elapsed;
pub mod gps_fix_age;
pub mod hold_position;
pub mod hover;
pub mod inside_polygon;
pub mod lawnmower;
pub mod nav_source;
pub mod parallel;
pub mod profile;
pub mod range;
pub mod subtree;
pub mod surface;
pub mod timeout;
pub mod track;
pub mod wait_gps_fix;
pub mod waypoint;

/// A node kind of this folder with a YAML form of its own.
pub(crate) trait NodeKind {
    /// The name of an unnamed node, when not its kind.
    fn default_name(&self) -> Option<&str> {
        None
    }

    /// The plan node's kind and children; `path` is the node's own path, `at` where it is
    /// written.
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError>;
}

/// A YAML form that several kinds share: each kind is registered with its `Form`, which tells
/// the expansion what the node was written as.
pub(crate) trait SharedKind {
    /// What tells the kinds of this form apart.
    type Form;

    /// As [`NodeKind::expand`], for the node written as `kind`, registered with `form`.
    fn expand(
        &self,
        form: Self::Form,
        kind: &'static str,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError>;
}

/// Registers each kind: `"category": Variant(module::Spec) as "kind"`, with `= form` after
/// the spec for a form several kinds share ([`SharedKind`]), and the kind's description as
/// the line's doc comment. `kind` is the YAML key, and an unnamed node's default name.
macro_rules! registered {
    (@expand $s:ident $x:ident $args:ident $path:ident $at:ident $kind:literal) => {
        NodeKind::expand($s, $x, $args, $path, $at)
    };
    (@expand $s:ident $x:ident $args:ident $path:ident $at:ident $kind:literal $form:expr) => {
        SharedKind::expand($s, $form, $kind, $x, $args, $path, $at)
    };
    (@default $s:ident) => {
        NodeKind::default_name($s)
    };
    (@default $s:ident $form:expr) => {
        None
    };
    ($($(#[$doc:meta])* $category:literal: $variant:ident($spec:ty $(= $form:expr)?) as $kind:literal),* $(,)?) => {
        /// Every node kind, written as a one-key mapping `kind: {fields}`.
        #[derive(Debug, Clone, Deserialize, JsonSchema)]
        pub enum NodeSpec {
            $(
                $(#[$doc])*
                #[serde(rename = $kind)]
                #[schemars(extend("x-category" = $category))]
                $variant($spec),
            )*
        }

        impl NodeSpec {
            /// The kind as a mission writes it: the YAML key, and an unnamed node's name.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(NodeSpec::$variant(_) => $kind,)*
                }
            }

            /// The name a node is shown with: its `name:`, else its kind's default name.
            pub(crate) fn name(&self) -> Option<&str> {
                match self {
                    $(NodeSpec::$variant(s) => {
                        s.name.as_deref().or_else(|| registered!(@default s $($form)?))
                    })*
                }
            }

            /// The plan node's kind and children; `path` is the node's own path, `at` where
            /// it is written.
            pub(crate) fn expand(
                &self,
                x: &mut Expander<'_>,
                args: &Args,
                path: &str,
                at: Location,
            ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
                match self {
                    $(NodeSpec::$variant(s) => {
                        registered!(@expand s x args path at $kind $($form)?)
                    })*
                }
            }
        }

        /// Each registered kind's schema definition and its numeric fields.
        pub fn declared() -> Vec<(Cow<'static, str>, &'static [Desc])> {
            vec![$(
                (<$spec>::schema_name(), <$spec as Declared>::COMMON),
                (<$spec>::schema_name(), <$spec as Declared>::FIELDS),
            )*]
        }
    };
}

registered! {
    /// Ticks its children in order, remembering the running one: SUCCESS when the last
    /// succeeds, FAILURE as soon as one fails (the next run starts again from the first child).
    /// Earlier children are not re-ticked while a later one runs: a list of legs advances.
    "control": Sequence(control::ControlSpec = PlanKind::Sequence) as "sequence",
    /// A sequence that keeps its place when halted (BehaviorTree.CPP's SequenceWithMemory):
    /// under a reactive guard, a survey interrupted at leg 3 resumes at leg 3 (the leg starts
    /// afresh). After a FAILURE the failed child is retried first when the sequence runs again.
    "control": MemorySequence(control::ControlSpec = PlanKind::MemorySequence) as "memory_sequence",
    /// Tries its children in order until one succeeds (a list of alternatives): SUCCESS on the
    /// first success, FAILURE when the last child fails; remembers the running child.
    "control": Fallback(control::ControlSpec = PlanKind::Fallback) as "fallback",
    /// Re-checks every child from the first on every tick: the guards before a running
    /// behaviour are evaluated again each time, and a failing guard halts it (FAILURE).
    "control": ReactiveSequence(control::ControlSpec = PlanKind::ReactiveSequence) as "reactive_sequence",
    /// Re-tries every child from the first on every tick: a higher-priority child that starts
    /// to succeed pre-empts (halts) a lower one that was running.
    "control": ReactiveFallback(control::ControlSpec = PlanKind::ReactiveFallback) as "reactive_fallback",
    /// Ticks every child that has not completed yet, every tick; SUCCESS and FAILURE by the
    /// thresholds. Children still running are halted when it completes.
    "control": Parallel(parallel::ParallelSpec) as "parallel",
    /// Lets its child run for at most `after` of mission time from its first tick, then halts
    /// it: FAILURE (unlike a behaviour's own `timeout:`, which ends it per (1) as a success).
    "decorator": Timeout(timeout::TimeoutSpec) as "timeout",
    /// Gives its child up to `times` attempts: after a FAILURE with attempts left the child
    /// starts afresh on the next tick; FAILURE after the last attempt.
    "decorator": Retry(count::CountSpec = count::Counted::Attempts) as "retry",
    /// Runs its child to SUCCESS `times` times (starting it again on the next tick); FAILURE
    /// as soon as the child fails.
    "decorator": Repeat(count::CountSpec = count::Counted::Successes) as "repeat",
    /// Swaps SUCCESS and FAILURE of its child; RUNNING passes through.
    "decorator": Invert(decorator::DecoratorSpec = PlanKind::Invert) as "invert",
    /// SUCCESS whenever its child completes (SUCCESS or FAILURE); RUNNING passes through.
    "decorator": ForceSuccess(decorator::DecoratorSpec = PlanKind::ForceSuccess) as "force_success",
    /// FAILURE whenever its child completes (SUCCESS or FAILURE); RUNNING passes through.
    "decorator": ForceFailure(decorator::DecoratorSpec = PlanKind::ForceFailure) as "force_failure",
    /// SUCCESS when min ≤ d̂ ≤ max: navigation depth, m, positive down (NED z). A NaN depth
    /// is FAILURE.
    "condition": Depth(range::RangeSpec = range::Ranged::Depth) as "depth",
    /// SUCCESS when min ≤ ĥ ≤ max: altitude above the seabed, m, positive up. FAILURE when
    /// the DVL has no bottom lock: an unknown altitude is never assumed safe.
    "condition": Altitude(range::RangeSpec = range::Ranged::Altitude) as "altitude",
    /// SUCCESS when the horizontal position (north, east in {n}) is inside the polygon
    /// (even–odd rule; points exactly on an edge may fall either way).
    "condition": InsidePolygon(inside_polygon::PolygonSpec) as "inside_polygon",
    /// SUCCESS when the horizontal distance from the vehicle to `point` is at most `max`
    /// (a circular geofence).
    "condition": DistanceFrom(distance_from::DistanceFromSpec) as "distance_from",
    /// SUCCESS when at_least ≤ t − t_start < less_than, t_start being the helm's first tick
    /// (either bound optional).
    "condition": Elapsed(elapsed::ElapsedSpec) as "elapsed",
    /// SUCCESS when the navigation solution comes from one of the listed levels of the
    /// hierarchy (Sec. 4.1).
    "condition": NavSource(nav_source::NavSourceSpec) as "nav_source",
    /// SUCCESS when the last GPS fix is at most `max` old; with no fix yet the age is +∞
    /// and the condition fails.
    "condition": GpsFixAge(gps_fix_age::GpsFixAgeSpec) as "gps_fix_age",
    /// SUCCESS when every listed effector (vehicle-file order, 0-based) is available.
    "condition": ActuatorsAvailable(actuators_available::ActuatorsSpec) as "actuators_available",
    "behaviour": Track(track::TrackSpec) as "track",
    "behaviour": Waypoint(waypoint::WaypointSpec) as "waypoint",
    "behaviour": Lawnmower(lawnmower::LawnmowerSpec) as "lawnmower",
    "behaviour": Profile(profile::ProfileSpec) as "profile",
    "behaviour": Hover(hover::HoverSpec) as "hover",
    "behaviour": HoldPosition(hold_position::HoldPositionSpec) as "hold_position",
    "behaviour": Dive(dive::DiveSpec) as "dive",
    "behaviour": Surface(surface::SurfaceSpec) as "surface",
    "behaviour": WaitGpsFix(wait_gps_fix::WaitGpsFixSpec) as "wait_gps_fix",
    /// Calls a reusable subtree from `subtrees:`, its `$name` parameters replaced by `args`
    /// (expanded at load; cycles are errors).
    "reuse": Subtree(subtree::SubtreeCall) as "subtree",
}
