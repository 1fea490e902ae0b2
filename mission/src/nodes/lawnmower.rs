//! `lawnmower`: a survey pattern, expanded at load into tracks.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{common_behaviour, Args, Expander};
use crate::fields::{self as f, Desc, Field};
use crate::plan::{Behaviour, BehaviourKind, PlanKind, PlanNode};
use crate::spec::{behaviour_spec, Position};
use crate::units::{Angle, Distance, Metres, Num, Number, Radians};
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::Location;
use std::f64::consts::PI;

behaviour_spec!(
    /// A survey pattern, expanded at load into tracks: `legs` parallel legs of `length`, the
    /// first at `leg_heading`, each next one flown the opposite way `spacing` further to `side`,
    /// joined by short crossing tracks.
    LawnmowerSpec {
        /// First point of the first leg.
        start: Position,
        /// Number of parallel legs, ≥ 1.
        legs: Num,
        /// Length of each leg.
        length: Distance,
        /// Distance between neighbouring legs.
        spacing: Distance,
        /// Heading of the first leg, from north, clockwise.
        leg_heading: Angle,
        /// Side towards which the pattern grows, seen along the first leg (default starboard).
        #[serde(default)] side: Option<Side>,
        /// Target depth d_des, positive down.
        #[serde(default)] depth: Option<Distance>,
    }
);

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// To the left of the first leg.
    Port,
    /// To the right of the first leg.
    Starboard,
}

pub const LEGS: Field<Number> = Field::count("legs", 1.0, 1000.0);
pub const LENGTH: Field<Metres> = Field::new("length", 1.0, 1.0e6);
pub const SPACING: Field<Metres> = Field::new("spacing", 0.1, 1.0e5);
pub const LEG_HEADING: Field<Radians> = Field::new("leg_heading", -2.0 * PI, 2.0 * PI);

impl Declared for LawnmowerSpec {
    const COMMON: &'static [Desc] = f::behaviour::ALL;
    const FIELDS: &'static [Desc] = &[
        LEGS.desc(),
        LENGTH.desc(),
        SPACING.desc(),
        LEG_HEADING.desc(),
    ];
}

impl NodeKind for LawnmowerSpec {
    /// `legs` tracks joined by crossing tracks, as a memory sequence.
    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let start = x.pos(&self.start, args)?;
        let legs = x.count(&LEGS, "lawnmower.", &self.legs, args)?;
        let length = x.get(&LENGTH, "lawnmower.", &self.length, args)?;
        let spacing = x.get(&SPACING, "lawnmower.", &self.spacing, args)?;
        let heading = x.get(&LEG_HEADING, "lawnmower.", &self.leg_heading, args)?;
        let side = if self.side == Some(Side::Port) {
            -1.0
        } else {
            1.0
        };
        let template = common_behaviour!(
            x,
            self,
            args,
            BehaviourKind::Surface { await_fix_s: 0.0 },
            self.depth.clone()
        )?;
        // Leg i runs along ±`heading`, offset i·spacing to the chosen side.
        let (along, across) = (
            [heading.cos(), heading.sin()],
            [-(heading.sin()) * side, heading.cos() * side],
        );
        let point = |i: u32, end: bool| {
            let off = i as f64 * spacing;
            let a = if (i & 1 == 0) == end { length } else { 0.0 };
            [
                start[0] + along[0] * a + across[0] * off,
                start[1] + along[1] * a + across[1] * off,
            ]
        };
        let mut children = Vec::new();
        for i in 0..legs {
            if i > 0 {
                let b = Behaviour {
                    kind: BehaviourKind::Track {
                        from: Some(point(i - 1, true)),
                        to: point(i, false),
                    },
                    ..template.clone()
                };
                children.push(PlanNode {
                    path: format!("{path}/turn {i}"),
                    key: "track",
                    kind: PlanKind::Behaviour(b),
                    children: vec![],
                    at,
                });
            }
            let b = Behaviour {
                kind: BehaviourKind::Track {
                    from: Some(point(i, false)),
                    to: point(i, true),
                },
                ..template.clone()
            };
            children.push(PlanNode {
                path: format!("{path}/leg {}", i + 1),
                key: "track",
                kind: PlanKind::Behaviour(b),
                children: vec![],
                at,
            });
            x.bump(at)?;
        }
        // A memory sequence: interrupted by a guard, the survey resumes at the current leg.
        Ok((PlanKind::MemorySequence, children))
    }
}
