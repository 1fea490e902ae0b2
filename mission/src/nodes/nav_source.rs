//! `nav_source`: a condition on the level of the navigation hierarchy in use.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{self as f, Desc};
use crate::plan::{Condition, PlanKind, PlanNode};
use crate::spec::NavSourceName;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NavSourceSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS when the navigation source is one of these.
    pub any_of: Vec<NavSourceName>,
}

/// No numeric fields: the fewest sources is [`f::control::MIN_CHILDREN`], as for a list of
/// children.
impl Declared for NavSourceSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for NavSourceSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        _args: &Args,
        _path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        if self.any_of.len() < f::control::MIN_CHILDREN {
            return Err(x.err(at, "nav_source.any_of needs at least one source"));
        }
        let c = Condition::NavSource {
            any_of: self.any_of.clone(),
        };
        Ok((PlanKind::Condition(c), vec![]))
    }
}
