//! Expansion of a [`MissionFile`] into a [`Plan`]: inlines subtrees (detecting cycles),
//! substitutes parameters, expands lawnmowers, merges defaults, converts positions to {n} and
//! checks every value's range. Each error points at the value it is about.

use super::error::MissionError;
use super::geo::Tangent;
use super::plan::*;
use super::spec::{self, ArgValue, MissionFile, ModesSpec, Node, NodeSpec, Position, PositionKind};
use super::units::{Kind, Metres, Number, QValue, Q};
use seahelm_plugin_api::Constraints;
use serde_saphyr::{Location, Spanned};
use std::collections::BTreeMap;
use std::path::Path;

/// Deepest subtree nesting accepted (a cycle is reported before this is reached).
const MAX_SUBTREE_DEPTH: usize = 32;
/// Largest expanded tree, in nodes: keeps a small file from expanding into millions of nodes.
const MAX_NODES: usize = 100_000;

type Args = BTreeMap<String, ArgValue>;

/// Builds a [`Behaviour`] from the common fields of any behaviour spec, over the defaults.
macro_rules! behaviour {
    ($x:expr, $s:expr, $args:expr, $kind:expr, $depth:expr) => {{
        let x: &mut Expander = $x;
        let s = $s;
        let a = $args;
        let d = x.defaults.clone();
        let depth: Option<Q<Metres>> = $depth;
        (|| -> Result<Behaviour, MissionError> {
            let c = d.constraints;
            let modes = match &s.modes {
                Some(m) => x.modes(m, d.modes)?,
                None => d.modes,
            };
            let pitch_min = x
                .opt(
                    &s.pitch_min,
                    a,
                    -90f64.to_radians(),
                    90f64.to_radians(),
                    "pitch_min (deg)",
                )?
                .unwrap_or(c.pitch_min_rad);
            let pitch_max = x
                .opt(
                    &s.pitch_max,
                    a,
                    -90f64.to_radians(),
                    90f64.to_radians(),
                    "pitch_max (deg)",
                )?
                .unwrap_or(c.pitch_max_rad);
            if pitch_min > pitch_max {
                return Err(x.err(
                    s.pitch_min
                        .as_ref()
                        .map(|q| q.at)
                        .unwrap_or(Location::UNKNOWN),
                    "pitch_min is above pitch_max",
                ));
            }
            Ok(Behaviour {
                kind: $kind,
                depth_m: match &depth {
                    Some(q) => x.ranged(q, a, 0.0, 11_000.0, "depth (m)")?,
                    None => d.depth_m,
                },
                speed_mps: x
                    .opt(&s.speed, a, 0.0, 10.0, "speed (m/s)")?
                    .unwrap_or(d.speed_mps),
                heading_rad: x.opt(
                    &s.heading,
                    a,
                    -2.0 * std::f64::consts::PI,
                    2.0 * std::f64::consts::PI,
                    "heading (deg)",
                )?,
                roll_rad: x
                    .opt(&s.roll, a, -0.8, 0.8, "roll (rad)")?
                    .unwrap_or(d.roll_rad),
                constraints: Constraints {
                    timeout_s: x
                        .opt(&s.timeout, a, 0.001, 1.0e8, "timeout (s)")?
                        .unwrap_or(f64::INFINITY),
                    depth_tolerance_m: x
                        .opt(&s.depth_tolerance, a, 0.01, 1000.0, "depth_tolerance (m)")?
                        .unwrap_or(c.depth_tolerance_m),
                    acceptance_radius_m: x
                        .opt(
                            &s.acceptance_radius,
                            a,
                            0.1,
                            10_000.0,
                            "acceptance_radius (m)",
                        )?
                        .unwrap_or(c.acceptance_radius_m),
                    pitch_min_rad: pitch_min,
                    pitch_max_rad: pitch_max,
                    heave_min_mps: x
                        .opt(&s.heave_min, a, -5.0, 0.0, "heave_min (m/s)")?
                        .unwrap_or(c.heave_min_mps),
                    heave_max_mps: x
                        .opt(&s.heave_max, a, 0.0, 5.0, "heave_max (m/s)")?
                        .unwrap_or(c.heave_max_mps),
                    min_altitude_m: x
                        .opt(&s.min_altitude, a, 0.0, 1000.0, "min_altitude (m)")?
                        .unwrap_or(c.min_altitude_m),
                },
                on_timeout: s.on_timeout,
                modes,
            })
        })()
    }};
}

pub(crate) struct Expander<'a> {
    file: &'a Path,
    m: &'a MissionFile,
    geo: Tangent,
    modes: Vec<String>,
    stack: Vec<String>,
    nodes: usize,
    defaults: Behaviour,
}

