//! `wait_gps_fix`: wait at the surface for the navigation to converge on GPS fixes.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::Field;
use crate::fields::{self as f, Desc};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::units::{Distance, Duration, Metres, Seconds, Q};
use serde_saphyr::Location;

behaviour_spec!(
    /// Wait at the surface for GPS fixes newer than the start of the behaviour, until the
    /// navigation has converged onto them. Completes on a fix at most `max_age` old whose
    /// innovation (fix − estimate before fusing it, (5)) is at most `converged_within`; on
    /// the first fresh fix when the navigation does not fuse fixes (an INS solution).
    WaitGpsFixSpec {
        /// A fix counts when it is at most this old.
        #[serde(default)] max_age: Option<Duration>,
        /// The estimate has converged when a fix lands this close to it, horizontal.
        #[serde(default)] converged_within: Option<Distance>,
    }
);

/// The defaults are those a `surface` waits for a fix with.
pub const MAX_AGE: Field<Seconds> =
    Field::new("max_age", 0.0, 1.0e6).or(crate::plan::SURFACE_FIX_MAX_AGE_S);
pub const CONVERGED_WITHIN: Field<Metres> =
    Field::new("converged_within", 0.1, 1.0e5).or(crate::plan::SURFACE_FIX_CONVERGED_WITHIN_M);

impl Declared for WaitGpsFixSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[MAX_AGE.desc(), CONVERGED_WITHIN.desc()];
}

impl NodeKind for WaitGpsFixSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let max_age_s = x.value(&MAX_AGE, "wait_gps_fix.", &self.max_age, args)?;
        let converged_within_m = x.value(
            &CONVERGED_WITHIN,
            "wait_gps_fix.",
            &self.converged_within,
            args,
        )?;
        let kind = BehaviourKind::WaitGpsFix {
            max_age_s,
            converged_within_m,
        };
        let b = common_behaviour!(x, self, args, kind, Some(Q::<Metres>::si(0.0)))?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
