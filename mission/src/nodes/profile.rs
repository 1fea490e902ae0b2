//! `profile`: a track flown alternating between two depths (Sec. 5.2).

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::{self as f, Desc};
use crate::fields::{Field, DEG};
use crate::plan::{BehaviourKind, PlanKind, PlanNode};
use crate::spec::behaviour_spec;
use crate::spec::Position;
use crate::units::{Angle, Distance, Duration, Metres, Radians, Seconds};
use serde_saphyr::Location;

behaviour_spec!(
    /// Sec. 5.2: along a track, alternate the depth demand between `upper` and `lower`; once
    /// a depth is achieved (2) hold it for `hold`, then switch. While ascending the pitch limits
    /// are both +`pitch`, while descending both −`pitch`. Completes when the track does (3).
    ProfileSpec {
        /// Track start S (default: the previous behaviour's destination if it got there, else
        /// the position at start: after a timeout or a skip, where the vehicle is).
        #[serde(default)] from: Option<Position>,
        /// Track destination D.
        to: Position,
        /// Shallower depth of the profile, positive down.
        upper: Distance,
        /// Deeper depth of the profile, positive down.
        lower: Distance,
        /// How long each depth is held once achieved (2).
        hold: Duration,
        /// Magnitude of the constant pitch during ascents and descents.
        pitch: Angle,
    }
);

pub const UPPER: Field<Metres> = Field::new("upper", 0.0, 11_000.0);
pub const LOWER: Field<Metres> = Field::new("lower", 0.0, 11_000.0);
pub const HOLD: Field<Seconds> = Field::new("hold", 0.0, 1.0e6);
pub const PITCH: Field<Radians> = Field::new("pitch", 0.01 * DEG, 60.0 * DEG);

impl Declared for ProfileSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[UPPER.desc(), LOWER.desc(), HOLD.desc(), PITCH.desc()];
}

impl NodeKind for ProfileSpec {
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        _path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let to = x.pos(&self.to, args)?;
        let from = self.from.as_ref().map(|q| x.pos(q, args)).transpose()?;
        let upper_m = x.get(&UPPER, "profile.", &self.upper, args)?;
        let lower_m = x.get(&LOWER, "profile.", &self.lower, args)?;
        if upper_m >= lower_m {
            return Err(x.err(
                self.lower.at,
                format!(
                    "profile.lower ({lower_m} m) must be deeper than profile.upper ({upper_m} m)"
                ),
            ));
        }
        let hold_s = x.get(&HOLD, "profile.", &self.hold, args)?;
        let pitch_rad = x.get(&PITCH, "profile.", &self.pitch, args)?;
        let kind = BehaviourKind::Profile {
            from,
            to,
            upper_m,
            lower_m,
            hold_s,
            pitch_rad,
        };
        let mut b = common_behaviour!(x, self, args, kind, Some(self.upper.clone()))?;
        // The deepest demand a profile flies is its `lower`.
        b.depth_at = self.lower.at;
        Ok((PlanKind::Behaviour(b), vec![]))
    }
}
