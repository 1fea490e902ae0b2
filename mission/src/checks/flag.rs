//! `plugin` and `leak`: checks without settings, on a condition the chain or the vehicle
//! reports. They share one YAML form; each is registered with the check it expands to.

use super::{Declared, SharedCheck};
use crate::error::MissionError;
use crate::expand::Expander;
use crate::fields::Desc;
use crate::plan::CheckKind;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmptySpec {}

impl Declared for EmptySpec {
    const FIELDS: &'static [Desc] = &[];
}

impl SharedCheck for EmptySpec {
    /// The check: one of the kinds without settings.
    type Form = CheckKind;

    fn expand(
        &self,
        form: CheckKind,
        _kind: &'static str,
        _x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        Ok(form)
    }
}
