//! `surface`: go to the surface.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::Field;
use crate::fields::{self as f, Desc};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::units::{Duration, Metres, Seconds, Q};
use serde_saphyr::Location;

behaviour_spec!(
    /// Go to the surface and stay there for a GPS fix: completes when the depth (0 m) is
    /// achieved (2) and then a fix newer than the start of the behaviour, at most 5 s old,
    /// lands within 5 m of the estimate (as `wait_gps_fix` with its defaults), or when
    /// `await_fix` has passed at the surface without one (still a success: the vehicle is up;
    /// follow with `wait_gps_fix` to fail without a fix). While it waits it holds the spot at
    /// zero speed. A mission that ends here thus ends with the estimate reset onto the fix.
    SurfaceSpec {
        /// Longest stay at the surface for a fix, from when the depth is achieved; `0 s`
        /// completes on the depth alone.
        #[serde(default)] await_fix: Option<Duration>,
    }
);

/// How long to stay at the surface for a fix; 0 completes on the depth alone.
pub const AWAIT_FIX: Field<Seconds> = Field::new("await_fix", 0.0, 1.0e6).or(300.0);

impl Declared for SurfaceSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[AWAIT_FIX.desc()];
}

impl NodeKind for SurfaceSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let await_fix_s = x.value(&AWAIT_FIX, "surface.", &self.await_fix, args)?;
        let b = common_behaviour!(
            x,
            self,
            args,
            BehaviourKind::Surface { await_fix_s },
            Some(Q::<Metres>::si(0.0))
        )?;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
