//! `gps_fix_age`: a condition on the age of the last GPS fix.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::{Condition, PlanKind, PlanNode};
use crate::units::{Duration, Seconds};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GpsFixAgeSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS when the last GPS fix is at most this old.
    pub max: Duration,
}

pub const MAX: Field<Seconds> = Field::new("max", 0.0, 1.0e8);

impl Declared for GpsFixAgeSpec {
    const FIELDS: &'static [Desc] = &[MAX.desc()];
}

impl NodeKind for GpsFixAgeSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let max_s = x.get(&MAX, "gps_fix_age.", &self.max, args)?;
        Ok((PlanKind::Condition(Condition::GpsFixAge { max_s }), vec![]))
    }
}
