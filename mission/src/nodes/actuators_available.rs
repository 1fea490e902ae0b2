//! `actuators_available`: a condition on the availability of listed effectors.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::Desc;
use crate::plan::{Condition, PlanKind, PlanNode};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Effector indices (0-based, in vehicle-file order); SUCCESS when all are available.
    pub indices: Vec<u8>,
}

/// No numeric fields: its indices are bounded by the plugin ABI's most effectors.
impl Declared for ActuatorsSpec {
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for ActuatorsSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        _args: &Args,
        _path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        x.indices(&self.indices, at)?;
        let c = Condition::ActuatorsAvailable {
            indices: self.indices.clone(),
        };
        Ok((PlanKind::Condition(c), vec![]))
    }
}
