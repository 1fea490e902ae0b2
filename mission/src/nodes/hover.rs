//! `hover`: hover at a point and depth for a duration.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::Field;
use crate::fields::{self as f, Desc};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::spec::Position;
use crate::units::{Distance, Duration, Seconds};
use serde_saphyr::Location;

behaviour_spec!(
    /// Hover at a point and depth for a duration (strafe-capable vehicles). Within the
    /// acceptance radius of the point the speed demand falls with the distance, s·r/R_tol,
    /// so the vehicle settles on the point instead of cycling through it at cruise speed.
    HoverSpec {
        /// Where to hover (default: the position where the behaviour starts).
        #[serde(default)] at: Option<Position>,
        /// Target depth d_des, positive down.
        #[serde(default)] depth: Option<Distance>,
        /// How long to hover.
        duration: Duration,
    }
);

/// How long to hover (or to hold the position, `hold_position`).
pub const DURATION: Field<Seconds> = Field::new("duration", 0.0, 1.0e7);

impl Declared for HoverSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[DURATION.desc()];
}

impl NodeKind for HoverSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let at = self.at.as_ref().map(|p| x.pos(p, args)).transpose()?;
        let duration_s = x.get(&DURATION, "hover.", &self.duration, args)?;
        let kind = BehaviourKind::Hover { at, duration_s };
        let b = common_behaviour!(x, self, args, kind, self.depth.clone())?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
