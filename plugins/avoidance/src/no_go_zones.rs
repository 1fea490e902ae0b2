//! No-go-zone reactive strategy (paper Sec. 4.2): signals `Failure` when the active track
//! would enter a no-go zone inflated by a safety margin within the look-ahead, so that the
//! deliberative strategies are asked for a path around it.
//!
//! The track checked on each tick is the straight segment from the vehicle's horizontal
//! position p̂ = [n̂, ê] towards the goal destination D, cut to the look-ahead L:
//!
//! ```text
//! q = p̂ + min(L, |D − p̂|) · (D − p̂)/|D − p̂|           ({n}, m)
//! Failure  ⇔  min over zones of dist(segment p̂–q, zone) < m_r
//! ```
//!
//! with dist the exact segment–polygon distance (0 when the segment crosses or lies in the
//! zone, see `seahelm_gnc::zones`): "inflated by m_r" is the Minkowski sum with a disk of
//! radius m_r. It is p̂ → D rather than S → D because that is what the vehicle flies from where
//! it is: a line-of-sight law (8) converges onto S → D ahead of p̂, inside the triangle p̂, D
//! and the track, and the planner's detour starts at p̂ too.
//!
//! It cannot make a horizontal goal safe by itself, so the goal passes through unchanged with
//! every status (never less safe than the input). Hysteresis against the deliberative
//! strategy's detour: the planner keeps its legs at its own margin m_p, which the
//! configuration makes larger than m_r (docs/MISSIONS.md); a detour leg that skims m_p leaves
//! m_p − m_r for tracking error before this strategy fails again.

use crate::zones::{self, Zone, NO_GO_ZONES};
use seahelm_plugin_api::*;

pub struct NoGoZones {
    zones: Vec<Zone>,
    look_ahead_m: f64,
    margin_m: f64,
}

impl Plugin for NoGoZones {
    const ID: &'static str = "seahelm.avoidance.no_go_zones";
    const ROLE: PluginRole = PluginRole::AvoidanceReactive;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str = "No-go zones: Failure when the track from the vehicle towards D enters a zone inflated by margin_m within look_ahead_m";
    const PARAMS: &'static [ParamSpec] = &[
        NO_GO_ZONES,
        ParamSpec::number(
            "look_ahead_m",
            "m",
            300.0,
            1.0,
            100_000.0,
            "look-ahead L: length of the track ahead of the vehicle that is checked",
        ),
        ParamSpec::number(
            "margin_m",
            "m",
            20.0,
            0.0,
            10_000.0,
            "safety margin m_r: the zones are inflated by it (keep it below the planner's margin)",
        ),
    ];

    fn new(p: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(NoGoZones {
            zones: zones::parse(p)?,
            look_ahead_m: p.f64("look_ahead_m")?,
            margin_m: p.f64("margin_m")?,
        })
    }
}

impl NoGoZones {
    /// Clearance of the checked track segment p̂–q to the nearest zone, m (∞ without zones).
    pub fn track_clearance(&self, input: &AvoidanceInput) -> f64 {
        let p = input.nav.ne_m();
        let d = input.goal.destination_ne_m;
        let len = zones::dist_ne(p, d);
        let q = if len > self.look_ahead_m {
            let s = self.look_ahead_m / len;
            [p[0] + s * (d[0] - p[0]), p[1] + s * (d[1] - p[1])]
        } else {
            d
        };
        zones::clearance(p, q, &self.zones)
    }
}

