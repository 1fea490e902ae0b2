//! `parallel`: a control node that ticks every child not yet completed, every tick.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::{PlanKind, PlanNode};
use crate::spec::Node;
use crate::units::{Num, Number};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParallelSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// SUCCESS once this many children succeeded (default: all; at most the number of
    /// children).
    #[serde(default)]
    pub success_threshold: Option<Num>,
    /// FAILURE once this many children failed (at most the number of children).
    #[serde(default)]
    pub failure_threshold: Option<Num>,
    /// The child nodes, in order.
    pub children: Vec<Node>,
}

/// Bounded above by the number of children, checked where that is known.
pub const SUCCESS_THRESHOLD: Field<Number> =
    Field::count("success_threshold", 1.0, f64::INFINITY).optional();
/// Bounded above by the number of children, checked where that is known.
pub const FAILURE_THRESHOLD: Field<Number> =
    Field::count("failure_threshold", 1.0, f64::INFINITY).or(1.0);

impl Declared for ParallelSpec {
    const FIELDS: &'static [Desc] = &[SUCCESS_THRESHOLD.desc(), FAILURE_THRESHOLD.desc()];
}

impl NodeKind for ParallelSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let children = x.children(&self.children, args, path, at)?;
        let n = children.len() as f64;
        let success_threshold = match &self.success_threshold {
            Some(q) => x.count(&SUCCESS_THRESHOLD.up_to(n), "parallel.", q, args)?,
            None => children.len() as u32,
        };
        let failure = FAILURE_THRESHOLD.up_to(n);
        let failure_threshold = match &self.failure_threshold {
            Some(q) => x.count(&failure, "parallel.", q, args)?,
            None => failure.default_value().unwrap_or(1.0) as u32,
        };
        let kind = PlanKind::Parallel {
            success_threshold,
            failure_threshold,
        };
        Ok((kind, children))
    }
}
