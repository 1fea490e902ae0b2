//! `distance_from`: a circular geofence, the horizontal distance from a point.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::{Condition, PlanKind, PlanNode};
use crate::spec::Position;
use crate::units::{Distance, Metres};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DistanceFromSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Centre of the circle.
    pub point: Position,
    /// SUCCESS while the horizontal distance is at most this.
    pub max: Distance,
}

pub const MAX: Field<Metres> = Field::new("max", 0.0, 1.0e7);

impl Declared for DistanceFromSpec {
    const FIELDS: &'static [Desc] = &[MAX.desc()];
}

impl NodeKind for DistanceFromSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let point = x.pos(&self.point, args)?;
        let max_m = x.get(&MAX, "distance_from.", &self.max, args)?;
        let c = Condition::DistanceFrom { point, max_m };
        Ok((PlanKind::Condition(c), vec![]))
    }
}