impl Avoidance for NoGoZones {
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> Result<(), PluginError> {
        zones::check_finite(input)?;
        out.goal = input.goal;
        out.constraints = input.constraints;
        out.status = if self.track_clearance(input) < self.margin_m {
            AvoidanceStatus::Failure
        } else {
            AvoidanceStatus::Clear
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const SQUARE: &str = r#"{"no_go_zones": [{"name": "box", "polygon": [[400, -50], [400, 50], [500, 50], [500, -50]]}], "look_ahead_m": 300, "margin_m": 20}"#;

    fn plugin(json: &str) -> NoGoZones {
        let p = Params::parse(json, NoGoZones::PARAMS).unwrap();
        NoGoZones::new(
            &p,
            &Context {
                log: Logger::new(HostServices::SILENT, "t"),
            },
        )
        .unwrap()
    }

    fn input(p: [f64; 2], d: [f64; 2]) -> AvoidanceInput {
        let mut nav = NavState::AT_ORIGIN;
        nav.position_ned_m = [p[0], p[1], 10.0];
        let mut goal = Goal::IDLE;
        goal.start_ne_m = [0.0, 0.0];
        goal.destination_ne_m = d;
        AvoidanceInput {
            nav,
            goal,
            constraints: Constraints::DEFAULT,
        }
    }

    fn status(a: &mut NoGoZones, i: &AvoidanceInput) -> AvoidanceStatus {
        let mut out = AvoidanceOutput {
            goal: Goal::IDLE,
            constraints: Constraints::DEFAULT,
            status: AvoidanceStatus::Clear,
        };
        a.react(i, &mut out).unwrap();
        assert_eq!((out.goal, out.constraints), (i.goal, i.constraints));
        out.status
    }

    #[test]
    fn fails_only_once_the_zone_is_within_the_look_ahead() {
        // Track north along east = 0 through a box spanning north 400–500 m, margin 20 m:
        // the inflated box begins at north 380 m. With L = 300 m the check reaches it from
        // north 80 m on.
        let mut a = plugin(SQUARE);
        let d = [1000.0, 0.0];
        assert_eq!(
            status(&mut a, &input([0.0, 0.0], d)),
            AvoidanceStatus::Clear
        );
        assert_eq!(
            status(&mut a, &input([79.0, 0.0], d)),
            AvoidanceStatus::Clear
        );
        assert_eq!(
            status(&mut a, &input([81.0, 0.0], d)),
            AvoidanceStatus::Failure
        );
        // 69 m east of the box's east edge (east 50 m): clearance 69 m > 20 m.
        assert_eq!(
            status(&mut a, &input([0.0, 119.0], [1000.0, 119.0])),
            AvoidanceStatus::Clear
        );
        // 15 m off: inside the margin.
        assert_eq!(
            status(&mut a, &input([300.0, 65.0], [1000.0, 65.0])),
            AvoidanceStatus::Failure
        );
        // Past the zone, heading away.
        assert_eq!(
            status(&mut a, &input([600.0, 0.0], d)),
            AvoidanceStatus::Clear
        );
        // Destination short of the inflated zone: clear however long the look-ahead.
        assert_eq!(
            status(&mut a, &input([200.0, 0.0], [370.0, 0.0])),
            AvoidanceStatus::Clear
        );
        assert_eq!(
            status(&mut a, &input([200.0, 0.0], [390.0, 0.0])),
            AvoidanceStatus::Failure
        );
    }

    #[test]
    fn without_zones_it_is_always_clear() {
        let mut a = plugin("{}");
        assert_eq!(
            status(&mut a, &input([0.0, 0.0], [1.0e5, 0.0])),
            AvoidanceStatus::Clear
        );
    }

    #[test]
    fn bad_zones_are_rejected_with_the_parameter_named() {
        for bad in [
            r#"{"no_go_zones": [{"polygon": [[0, 0], [1, 1]]}]}"#,
            r#"{"no_go_zones": [{"polygon": [[0, 0], [10, 10], [10, 0], [0, 10]]}]}"#,
            r#"{"no_go_zones": [{"polygon": [[0, 0], [10, "x"], [10, 0]]}]}"#,
            r#"{"no_go_zones": [{"polygon": [[0, 0], [10, 0], [0, 10]], "depth": 3}]}"#,
            r#"{"no_go_zones": {"polygon": []}}"#,
        ] {
            let p = Params::parse(bad, NoGoZones::PARAMS).unwrap();
            let e = NoGoZones::new(
                &p,
                &Context {
                    log: Logger::new(HostServices::SILENT, "t"),
                },
            )
            .err()
            .expect(bad);
            assert!(e.message.contains("no_go_zones"), "{}", e.message);
        }
    }

    #[test]
    fn non_finite_input_is_refused() {
        let mut a = plugin(SQUARE);
        let mut i = input([0.0, 0.0], [1000.0, 0.0]);
        i.nav.position_ned_m[1] = f64::NAN;
        let mut out = AvoidanceOutput {
            goal: Goal::IDLE,
            constraints: Constraints::DEFAULT,
            status: AvoidanceStatus::Clear,
        };
        assert!(a.react(&i, &mut out).is_err());
    }

    proptest! {
        /// Failure exactly when some sampled point of the checked segment is within the
        /// margin of the box (sampled independently of the segment–polygon routine, up to the
        /// sampling step).
        #[test]
        fn failure_matches_sampled_distance(
            n in -200.0f64..800.0, e in -200.0f64..200.0,
            dn in -200.0f64..1200.0, de in -200.0f64..200.0,
        ) {
            let mut a = plugin(SQUARE);
            let i = input([n, e], [dn, de]);
            let s = status(&mut a, &i);
            let (p, d) = ([n, e], [dn, de]);
            let len = zones::dist_ne(p, d);
            let reach = len.min(300.0);
            let mut nearest = f64::INFINITY;
            for k in 0..=400 {
                let t = if len > 0.0 { reach * k as f64 / 400.0 / len } else { 0.0 };
                let q = [p[0] + t * (d[0] - p[0]), p[1] + t * (d[1] - p[1])];
                let dn = (400.0 - q[0]).max(q[0] - 500.0).max(0.0);
                let de = (-50.0 - q[1]).max(q[1] - 50.0).max(0.0);
                nearest = nearest.min(dn.hypot(de));
            }
            let step = reach / 400.0;
            if nearest < 20.0 - step {
                prop_assert_eq!(s, AvoidanceStatus::Failure);
            }
            if nearest > 20.0 + step {
                prop_assert_eq!(s, AvoidanceStatus::Clear);
            }
        }
    }
}
