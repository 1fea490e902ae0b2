//! The control nodes that tick a list of children: `sequence`, `memory_sequence`,
//! `fallback`, `reactive_sequence` and `reactive_fallback`. They share one YAML form; each
//! is registered with the plan node it expands to.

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
pub struct ControlSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// The child nodes, in order.
    pub children: Vec<Node>,
}

impl Declared for ControlSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl SharedKind for ControlSpec {
    /// The plan node: one of the control kinds without parameters.
    type Form = PlanKind;

    fn expand(
        &self,
        form: PlanKind,
        _kind: &'static str,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        Ok((form, x.children(&self.children, args, path, at)?))
    }
}
