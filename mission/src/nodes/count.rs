//! `retry` and `repeat`: a decorator that runs its child a number of times. They share one
//! YAML form.

use super::{Declared, SharedKind};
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
pub struct CountSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Number of attempts (retry) or of successful runs (repeat), ≥ 1.
    pub times: Num,
    /// The decorated node.
    pub child: Box<Node>,
}

pub const TIMES: Field<Number> = Field::count("times", 1.0, 1.0e6);

impl Declared for CountSpec {
    const FIELDS: &'static [Desc] = &[TIMES.desc()];
}

/// What the count counts.
#[derive(Debug, Clone, Copy)]
pub enum Counted {
    /// Attempts: a failure with attempts left starts the child again.
    Attempts,
    /// Successful runs: a success with runs left starts the child again.
    Successes,
}

impl SharedKind for CountSpec {
    type Form = Counted;

    fn expand(
        &self,
        form: Counted,
        kind: &'static str,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let times = x.count(&TIMES, &format!("{kind}."), &self.times, args)?;
        let child = x.node_at(&self.child, args, path, 0)?;
        let plan = match form {
            Counted::Attempts => PlanKind::Retry { times },
            Counted::Successes => PlanKind::Repeat { times },
        };
        Ok((plan, vec![child]))
    }
}
