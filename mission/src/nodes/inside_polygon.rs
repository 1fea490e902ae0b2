//! `inside_polygon`: a condition on the horizontal position.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::Desc;
use crate::plan::{Condition, PlanKind, PlanNode};
use crate::spec::Position;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// At least three vertices, in order (either winding).
    pub points: Vec<Position>,
}

/// No numeric fields of its own: its vertex counts are every polygon's
/// ([`crate::fields::polygon`]).
impl Declared for PolygonSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for PolygonSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let points = x.polygon(&self.points, args, at)?;
        Ok((
            PlanKind::Condition(Condition::InsidePolygon { points }),
            vec![],
        ))
    }
}