/// Full plugin id of a mode name: ids containing a `.` are kept, short names get the standard
/// prefix `seahelm.guidance.`.
pub fn mode_id(name: &str) -> String {
    if name.contains('.') {
        name.to_string()
    } else {
        format!("seahelm.guidance.{name}")
    }
}

pub(crate) fn expand(file: &Path, m: &MissionFile) -> Result<Plan, MissionError> {
    let none = Args::new();
    let mut x = Expander {
        file,
        m,
        geo: Tangent::new(0.0, 0.0),
        modes: Vec::new(),
        stack: Vec::new(),
        nodes: 0,
        defaults: Behaviour {
            kind: BehaviourKind::Surface,
            depth_m: 0.0,
            speed_mps: 1.0,
            heading_rad: None,
            roll_rad: 0.0,
            constraints: Constraints::DEFAULT,
            on_timeout: OnTimeout::Success,
            modes: ModeIds {
                frontal: 0,
                vertical: 0,
                horizontal: 0,
            },
        },
    };
    let lat = x.ranged(&m.origin.lat, &none, -90.0, 90.0, "origin.lat (deg)")?;
    let lon = x.ranged(&m.origin.lon, &none, -180.0, 180.0, "origin.lon (deg)")?;
    x.geo = Tangent::new(lat, lon);
    x.defaults = x.read_defaults()?;
    let tree = x.node(&m.tree, &none, "tree", &none)?;
    let abort = match &m.abort {
        Some(n) => x.node(n, &none, "abort", &none)?,
        None => PlanNode {
            path: "abort/surface".into(),
            kind: PlanKind::Behaviour(Behaviour {
                kind: BehaviourKind::Surface,
                depth_m: 0.0,
                // At the surface means within 1 m, whatever tolerance the mission flies with
                // (ALR4M130 uses 50 m for its profiles).
                constraints: Constraints {
                    pitch_min_rad: 0.0_f64.max(x.defaults.constraints.pitch_min_rad),
                    depth_tolerance_m: x.defaults.constraints.depth_tolerance_m.min(1.0),
                    ..x.defaults.constraints
                },
                ..x.defaults.clone()
            }),
            children: Vec::new(),
            at: Location::UNKNOWN,
        },
    };
    let mut health = Vec::new();
    for h in &m.health {
        health.push(x.health(&h.value, h.referenced)?);
    }
    let d = &m.defaults;
    let guidance = GuidanceSettings {
        look_ahead_m: match &d.look_ahead {
            Some(q) => x.ranged(q, &none, 0.1, 10_000.0, "defaults.look_ahead (m)")?,
            None => 50.0,
        },
        integral_cross_track: d.integral_cross_track.unwrap_or(false),
    };
    let mut no_go_zones = Vec::with_capacity(m.avoidance.no_go_zones.len());
    for (i, z) in m.avoidance.no_go_zones.iter().enumerate() {
        no_go_zones.push(x.zone(i, &z.value, z.referenced)?);
    }
    // A destination inside a zone can never be reached without entering it: no strategy
    // could help, so the mission is refused before launch.
    for n in [&tree, &abort] {
        x.zones_exclude(n, &no_go_zones)?;
    }
    Ok(Plan {
        tree,
        abort,
        health,
        recommendation_policy: m.avoidance.on_recommendation,
        no_go_zones,
        avoidance_strategies: m.avoidance.strategies.clone(),
        modes: x.modes,
        guidance,
        default_behaviour: x.defaults,
    })
}

