//! `navigation`: trips while the navigation source is not one of a list.

use super::{Check, Declared};
use crate::error::MissionError;
use crate::expand::Expander;
use crate::fields::Desc;
use crate::plan::CheckKind;
use crate::spec::NavSourceName;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NavigationCheckSpec {
    /// Navigation sources that are acceptable.
    pub allowed: Vec<NavSourceName>,
}

impl Declared for NavigationCheckSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl Check for NavigationCheckSpec {
    fn expand(
        &self,
        _kind: &'static str,
        _x: &mut Expander<'_>,
        _at: Location,
    ) -> Result<CheckKind, MissionError> {
        Ok(CheckKind::Navigation {
            allowed: self.allowed.clone(),
        })
    }
}
