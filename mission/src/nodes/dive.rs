//! `dive`: dive or climb on the spot to a depth.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::{self as f, Desc};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::units::Distance;
use serde_saphyr::Location;

behaviour_spec!(
    /// Dive (or climb) on the spot to a depth; completes when the depth is achieved (2).
    DiveSpec {
        /// Target depth d_des, positive down.
        depth: Distance,
    }
);

impl Declared for DiveSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for DiveSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let b = common_behaviour!(x, self, args, BehaviourKind::Dive, Some(self.depth.clone()))?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
