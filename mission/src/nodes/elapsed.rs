//! `elapsed`: a condition on the mission time since the helm's first tick.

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
pub struct ElapsedSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS while mission time is below this (default: no upper bound).
    #[serde(default)]
    pub less_than: Option<Duration>,
    /// SUCCESS once mission time reaches this.
    #[serde(default)]
    pub at_least: Option<Duration>,
}

pub const AT_LEAST: Field<Seconds> = Field::new("at_least", 0.0, 1.0e8).or(0.0);
pub const LESS_THAN: Field<Seconds> = Field::new("less_than", 0.0, 1.0e8).optional();

impl Declared for ElapsedSpec {
    const FIELDS: &'static [Desc] = &[AT_LEAST.desc(), LESS_THAN.desc()];
}

impl NodeKind for ElapsedSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let at_least_s = x.value(&AT_LEAST, "elapsed.", &self.at_least, args)?;
        let less_than_s = x
            .opt(&LESS_THAN, "elapsed.", &self.less_than, args)?
            .unwrap_or(f64::INFINITY);
        if self.at_least.is_none() && self.less_than.is_none() {
            return Err(x.err(at, "elapsed needs `at_least`, `less_than` or both"));
        }
        let c = Condition::Elapsed {
            at_least_s,
            less_than_s,
        };
        Ok((PlanKind::Condition(c), vec![]))
    }
}
