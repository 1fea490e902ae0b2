//! Mission node kinds, one file each: the kind's YAML form (its `…Spec`, whose doc comments
//! are the schema's and the reference's text), the unit, range and default of each of its
//! numeric fields (`FIELDS`), and its expansion into a plan node ([`NodeKind::expand`]).
//!
//! A kind is registered twice, by name: its variant of [`NodeSpec`] (what the YAML key is,
//! the kind's own description and its `x-category`), and its line in [`registered!`] below,
//! from which the expander calls it and the schema's `minimum`/`maximum`/`default` are
//! written ([`declared`]). The kinds that share one YAML form (the sequences and fallbacks,
//! `retry`/`repeat`, the three one-child decorators, `depth`/`altitude`) and `subtree` are
//! still expanded in [`crate::expand`] and declared in [`crate::fields::SCHEMA`]: a shared
//! form cannot tell here which kind it was written as.

use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::Desc;
use crate::plan::{PlanKind, PlanNode};
use crate::spec::NodeSpec;
use schemars::JsonSchema;
use serde_saphyr::Location;
use std::borrow::Cow;

pub mod actuators_available;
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
pub mod surface;
pub mod timeout;
pub mod track;
pub mod wait_gps_fix;
pub mod waypoint;

/// A node kind of this folder.
pub(crate) trait NodeKind {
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

/// The numeric fields of a node kind, for the schema.
pub(crate) trait Declared: JsonSchema {
    /// The fields every kind of its family takes (every behaviour's speed, depth, …).
    const COMMON: &'static [Desc] = &[];
    /// Its own fields.
    const FIELDS: &'static [Desc];
}

/// A registered node as the expander takes it: its kind as a mission writes it (`elapsed`:
/// a node's default name), its `name:`, and the kind's expansion.
pub(crate) struct Registered<'a> {
    pub kind: &'static str,
    pub name: &'a Option<String>,
    pub node: &'a dyn NodeKind,
}

/// Registers each kind: `Variant => module::Spec as "kind"`, the kind as a mission writes it.
macro_rules! registered {
    ($($variant:ident => $spec:ty as $kind:literal),* $(,)?) => {
        impl NodeSpec {
            /// This node as a kind of this folder, when it is one.
            pub(crate) fn registered(&self) -> Option<Registered<'_>> {
                match self {
                    $(NodeSpec::$variant(s) => Some(Registered {
                        kind: $kind,
                        name: &s.name,
                        node: s,
                    }),)*
                    _ => None,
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
    Parallel => parallel::ParallelSpec as "parallel",
    Timeout => timeout::TimeoutSpec as "timeout",
    InsidePolygon => inside_polygon::PolygonSpec as "inside_polygon",
    DistanceFrom => distance_from::DistanceFromSpec as "distance_from",
    Elapsed => elapsed::ElapsedSpec as "elapsed",
    NavSource => nav_source::NavSourceSpec as "nav_source",
    GpsFixAge => gps_fix_age::GpsFixAgeSpec as "gps_fix_age",
    ActuatorsAvailable => actuators_available::ActuatorsSpec as "actuators_available",
    Track => track::TrackSpec as "track",
    Waypoint => waypoint::WaypointSpec as "waypoint",
    Lawnmower => lawnmower::LawnmowerSpec as "lawnmower",
    Profile => profile::ProfileSpec as "profile",
    Hover => hover::HoverSpec as "hover",
    HoldPosition => hold_position::HoldPositionSpec as "hold_position",
    Dive => dive::DiveSpec as "dive",
    Surface => surface::SurfaceSpec as "surface",
    WaitGpsFix => wait_gps_fix::WaitGpsFixSpec as "wait_gps_fix",
}
