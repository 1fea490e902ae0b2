//! `mission_timeout`: trips when mission time exceeds a limit.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::CheckKind;
use crate::units::{Duration, Seconds};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MissionTimeoutSpec {
    /// Longest mission time, from the start of the run.
    pub limit: Duration,
}

pub const LIMIT: Field<Seconds> = Field::new("limit", 1.0, 1.0e8);

impl Declared for MissionTimeoutSpec {
    const FIELDS: &'static [Desc] = &[LIMIT.desc()];
}

impl Check for MissionTimeoutSpec {
    fn expand(
        &self,
        kind: &'static str,
        x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        let limit_s = x.get(&LIMIT, &format!("{kind}."), &self.limit, &Args::new())?;
        Ok(CheckKind::MissionTimeout { limit_s })
    }
}
