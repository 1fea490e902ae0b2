//! `link`: trips when the vehicle over the link has been silent too long.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::CheckKind;
use crate::units::{Duration, Seconds};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LinkCheckSpec {
    /// How long the vehicle may be silent (no message of any kind from it) before the check
    /// trips.
    #[serde(default)]
    pub silent_after: Option<Duration>,
}

pub const SILENT_AFTER: Field<Seconds> = Field::new("silent_after", 0.1, 3600.0).or(1.0);

impl Declared for LinkCheckSpec {
    const FIELDS: &'static [Desc] = &[SILENT_AFTER.desc()];
}

impl Check for LinkCheckSpec {
    fn expand(
        &self,
        kind: &'static str,
        x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        let c = format!("{kind}.");
        let silent_after_s = x.value(&SILENT_AFTER, &c, &self.silent_after, &Args::new())?;
        Ok(CheckKind::Link { silent_after_s })
    }
}