impl Expander<'_> {
    fn err(&self, at: Location, msg: impl Into<String>) -> MissionError {
        MissionError::new(self.file, at, msg)
    }

    /// Resolves a quantity (substituting a `$param` from `args`).
    fn q<K: Kind>(&self, q: &Q<K>, args: &Args) -> Result<f64, MissionError> {
        match &q.value {
            QValue::Value(v) => Ok(*v),
            QValue::Param(name) => {
                let arg = args.get(name).ok_or_else(|| {
                    self.err(
                        q.at,
                        format!("parameter `${name}` is not given to this subtree"),
                    )
                })?;
                let r = Q::<K>::from_scalar(&arg.value, arg.at).map_err(|e| self.err(arg.at, e))?;
                r.get().ok_or_else(|| {
                    self.err(
                        arg.at,
                        format!("parameter `${name}` refers to another parameter"),
                    )
                })
            }
        }
    }

    fn ranged<K: Kind>(
        &self,
        q: &Q<K>,
        args: &Args,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<f64, MissionError> {
        let v = self.q(q, args)?;
        if v < lo || v > hi || !v.is_finite() {
            return Err(self.err(
                q.at,
                format!(
                    "{what} = {} is out of range [{}, {}]",
                    show::<K>(v),
                    show::<K>(lo),
                    show::<K>(hi)
                ),
            ));
        }
        Ok(v)
    }

    fn opt<K: Kind>(
        &self,
        q: &Option<Q<K>>,
        args: &Args,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<Option<f64>, MissionError> {
        q.as_ref()
            .map(|q| self.ranged(q, args, lo, hi, what))
            .transpose()
    }

    fn count(
        &self,
        q: &Q<Number>,
        args: &Args,
        lo: u32,
        hi: u32,
        what: &str,
    ) -> Result<u32, MissionError> {
        let v = self.ranged(q, args, lo as f64, hi as f64, what)?;
        if v.fract() != 0.0 {
            return Err(self.err(q.at, format!("{what} must be a whole number, not {v}")));
        }
        Ok(v as u32)
    }

    fn pos(&self, p: &Position, args: &Args) -> Result<[f64; 2], MissionError> {
        match &p.kind {
            PositionKind::Local { north, east } => Ok([
                self.ranged(north, args, -1.0e6, 1.0e6, "north (m)")?,
                self.ranged(east, args, -1.0e6, 1.0e6, "east (m)")?,
            ]),
            PositionKind::Geodetic { lat, lon } => {
                let la = self.ranged(lat, args, -90.0, 90.0, "lat (deg)")?;
                let lo = self.ranged(lon, args, -180.0, 180.0, "lon (deg)")?;
                let ne = self.geo.to_ne(la, lo);
                if ne[0].abs() > 1.0e6 || ne[1].abs() > 1.0e6 {
                    return Err(self.err(p.at, "position is more than 1000 km from the origin"));
                }
                Ok(ne)
            }
        }
    }

    fn mode(&mut self, s: &Spanned<String>) -> Result<u16, MissionError> {
        let id = mode_id(s.value.trim());
        if id.is_empty() || id.chars().any(|c| c.is_control() || c.is_whitespace()) {
            return Err(self.err(s.referenced, format!("`{}` is not a plugin id", s.value)));
        }
        if let Some(i) = self.modes.iter().position(|m| *m == id) {
            return Ok(i as u16);
        }
        if self.modes.len() >= u16::MAX as usize {
            return Err(self.err(s.referenced, "too many distinct guidance modes"));
        }
        self.modes.push(id);
        Ok((self.modes.len() - 1) as u16)
    }

    fn modes(&mut self, spec: &ModesSpec, base: ModeIds) -> Result<ModeIds, MissionError> {
        Ok(ModeIds {
            frontal: match &spec.frontal {
                Some(s) => self.mode(s)?,
                None => base.frontal,
            },
            vertical: match &spec.vertical {
                Some(s) => self.mode(s)?,
                None => base.vertical,
            },
            horizontal: match &spec.horizontal {
                Some(s) => self.mode(s)?,
                None => base.horizontal,
            },
        })
    }

    fn read_defaults(&mut self) -> Result<Behaviour, MissionError> {
        let d = &self.m.defaults;
        let a = Args::new();
        let modes_at = d.modes.referenced;
        let mut need = |s: &Option<Spanned<String>>, plane: &str| -> Result<u16, MissionError> {
            match s {
                Some(s) => self.mode(s),
                None => Err(MissionError::new(
                    self.file,
                    modes_at,
                    format!("defaults.modes.{plane} is required (a guidance mode id)"),
                )),
            }
        };
        let modes = ModeIds {
            frontal: need(&d.modes.value.frontal, "frontal")?,
            vertical: need(&d.modes.value.vertical, "vertical")?,
            horizontal: need(&d.modes.value.horizontal, "horizontal")?,
        };
        let pitch_min = self.ranged(
            &d.pitch_min,
            &a,
            -90f64.to_radians(),
            0.0,
            "defaults.pitch_min (deg)",
        )?;
        let pitch_max = self.ranged(
            &d.pitch_max,
            &a,
            0.0,
            90f64.to_radians(),
            "defaults.pitch_max (deg)",
        )?;
        Ok(Behaviour {
            kind: BehaviourKind::Surface,
            depth_m: self
                .opt(&d.depth, &a, 0.0, 11_000.0, "defaults.depth (m)")?
                .unwrap_or(0.0),
            speed_mps: self.ranged(&d.speed, &a, 0.0, 10.0, "defaults.speed (m/s)")?,
            heading_rad: None,
            roll_rad: self
                .opt(&d.roll, &a, -0.8, 0.8, "defaults.roll (deg)")?
                .unwrap_or(0.0),
            constraints: Constraints {
                timeout_s: f64::INFINITY,
                depth_tolerance_m: self.ranged(
                    &d.depth_tolerance,
                    &a,
                    0.01,
                    1000.0,
                    "defaults.depth_tolerance (m)",
                )?,
                acceptance_radius_m: self.ranged(
                    &d.acceptance_radius,
                    &a,
                    0.1,
                    10_000.0,
                    "defaults.acceptance_radius (m)",
                )?,
                pitch_min_rad: pitch_min,
                pitch_max_rad: pitch_max,
                heave_min_mps: self
                    .opt(&d.heave_min, &a, -5.0, 0.0, "defaults.heave_min (m/s)")?
                    .unwrap_or(-0.5),
                heave_max_mps: self
                    .opt(&d.heave_max, &a, 0.0, 5.0, "defaults.heave_max (m/s)")?
                    .unwrap_or(0.5),
                min_altitude_m: self
                    .opt(
                        &d.min_altitude,
                        &a,
                        0.0,
                        1000.0,
                        "defaults.min_altitude (m)",
                    )?
                    .unwrap_or(0.0),
            },
            on_timeout: OnTimeout::Success,
            modes,
        })
    }

    fn label(name: &Option<String>, kind: &str, index: usize) -> String {
        match name {
            Some(n) if !n.trim().is_empty() => n.replace('/', "∕"),
            _ => format!("{index}:{kind}"),
        }
    }

    fn bump(&mut self, at: Location) -> Result<(), MissionError> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(self.err(
                at,
                format!("the expanded tree has more than {MAX_NODES} nodes"),
            ));
        }
        Ok(())
    }

    /// Expands one node. `parent_args` are the arguments of the subtree being expanded.
    fn node(
        &mut self,
        n: &Node,
        args: &Args,
        parent: &str,
        _outer: &Args,
    ) -> Result<PlanNode, MissionError> {
        self.node_at(n, args, parent, 0)
    }

    fn children(
        &mut self,
        cs: &[Node],
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<Vec<PlanNode>, MissionError> {
        if cs.is_empty() {
            return Err(self.err(at, "a control node needs at least one child"));
        }
        cs.iter()
            .enumerate()
            .map(|(i, c)| self.node_at(c, args, path, i))
            .collect()
    }

    fn node_at(
        &mut self,
        n: &Node,
        args: &Args,
        parent: &str,
        index: usize,
    ) -> Result<PlanNode, MissionError> {
        self.bump(n.at)?;
        let at = n.at;
        let mk = |path: String, kind: PlanKind, children: Vec<PlanNode>| PlanNode {
            path,
            kind,
            children,
            at,
        };
        let join = |name: &Option<String>, kind: &str| {
            format!("{parent}/{}", Self::label(name, kind, index))
        };
        Ok(match &n.spec {
            NodeSpec::Sequence(c)
            | NodeSpec::MemorySequence(c)
            | NodeSpec::Fallback(c)
            | NodeSpec::ReactiveSequence(c)
            | NodeSpec::ReactiveFallback(c) => {
                let (kind, k) = match &n.spec {
                    NodeSpec::Sequence(_) => (PlanKind::Sequence, "sequence"),
                    NodeSpec::MemorySequence(_) => (PlanKind::MemorySequence, "memory_sequence"),
                    NodeSpec::Fallback(_) => (PlanKind::Fallback, "fallback"),
                    NodeSpec::ReactiveSequence(_) => {
                        (PlanKind::ReactiveSequence, "reactive_sequence")
                    }
                    _ => (PlanKind::ReactiveFallback, "reactive_fallback"),
                };
                let path = join(&c.name, k);
                let ch = self.children(&c.children, args, &path, at)?;
                mk(path, kind, ch)
            }
            NodeSpec::Parallel(p) => {
                let path = join(&p.name, "parallel");
                let ch = self.children(&p.children, args, &path, at)?;
                let n_ch = ch.len() as u32;
                let s = match &p.success_threshold {
                    Some(q) => self.count(q, args, 1, n_ch, "parallel.success_threshold")?,
                    None => n_ch,
                };
                let f = match &p.failure_threshold {
                    Some(q) => self.count(q, args, 1, n_ch, "parallel.failure_threshold")?,
                    None => 1,
                };
                mk(
                    path,
                    PlanKind::Parallel {
                        success_threshold: s,
                        failure_threshold: f,
                    },
                    ch,
                )
            }
            NodeSpec::Timeout(t) => {
                let path = join(&t.name, "timeout");
                let after_s = self.ranged(&t.after, args, 0.001, 1.0e7, "timeout.after (s)")?;
                let c = self.node_at(&t.child, args, &path, 0)?;
                mk(path, PlanKind::Timeout { after_s }, vec![c])
            }
            NodeSpec::Retry(t) | NodeSpec::Repeat(t) => {
                let retry = matches!(n.spec, NodeSpec::Retry(_));
                let k = if retry { "retry" } else { "repeat" };
                let path = join(&t.name, k);
                let times = self.count(&t.times, args, 1, 1_000_000, &format!("{k}.times"))?;
                let c = self.node_at(&t.child, args, &path, 0)?;
                let kind = if retry {
                    PlanKind::Retry { times }
                } else {
                    PlanKind::Repeat { times }
                };
                mk(path, kind, vec![c])
            }
            NodeSpec::Invert(d) | NodeSpec::ForceSuccess(d) | NodeSpec::ForceFailure(d) => {
                let (kind, k) = match &n.spec {
                    NodeSpec::Invert(_) => (PlanKind::Invert, "invert"),
                    NodeSpec::ForceSuccess(_) => (PlanKind::ForceSuccess, "force_success"),
                    _ => (PlanKind::ForceFailure, "force_failure"),
                };
                let path = join(&d.name, k);
                let c = self.node_at(&d.child, args, &path, 0)?;
                mk(path, kind, vec![c])
            }
            NodeSpec::Depth(r) | NodeSpec::Altitude(r) => {
                let depth = matches!(n.spec, NodeSpec::Depth(_));
                let k = if depth { "depth" } else { "altitude" };
                let min_m = self
                    .opt(&r.min, args, 0.0, 11_000.0, &format!("{k}.min (m)"))?
                    .unwrap_or(0.0);
                let max_m = self
                    .opt(&r.max, args, 0.0, 11_000.0, &format!("{k}.max (m)"))?
                    .unwrap_or(f64::INFINITY);
                if r.min.is_none() && r.max.is_none() {
                    return Err(self.err(at, format!("{k} needs `min`, `max` or both")));
                }
                if min_m > max_m {
                    return Err(self.err(at, format!("{k}: min {min_m} m is above max {max_m} m")));
                }
                let c = if depth {
                    Condition::Depth { min_m, max_m }
                } else {
                    Condition::Altitude { min_m, max_m }
                };
                mk(join(&r.name, k), PlanKind::Condition(c), vec![])
            }
            NodeSpec::InsidePolygon(p) => {
                let points = self.polygon(&p.points, args, at)?;
                mk(
                    join(&p.name, "inside_polygon"),
                    PlanKind::Condition(Condition::InsidePolygon { points }),
                    vec![],
                )
            }
            NodeSpec::DistanceFrom(d) => {
                let point = self.pos(&d.point, args)?;
                let max_m = self.ranged(&d.max, args, 0.0, 1.0e7, "distance_from.max (m)")?;
                mk(
                    join(&d.name, "distance_from"),
                    PlanKind::Condition(Condition::DistanceFrom { point, max_m }),
                    vec![],
                )
            }
            NodeSpec::Elapsed(e) => {
                let at_least_s = self
                    .opt(&e.at_least, args, 0.0, 1.0e8, "elapsed.at_least (s)")?
                    .unwrap_or(0.0);
                let less_than_s = self
                    .opt(&e.less_than, args, 0.0, 1.0e8, "elapsed.less_than (s)")?
                    .unwrap_or(f64::INFINITY);
                if e.at_least.is_none() && e.less_than.is_none() {
                    return Err(self.err(at, "elapsed needs `at_least`, `less_than` or both"));
                }
                mk(
                    join(&e.name, "elapsed"),
                    PlanKind::Condition(Condition::Elapsed {
                        at_least_s,
                        less_than_s,
                    }),
                    vec![],
                )
            }
            NodeSpec::NavSource(s) => {
                if s.any_of.is_empty() {
                    return Err(self.err(at, "nav_source.any_of needs at least one source"));
                }
                mk(
                    join(&s.name, "nav_source"),
                    PlanKind::Condition(Condition::NavSource {
                        any_of: s.any_of.clone(),
                    }),
                    vec![],
                )
            }
            NodeSpec::GpsFixAge(g) => {
                let max_s = self.ranged(&g.max, args, 0.0, 1.0e8, "gps_fix_age.max (s)")?;
                mk(
                    join(&g.name, "gps_fix_age"),
                    PlanKind::Condition(Condition::GpsFixAge { max_s }),
                    vec![],
                )
            }
            NodeSpec::ActuatorsAvailable(a) => {
                self.indices(&a.indices, at)?;
                mk(
                    join(&a.name, "actuators_available"),
                    PlanKind::Condition(Condition::ActuatorsAvailable {
                        indices: a.indices.clone(),
                    }),
                    vec![],
                )
            }
            NodeSpec::Track(t) => {
                let to = self.pos(&t.to, args)?;
                let from = t.from.as_ref().map(|p| self.pos(p, args)).transpose()?;
                let b = behaviour!(
                    self,
                    t,
                    args,
                    BehaviourKind::Track { from, to },
                    t.depth.clone()
                )?;
                mk(join(&t.name, "track"), PlanKind::Behaviour(b), vec![])
            }
            NodeSpec::Waypoint(w) => {
                let p = self.pos(&w.at, args)?;
                let b = behaviour!(
                    self,
                    w,
                    args,
                    BehaviourKind::Track {
                        from: Some(p),
                        to: p
                    },
                    w.depth.clone()
                )?;
                mk(join(&w.name, "waypoint"), PlanKind::Behaviour(b), vec![])
            }
            NodeSpec::Lawnmower(l) => self.lawnmower(l, args, join(&l.name, "lawnmower"), at)?,
            NodeSpec::Profile(p) => {
                let to = self.pos(&p.to, args)?;
                let from = p.from.as_ref().map(|q| self.pos(q, args)).transpose()?;
                let upper_m = self.ranged(&p.upper, args, 0.0, 11_000.0, "profile.upper (m)")?;
                let lower_m = self.ranged(&p.lower, args, 0.0, 11_000.0, "profile.lower (m)")?;
                if upper_m >= lower_m {
                    return Err(self.err(p.lower.at, format!("profile.lower ({lower_m} m) must be deeper than profile.upper ({upper_m} m)")));
                }
                let hold_s = self.ranged(&p.hold, args, 0.0, 1.0e6, "profile.hold (s)")?;
                let pitch_rad = self.ranged(
                    &p.pitch,
                    args,
                    0.01_f64.to_radians(),
                    60f64.to_radians(),
                    "profile.pitch (deg)",
                )?;
                let kind = BehaviourKind::Profile {
                    from,
                    to,
                    upper_m,
                    lower_m,
                    hold_s,
                    pitch_rad,
                };
                let b = behaviour!(self, p, args, kind, Some(p.upper.clone()))?;
                mk(join(&p.name, "profile"), PlanKind::Behaviour(b), vec![])
            }
            NodeSpec::Hover(h) => {
                let at_p = h.at.as_ref().map(|p| self.pos(p, args)).transpose()?;
                let duration_s =
                    self.ranged(&h.duration, args, 0.0, 1.0e7, "hover.duration (s)")?;
                let b = behaviour!(
                    self,
                    h,
                    args,
                    BehaviourKind::Hover {
                        at: at_p,
                        duration_s
                    },
                    h.depth.clone()
                )?;
                mk(join(&h.name, "hover"), PlanKind::Behaviour(b), vec![])
            }
            NodeSpec::HoldPosition(h) => {
                let duration_s =
                    self.ranged(&h.duration, args, 0.0, 1.0e7, "hold_position.duration (s)")?;
                let b = behaviour!(
                    self,
                    h,
                    args,
                    BehaviourKind::Hover {
                        at: None,
                        duration_s
                    },
                    h.depth.clone()
                )?;
                mk(
                    join(&h.name, "hold_position"),
                    PlanKind::Behaviour(b),
                    vec![],
                )
            }
            NodeSpec::Dive(d) => {
                let b = behaviour!(self, d, args, BehaviourKind::Dive, Some(d.depth.clone()))?;
                mk(join(&d.name, "dive"), PlanKind::Behaviour(b), vec![])
            }
            NodeSpec::Surface(s) => {
                let b = behaviour!(
                    self,
                    s,
                    args,
                    BehaviourKind::Surface,
                    Some(Q::<Metres>::si(0.0))
                )?;
                mk(join(&s.name, "surface"), PlanKind::Behaviour(b), vec![])
            }
            NodeSpec::WaitGpsFix(w) => {
                let max_age_s = self
                    .opt(&w.max_age, args, 0.0, 1.0e6, "wait_gps_fix.max_age (s)")?
                    .unwrap_or(5.0);
                let b = behaviour!(
                    self,
                    w,
                    args,
                    BehaviourKind::WaitGpsFix { max_age_s },
                    Some(Q::<Metres>::si(0.0))
                )?;
                mk(
                    join(&w.name, "wait_gps_fix"),
                    PlanKind::Behaviour(b),
                    vec![],
                )
            }
            NodeSpec::Subtree(call) => {
                let name = &call.reference.value;
                let def = self.m.subtrees.get(name).ok_or_else(|| {
                    let known: Vec<&str> = self.m.subtrees.keys().map(|s| s.as_str()).collect();
                    self.err(
                        call.reference.referenced,
                        format!(
                            "no subtree named `{name}` (defined: {})",
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                })?;
                if let Some(i) = self.stack.iter().position(|s| s == name) {
                    let mut cycle: Vec<&str> = self.stack[i..].iter().map(|s| s.as_str()).collect();
                    cycle.push(name);
                    return Err(self.err(
                        call.reference.referenced,
                        format!("subtrees form a cycle: {}", cycle.join(" → ")),
                    ));
                }
                if self.stack.len() >= MAX_SUBTREE_DEPTH {
                    return Err(self.err(
                        call.reference.referenced,
                        format!("subtrees nest deeper than {MAX_SUBTREE_DEPTH}"),
                    ));
                }
                // Arguments: substitute outer parameters now, so the callee sees literals only.
                let mut inner = Args::new();
                for (k, v) in &call.args {
                    if !def.params.contains(k) {
                        return Err(self.err(
                            v.at,
                            format!(
                                "subtree `{name}` has no parameter `{k}` (parameters: {})",
                                def.params.join(", ")
                            ),
                        ));
                    }
                    let v = match &v.value {
                        super::units::Scalar::Text(s) if s.starts_with('$') => {
                            args.get(&s[1..]).cloned().ok_or_else(|| {
                                self.err(
                                    v.at,
                                    format!("parameter `{s}` is not given to this subtree"),
                                )
                            })?
                        }
                        _ => v.clone(),
                    };
                    inner.insert(k.clone(), v);
                }
                if let Some(missing) = def.params.iter().find(|p| !inner.contains_key(*p)) {
                    return Err(self.err(
                        call.reference.referenced,
                        format!("subtree `{name}` needs parameter `{missing}`"),
                    ));
                }
                self.stack.push(name.clone());
                let path = join(&call.name.clone().or_else(|| Some(name.clone())), "subtree");
                let r = self.node_at(&def.tree, &inner, &path, 0);
                self.stack.pop();
                let child = r?;
                // The call is a transparent wrapper: a one-child sequence keeps the call's name.
                mk(path, PlanKind::Sequence, vec![child])
            }
        })
    }

    fn polygon(
        &self,
        pts: &[Position],
        args: &Args,
        at: Location,
    ) -> Result<Vec<[f64; 2]>, MissionError> {
        if pts.len() < 3 {
            return Err(self.err(
                at,
                format!("a polygon needs at least 3 points, not {}", pts.len()),
            ));
        }
        pts.iter().map(|p| self.pos(p, args)).collect()
    }

    /// Refuses a behaviour whose destination, start or station lies inside a no-go zone.
    fn zones_exclude(&self, n: &PlanNode, zones: &[NoGoZone]) -> Result<(), MissionError> {
        if let PlanKind::Behaviour(b) = &n.kind {
            let points = match b.kind {
                BehaviourKind::Track { from, to } | BehaviourKind::Profile { from, to, .. } => {
                    [from, Some(to)]
                }
                BehaviourKind::Hover { at, .. } => [at, None],
                _ => [None, None],
            };
            for p in points.into_iter().flatten() {
                if let Some(z) = zones
                    .iter()
                    .find(|z| seahelm_gnc::zones::point_polygon_distance(p, &z.polygon) == 0.0)
                {
                    return Err(self.err(
                        n.at,
                        format!(
                            "{}: the point (north {:.1} m, east {:.1} m) is inside the no-go zone `{}`",
                            n.path, p[0], p[1], z.name
                        ),
                    ));
                }
            }
        }
        for c in &n.children {
            self.zones_exclude(c, zones)?;
        }
        Ok(())
    }

    /// A no-go zone: at least 3 finite vertices forming a simple polygon.
    fn zone(&self, i: usize, z: &spec::ZoneSpec, at: Location) -> Result<NoGoZone, MissionError> {
        let name = z.name.clone().unwrap_or_else(|| format!("zone {i}"));
        let what = format!("avoidance.no_go_zones `{name}`");
        if z.polygon.len() < 3 {
            return Err(self.err(
                at,
                format!(
                    "{what}: a polygon needs at least 3 vertices, not {}",
                    z.polygon.len()
                ),
            ));
        }
        let none = Args::new();
        let mut polygon = Vec::with_capacity(z.polygon.len());
        for p in &z.polygon {
            polygon.push(self.pos(p, &none)?);
        }
        if let Some(e) = seahelm_gnc::zones::polygon_error(&polygon) {
            // Point at the vertex the error is about, else at the zone.
            let vertex = e
                .vertex()
                .and_then(|k| z.polygon.get(k))
                .map_or(at, |p| p.at);
            return Err(self.err(vertex, format!("{what}: {e} (vertices in m)")));
        }
        Ok(NoGoZone { name, polygon })
    }

    fn indices(&self, idx: &[u8], at: Location) -> Result<(), MissionError> {
        if let Some(i) = idx
            .iter()
            .find(|&&i| i as usize >= seahelm_plugin_api::MAX_EFFECTORS)
        {
            return Err(self.err(
                at,
                format!(
                    "effector index {i} is out of range [0, {}]",
                    seahelm_plugin_api::MAX_EFFECTORS - 1
                ),
            ));
        }
        Ok(())
    }

    fn lawnmower(
        &mut self,
        l: &spec::LawnmowerSpec,
        args: &Args,
        path: String,
        at: Location,
    ) -> Result<PlanNode, MissionError> {
        let start = self.pos(&l.start, args)?;
        let legs = self.count(&l.legs, args, 1, 1000, "lawnmower.legs")?;
        let length = self.ranged(&l.length, args, 1.0, 1.0e6, "lawnmower.length (m)")?;
        let spacing = self.ranged(&l.spacing, args, 0.1, 1.0e5, "lawnmower.spacing (m)")?;
        let heading = self.ranged(
            &l.leg_heading,
            args,
            -2.0 * std::f64::consts::PI,
            2.0 * std::f64::consts::PI,
            "lawnmower.leg_heading (deg)",
        )?;
        let side = if l.side == Some(spec::Side::Port) {
            -1.0
        } else {
            1.0
        };
        let template = behaviour!(self, l, args, BehaviourKind::Surface, l.depth.clone())?;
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
                kind: PlanKind::Behaviour(b),
                children: vec![],
                at,
            });
            self.bump(at)?;
        }
        // A memory sequence: interrupted by a guard, the survey resumes at the current leg.
        Ok(PlanNode {
            path,
            kind: PlanKind::MemorySequence,
            children,
            at,
        })
    }

    fn health(&mut self, h: &spec::HealthSpec, at: Location) -> Result<HealthCheck, MissionError> {
        use spec::CheckSpec as C;
        let a = Args::new();
        let (name, kind) = match &h.check {
            C::MaxDepth(l) => (
                "max_depth",
                CheckKind::MaxDepth {
                    limit_m: self.ranged(&l.limit, &a, 0.0, 11_000.0, "max_depth.limit (m)")?,
                    hysteresis_m: self
                        .opt(&l.hysteresis, &a, 0.0, 1000.0, "max_depth.hysteresis (m)")?
                        .unwrap_or(1.0),
                },
            ),
            C::MinAltitude(l) => (
                "min_altitude",
                CheckKind::MinAltitude {
                    limit_m: self.ranged(&l.limit, &a, 0.0, 1000.0, "min_altitude.limit (m)")?,
                    hysteresis_m: self
                        .opt(
                            &l.hysteresis,
                            &a,
                            0.0,
                            1000.0,
                            "min_altitude.hysteresis (m)",
                        )?
                        .unwrap_or(1.0),
                },
            ),
            C::DepthSensor(d) => (
                "depth_sensor",
                CheckKind::DepthSensor {
                    stale_after_s: self
                        .opt(
                            &d.stale_after,
                            &a,
                            0.0,
                            1.0e5,
                            "depth_sensor.stale_after (s)",
                        )?
                        .unwrap_or(2.0),
                    frozen_after_s: self.opt(
                        &d.frozen_after,
                        &a,
                        0.0,
                        1.0e5,
                        "depth_sensor.frozen_after (s)",
                    )?,
                    max_jump_m: self.opt(
                        &d.max_jump,
                        &a,
                        0.0,
                        11_000.0,
                        "depth_sensor.max_jump (m)",
                    )?,
                },
            ),
            C::Navigation(n) => (
                "navigation",
                CheckKind::Navigation {
                    allowed: n.allowed.clone(),
                },
            ),
            C::Actuators(x) => {
                let mask = match &x.indices {
                    Some(idx) => {
                        self.indices(idx, at)?;
                        idx.iter().fold(0u16, |m, &i| m | (1 << i))
                    }
                    None => u16::MAX,
                };
                ("actuators", CheckKind::Actuators { mask })
            }
            C::Plugin(_) => ("plugin", CheckKind::Plugin),
            C::MissionTimeout(l) => (
                "mission_timeout",
                CheckKind::MissionTimeout {
                    limit_s: self.ranged(&l.limit, &a, 1.0, 1.0e8, "mission_timeout.limit (s)")?,
                },
            ),
            C::Geofence(g) => (
                "geofence",
                CheckKind::Geofence {
                    polygon: self.polygon(&g.polygon, &a, Location::UNKNOWN)?,
                },
            ),
            C::Leak(_) => ("leak", CheckKind::Leak),
        };
        Ok(HealthCheck {
            name: h.name.clone().unwrap_or_else(|| name.to_string()),
            kind,
            action: h.action,
            debounce_s: self
                .opt(&h.debounce, &a, 0.0, 1.0e5, "debounce (s)")?
                .unwrap_or(0.0),
            clear_after_s: self
                .opt(&h.clear_after, &a, 0.0, 1.0e5, "clear_after (s)")?
                .unwrap_or(10.0),
            escalate_after_s: self.opt(&h.escalate_after, &a, 0.0, 1.0e6, "escalate_after (s)")?,
            at,
        })
    }
}

fn show<K: Kind>(v: f64) -> String {
    match K::NAME {
        "angle" => format!("{:.3} deg", v.to_degrees()),
        "duration" => format!("{v} s"),
        "distance" => format!("{v} m"),
        "speed" => format!("{v} m/s"),
        _ => format!("{v}"),
    }
}
