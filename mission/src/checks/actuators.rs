//! `actuators`: trips while one of the listed effectors is unavailable.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::Expander;
use crate::fields::Desc;
use crate::plan::CheckKind;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorCheckSpec {
    /// Effector indices to watch (default: all of them).
    #[serde(default)]
    pub indices: Option<Vec<u8>>,
}

impl Declared for ActuatorCheckSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl Check for ActuatorCheckSpec {
    fn expand(
        &self,
        _kind: &'static str,
        x: &mut Expander<'_>,
        at: Location,
    ) -> Result<CheckKind, MissionError> {
        let mask = match &self.indices {
            Some(idx) => {
                x.indices(idx, at)?;
                crate::plan::effector_mask(idx)
            }
            None => u16::MAX,
        };
        Ok(CheckKind::Actuators { mask })
    }
}
