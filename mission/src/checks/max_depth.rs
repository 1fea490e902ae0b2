//! `max_depth`: trips when the depth exceeds a limit.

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
pub struct MaxDepthSpec {
    /// The deepest depth allowed, positive down.
    pub limit: Distance,
    /// Band the depth must move back above before the check clears.
    #[serde(default)]
    pub hysteresis: Option<Distance>,
}

pub const LIMIT: Field<Metres> = Field::new("limit", 0.0, 11_000.0);

impl Declared for MaxDepthSpec {
    const FIELDS: &'static [Desc] = &[LIMIT.desc(), super::HYSTERESIS.desc()];
}

impl Check for MaxDepthSpec {
    fn expand(
        &self,
        kind: &'static str,
        x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        let (a, c) = (Args::new(), format!("{kind}."));
        Ok(CheckKind::MaxDepth {
            limit_m: x.get(&LIMIT, &c, &self.limit, &a)?,
            hysteresis_m: x.value(&super::HYSTERESIS, &c, &self.hysteresis, &a)?,
        })
    }
}
