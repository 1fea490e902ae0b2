//! `depth_sensor`: trips on a NaN or invalid depth reading, a stale sensor, a frozen value or
//! a jump.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::CheckKind;
use crate::units::{Distance, Duration, Metres, Seconds};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DepthSensorSpec {
    /// Invalid readings for this long count as a fault.
    #[serde(default)]
    pub stale_after: Option<Duration>,
    /// A bit-identical reading for this long counts as frozen (default: off).
    #[serde(default)]
    pub frozen_after: Option<Duration>,
    /// A change larger than this between two readings counts as a jump (default: off).
    #[serde(default)]
    pub max_jump: Option<Distance>,
}

pub const STALE_AFTER: Field<Seconds> = Field::new("stale_after", 0.0, 1.0e5).or(2.0);
pub const FROZEN_AFTER: Field<Seconds> = Field::new("frozen_after", 0.0, 1.0e5).optional();
pub const MAX_JUMP: Field<Metres> = Field::new("max_jump", 0.0, 11_000.0).optional();

impl Declared for DepthSensorSpec {
    const FIELDS: &'static [Desc] = &[STALE_AFTER.desc(), FROZEN_AFTER.desc(), MAX_JUMP.desc()];
}

impl Check for DepthSensorSpec {
    fn expand(
        &self,
        kind: &'static str,
        x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        let (a, c) = (Args::new(), format!("{kind}."));
        Ok(CheckKind::DepthSensor {
            stale_after_s: x.value(&STALE_AFTER, &c, &self.stale_after, &a)?,
            frozen_after_s: x.opt(&FROZEN_AFTER, &c, &self.frozen_after, &a)?,
            max_jump_m: x.opt(&MAX_JUMP, &c, &self.max_jump, &a)?,
        })
    }
}
