//! The one-child decorators without parameters: `invert`, `force_success` and
//! `force_failure`. They share one YAML form; each is registered with the plan node it
//! expands to.

use super::{Declared, SharedKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::Desc;
use crate::plan::{PlanKind, PlanNode};
use crate::spec::Node;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DecoratorSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// The decorated node.
    pub child: Box<Node>,
}

impl Declared for DecoratorSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl SharedKind for DecoratorSpec {
    /// The plan node: one of the decorator kinds without parameters.
    type Form = PlanKind;

    fn expand(
        &self,
        form: PlanKind,
        _kind: &'static str,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        Ok((form, vec![x.node_at(&self.child, args, path, 0)?]))
    }
}
