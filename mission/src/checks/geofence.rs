//! `geofence`: trips when the vehicle leaves a polygon.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::Desc;
use crate::plan::CheckKind;
use crate::spec::Position;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GeofenceSpec {
    /// Polygon vertices, at least three.
    pub polygon: Vec<Position>,
}

impl Declared for GeofenceSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl Check for GeofenceSpec {
    fn expand(
        &self,
        _kind: &'static str,
        x: &mut Expander<'_>,
        at: Location,
    ) -> Result<CheckKind, MissionError> {
        Ok(CheckKind::Geofence {
            polygon: x.polygon(&self.polygon, &Args::new(), at)?,
        })
    }
}
