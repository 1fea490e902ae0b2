//! `depth` and `altitude`: a condition that a navigation distance lies in a range. They
//! share one YAML form.

use super::{Declared, SharedKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander};
use crate::fields::{Desc, Field};
use crate::plan::{Condition, PlanKind, PlanNode};
use crate::units::{Distance, Metres};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;

/// SUCCESS when min ≤ value ≤ max (either bound optional).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Lower bound (default: none).
    #[serde(default)]
    pub min: Option<Distance>,
    /// Upper bound (default: none).
    #[serde(default)]
    pub max: Option<Distance>,
}

pub const MIN: Field<Metres> = Field::new("min", 0.0, 11_000.0).or(0.0);
pub const MAX: Field<Metres> = Field::new("max", 0.0, 11_000.0).optional();

impl Declared for RangeSpec {
    const FIELDS: &'static [Desc] = &[MIN.desc(), MAX.desc()];
}

/// The distance the range is on.
#[derive(Debug, Clone, Copy)]
pub enum Ranged {
    /// The navigation depth, positive down.
    Depth,
    /// The altitude above the seabed, positive up.
    Altitude,
}

impl SharedKind for RangeSpec {
    type Form = Ranged;

    fn expand(
        &self,
        form: Ranged,
        kind: &'static str,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let context = format!("{kind}.");
        let min_m = x.value(&MIN, &context, &self.min, args)?;
        let max_m = x
            .opt(&MAX, &context, &self.max, args)?
            .unwrap_or(f64::INFINITY);
        if self.min.is_none() && self.max.is_none() {
            return Err(x.err(at, format!("{kind} needs `min`, `max` or both")));
        }
        if min_m > max_m {
            return Err(x.err(at, format!("{kind}: min {min_m} m is above max {max_m} m")));
        }
        let c = match form {
            Ranged::Depth => Condition::Depth { min_m, max_m },
            Ranged::Altitude => Condition::Altitude { min_m, max_m },
        };
        Ok((PlanKind::Condition(c), vec![]))
    }
}
