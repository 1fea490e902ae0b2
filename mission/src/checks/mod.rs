//! Health checks, one file each (the checks without settings, `plugin` and `leak`, share
//! one): the check's YAML form (its `…Spec`, whose doc comments are the schema's and the
//! reference's text), the unit, range and default of each of its numeric fields
//! ([`Declared::FIELDS`]), and its expansion into the plan's [`CheckKind`] ([`Check::expand`],
//! or [`SharedCheck::expand`] for a shared form).
//!
//! A check is registered by one line of [`registered!`] below, as a node kind is in
//! [`crate::nodes`]: its variant of [`CheckSpec`] with its form, its YAML key (a check's
//! default name), and the doc comment that describes it. The fields every check takes
//! (`action`, `debounce`, …) are [`crate::spec::HealthSpec`]'s.

use crate::error::MissionError;
use crate::expand::Expander;
use crate::fields::{Declared, Desc, Field};
use crate::plan::CheckKind;
use crate::units::Metres;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;
use std::borrow::Cow;

pub mod actuators;
pub mod depth_sensor;
pub mod flag;
pub mod geofence;
pub mod link;
pub mod max_depth;
pub mod min_altitude;
pub mod mission_timeout;
pub mod navigation;

/// The band a depth or altitude must move back by before its check clears.
pub const HYSTERESIS: Field<Metres> = Field::new("hysteresis", 0.0, 1000.0).or(1.0);

/// A check of this folder with a YAML form of its own.
pub(crate) trait Check {
    /// What the check watches; `kind` is its YAML key, `at` where the check is written.
    fn expand(
        &self,
        kind: &'static str,
        x: &mut Expander<'_>,
        at: Location,
    ) -> Result<CheckKind, MissionError>;
}

/// A YAML form that several checks share: each is registered with its `Form`.
pub(crate) trait SharedCheck {
    /// What tells the checks of this form apart.
    type Form;

    /// As [`Check::expand`], for the check registered with `form`.
    fn expand(
        &self,
        form: Self::Form,
        kind: &'static str,
        x: &mut Expander<'_>,
        at: Location,
    ) -> Result<CheckKind, MissionError>;
}

/// Registers each check: `Variant(module::Spec) as "kind"`, with `= form` after the spec for
/// a form several checks share ([`SharedCheck`]), and the check's description as the line's
/// doc comment.
macro_rules! registered {
    (@expand $s:ident $x:ident $at:ident $kind:literal) => {
        Check::expand($s, $kind, $x, $at)
    };
    (@expand $s:ident $x:ident $at:ident $kind:literal $form:expr) => {
        SharedCheck::expand($s, $form, $kind, $x, $at)
    };
    ($($(#[$doc:meta])* $variant:ident($spec:ty $(= $form:expr)?) as $kind:literal),* $(,)?) => {
        /// What a health check watches.
        #[derive(Debug, Clone, Deserialize, JsonSchema)]
        pub enum CheckSpec {
            $(
                $(#[$doc])*
                #[serde(rename = $kind)]
                $variant($spec),
            )*
        }

        impl CheckSpec {
            /// The check as a mission writes it: the YAML key, and an unnamed check's name.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(CheckSpec::$variant(_) => $kind,)*
                }
            }

            /// What the check watches; `at` is where it is written.
            pub(crate) fn expand(
                &self,
                x: &mut Expander<'_>,
                at: Location,
            ) -> Result<CheckKind, MissionError> {
                match self {
                    $(CheckSpec::$variant(s) => registered!(@expand s x at $kind $($form)?),)*
                }
            }
        }

        /// Each registered check's schema definition and its numeric fields.
        pub fn declared() -> Vec<(Cow<'static, str>, &'static [Desc])> {
            vec![$((<$spec>::schema_name(), <$spec as Declared>::FIELDS),)*]
        }
    };
}

registered! {
    /// Trips when depth exceeds `limit`; clears below `limit − hysteresis`.
    MaxDepth(max_depth::MaxDepthSpec) as "max_depth",
    /// Trips when altitude (with bottom lock) is below `limit`; clears above `limit + hysteresis`.
    MinAltitude(min_altitude::MinAltitudeSpec) as "min_altitude",
    /// Trips on a NaN or invalid reading, a stale sensor, a frozen value or a jump.
    DepthSensor(depth_sensor::DepthSensorSpec) as "depth_sensor",
    /// Trips while the navigation source is not one of `allowed`.
    Navigation(navigation::NavigationCheckSpec) as "navigation",
    /// Trips while one of the listed effectors (default: any) is unavailable.
    Actuators(actuators::ActuatorCheckSpec) as "actuators",
    /// Trips while a slot of the chain has no working plugin left: its plugin faulted and no
    /// fallback took over (a fault that a fallback absorbs is an event, not a trip). A mission
    /// without a `plugin` check gets one with action `emergency` and no debounce: the vehicle
    /// never flies on without a stage of its chain.
    Plugin(flag::EmptySpec = CheckKind::Plugin) as "plugin",
    /// Trips when mission time exceeds `limit`.
    MissionTimeout(mission_timeout::MissionTimeoutSpec) as "mission_timeout",
    /// Trips when the vehicle leaves the polygon.
    Geofence(geofence::GeofenceSpec) as "geofence",
    /// Trips on a leak.
    Leak(flag::EmptySpec = CheckKind::Leak) as "leak",
    /// Trips when nothing has arrived from the vehicle over its link for `silent_after`: a
    /// real-time flight on a vehicle over the link (`run --connect`) that has lost it. A
    /// mission without a `link` check gets one with `silent_after: 1 s`, action `emergency`
    /// and no debounce. It never trips in the built-in simulator, whose vehicle is always
    /// there, nor in lockstep, where a tick waits for the vehicle's clock.
    Link(link::LinkCheckSpec) as "link",
}
