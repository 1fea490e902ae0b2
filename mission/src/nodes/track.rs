//! `track`: follow the track S→D.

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
    /// Follow the track S→D at a depth (Sec. 4, (8)–(12)). Completes per (1)–(3).
    TrackSpec {
        /// Track start S (default: the previous behaviour's destination if it got there, else
        /// the position at start: after a timeout or a skip, where the vehicle is).
        #[serde(default)] from: Option<Position>,
        /// Track destination D.
        to: Position,
        /// Target depth d_des, positive down.
        #[serde(default)] depth: Option<Distance>,
    }
);

impl Declared for TrackSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for TrackSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let to = x.pos(&self.to, args)?;
        let from = self.from.as_ref().map(|p| x.pos(p, args)).transpose()?;
        let kind = BehaviourKind::Track { from, to };
        let b = common_behaviour!(x, self, args, kind, self.depth.clone())?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
