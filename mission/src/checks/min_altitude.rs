//! `min_altitude`: trips when the altitude above the seabed (with bottom lock) is below a
//! limit.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::CheckKind;
use crate::units::{Distance, Metres};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MinAltitudeSpec {
    /// The lowest altitude allowed above the seabed.
    pub limit: Distance,
    /// Band the altitude must move back above before the check clears.
    #[serde(default)]
    pub hysteresis: Option<Distance>,
}

pub const LIMIT: Field<Metres> = Field::new("limit", 0.0, 1000.0);

impl Declared for MinAltitudeSpec {
    const FIELDS: &'static [Desc] = &[LIMIT.desc(), super::HYSTERESIS.desc()];
}

impl Check for MinAltitudeSpec {
    fn expand(
        &self,
        kind: &'static str,
        x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        let (a, c) = (Args::new(), format!("{kind}."));
        Ok(CheckKind::MinAltitude {
            limit_m: x.get(&LIMIT, &c, &self.limit, &a)?,
            hysteresis_m: x.value(&super::HYSTERESIS, &c, &self.hysteresis, &a)?,
        })
    }
}
