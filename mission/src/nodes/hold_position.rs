//! `hold_position`: hold the position where the behaviour starts.

use super::hover::DURATION;
use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::{self as f, Desc};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::units::{Distance, Duration};
use serde_saphyr::Location;

behaviour_spec!(
    /// Hold the position where the behaviour starts, at a depth, for a duration. The speed
    /// demand falls with the distance within the acceptance radius, as for `hover`.
    HoldPositionSpec {
        /// Target depth d_des, positive down.
        #[serde(default)] depth: Option<Distance>,
        /// How long to hold.
        duration: Duration,
    }
);

impl Declared for HoldPositionSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[DURATION.desc()];
}

impl NodeKind for HoldPositionSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let duration_s = x.get(&DURATION, "hold_position.", &self.duration, args)?;
        let kind = BehaviourKind::Hover {
            at: None,
            duration_s,
        };
        let b = common_behaviour!(x, self, args, kind, self.depth.clone())?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
