//! `waypoint`: go to a point, a track with S = D.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::{self as f, Desc};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::spec::Position;
use crate::units::Distance;
use serde_saphyr::Location;

behaviour_spec!(
    /// Go to a point: a track with S = D.
    WaypointSpec {
        /// The point to reach (S = D).
        at: Position,
        /// Target depth d_des, positive down.
        #[serde(default)] depth: Option<Distance>,
    }
);

impl Declared for WaypointSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for WaypointSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let p = x.pos(&self.at, args)?;
        let kind = BehaviourKind::Track {
            from: Some(p),
            to: p,
        };
        let b = common_behaviour!(x, self, args, kind, self.depth.clone())?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
