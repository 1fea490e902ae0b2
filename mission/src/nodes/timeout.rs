//! `timeout`: a decorator that halts its child after a mission time.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::{PlanKind, PlanNode};
use crate::spec::Node;
use crate::units::{Duration, Seconds};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimeoutSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Longest run of the child, mission time.
    pub after: Duration,
    /// The decorated node.
    pub child: Box<Node>,
}

pub const AFTER: Field<Seconds> = Field::new("after", 0.001, 1.0e7);

impl Declared for TimeoutSpec {
    const FIELDS: &'static [Desc] = &[AFTER.desc()];
}

impl NodeKind for TimeoutSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let after_s = x.get(&AFTER, "timeout.", &self.after, args)?;
        let child = x.node_at(&self.child, args, path, 0)?;
        Ok((PlanKind::Timeout { after_s }, vec![child]))
    }
}
