//! Expansion of a [`MissionFile`] into a [`Plan`]: inlines subtrees (detecting cycles),
//! substitutes parameters, expands lawnmowers, merges defaults, converts positions to {n} and
//! checks every value's range. Each error points at the value it is about.

use super::error::MissionError;
use super::fields::{self as f, Field};
use super::geo::Tangent;
use super::plan::*;
use super::spec::{self, ArgValue, MissionFile, ModesSpec, Node, Position, PositionKind};
use super::units::{Kind, Number, QValue, Q};
use seahelm_plugin_api::Constraints;
use serde_saphyr::{Location, Spanned};
use std::collections::BTreeMap;
use std::path::Path;

/// Deepest subtree nesting accepted (a cycle is reported before this is reached).
pub const MAX_SUBTREE_DEPTH: usize = 32;
/// Largest expanded tree, in nodes: keeps a small file from expanding into millions of nodes.
pub const MAX_NODES: usize = 100_000;

pub(crate) type Args = BTreeMap<String, ArgValue>;

/// Builds a [`Behaviour`] from the common fields of any behaviour spec, over the defaults.
macro_rules! common_behaviour {
    ($x:expr, $s:expr, $args:expr, $kind:expr, $depth:expr) => {{
        let x: &mut $crate::expand::Expander = $x;
        let s = $s;
        let a = $args;
        let d = x.defaults.clone();
        let depth: Option<$crate::units::Q<$crate::units::Metres>> = $depth;
        (|| -> Result<$crate::plan::Behaviour, $crate::error::MissionError> {
            let c = d.constraints;
            let modes = match &s.modes {
                Some(m) => x.modes(m, d.modes)?,
                None => d.modes,
            };
            let pitch_min = x
                .opt(&$crate::fields::behaviour::PITCH_MIN, "", &s.pitch_min, a)?
                .unwrap_or(c.pitch_min_rad);
            let pitch_max = x
                .opt(&$crate::fields::behaviour::PITCH_MAX, "", &s.pitch_max, a)?
                .unwrap_or(c.pitch_max_rad);
            if pitch_min > pitch_max {
                return Err(x.err(
                    s.pitch_min
                        .as_ref()
                        .map(|q| q.at)
                        .unwrap_or(::serde_saphyr::Location::UNKNOWN),
                    "pitch_min is above pitch_max",
                ));
            }
            Ok($crate::plan::Behaviour {
                kind: $kind,
                depth_m: match &depth {
                    Some(q) => x.get(&$crate::fields::behaviour::DEPTH, "", q, a)?,
                    None => d.depth_m,
                },
                depth_at: depth.as_ref().map_or(d.depth_at, |q| q.at),
                speed_mps: x
                    .opt(&$crate::fields::behaviour::SPEED, "", &s.speed, a)?
                    .unwrap_or(d.speed_mps),
                heading_rad: x.opt(&$crate::fields::behaviour::HEADING, "", &s.heading, a)?,
                roll_rad: x
                    .opt(&$crate::fields::behaviour::ROLL, "", &s.roll, a)?
                    .unwrap_or(d.roll_rad),
                constraints: ::seahelm_plugin_api::Constraints {
                    timeout_s: x
                        .opt(&$crate::fields::behaviour::TIMEOUT, "", &s.timeout, a)?
                        .unwrap_or(f64::INFINITY),
                    depth_tolerance_m: x
                        .opt(
                            &$crate::fields::behaviour::DEPTH_TOLERANCE,
                            "",
                            &s.depth_tolerance,
                            a,
                        )?
                        .unwrap_or(c.depth_tolerance_m),
                    acceptance_radius_m: x
                        .opt(
                            &$crate::fields::behaviour::ACCEPTANCE_RADIUS,
                            "",
                            &s.acceptance_radius,
                            a,
                        )?
                        .unwrap_or(c.acceptance_radius_m),
                    pitch_min_rad: pitch_min,
                    pitch_max_rad: pitch_max,
                    heave_min_mps: x
                        .opt(&$crate::fields::behaviour::HEAVE_MIN, "", &s.heave_min, a)?
                        .unwrap_or(c.heave_min_mps),
                    heave_max_mps: x
                        .opt(&$crate::fields::behaviour::HEAVE_MAX, "", &s.heave_max, a)?
                        .unwrap_or(c.heave_max_mps),
                    min_altitude_m: x
                        .opt(
                            &$crate::fields::behaviour::MIN_ALTITUDE,
                            "",
                            &s.min_altitude,
                            a,
                        )?
                        .unwrap_or(c.min_altitude_m),
                },
                on_timeout: s.on_timeout,
                modes,
            })
        })()
    }};
}
pub(crate) use common_behaviour;

pub(crate) struct Expander<'a> {
    file: &'a Path,
    pub(crate) m: &'a MissionFile,
    geo: Tangent,
    modes: Vec<String>,
    mode_at: Vec<Location>,
    /// The subtrees being expanded, outermost first.
    pub(crate) stack: Vec<String>,
    nodes: usize,
    /// Polygon vertices in the expanded mission so far (zones, geofences, conditions).
    vertices: usize,
    pub(crate) defaults: Behaviour,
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
        mode_at: Vec::new(),
        stack: Vec::new(),
        nodes: 0,
        vertices: 0,
        defaults: Behaviour {
            kind: BehaviourKind::Surface { await_fix_s: 0.0 },
            depth_m: 0.0,
            depth_at: Location::UNKNOWN,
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
    let lat = x.get(&f::origin::LAT, "origin.", &m.origin.lat, &none)?;
    let lon = x.get(&f::origin::LON, "origin.", &m.origin.lon, &none)?;
    x.geo = Tangent::new(lat, lon);
    x.defaults = x.read_defaults()?;
    let tree = x.node_at(&m.tree, &none, "tree", 0)?;
    let abort = match &m.abort {
        Some(n) => x.node_at(n, &none, "abort", 0)?,
        None => PlanNode {
            path: "abort/surface".into(),
            key: "surface",
            kind: PlanKind::Behaviour(Behaviour {
                // An abort brings the vehicle up and ends; it does not stay for a fix.
                kind: BehaviourKind::Surface { await_fix_s: 0.0 },
                depth_m: 0.0,
                depth_at: Location::UNKNOWN,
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
        look_ahead_m: x.opt(&f::defaults::LOOK_AHEAD, "defaults.", &d.look_ahead, &none)?,
        integral_cross_track: d.integral_cross_track,
    };
    if let Some(sim) = &m.simulation {
        x.opt(
            &f::simulation::MAX_TIME,
            "simulation.",
            &sim.max_time,
            &none,
        )?;
    }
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
        mode_at: x.mode_at,
        guidance,
        default_behaviour: x.defaults,
    })
}

impl Expander<'_> {
    pub(crate) fn err(&self, at: Location, msg: impl Into<String>) -> MissionError {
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

    /// A field's value, checked against its declared range.
    pub(crate) fn get<K: Kind>(
        &self,
        field: &Field<K>,
        context: &str,
        q: &Q<K>,
        args: &Args,
    ) -> Result<f64, MissionError> {
        let v = self.q(q, args)?;
        field.check(v, context).map_err(|e| self.err(q.at, e))
    }

    /// An optional field's value, when written.
    pub(crate) fn opt<K: Kind>(
        &self,
        field: &Field<K>,
        context: &str,
        q: &Option<Q<K>>,
        args: &Args,
    ) -> Result<Option<f64>, MissionError> {
        q.as_ref()
            .map(|q| self.get(field, context, q, args))
            .transpose()
    }

    /// An optional field's value, or its declared default.
    pub(crate) fn value<K: Kind>(
        &self,
        field: &Field<K>,
        context: &str,
        q: &Option<Q<K>>,
        args: &Args,
    ) -> Result<f64, MissionError> {
        match self.opt(field, context, q, args)?.or(field.default_value()) {
            Some(v) => Ok(v),
            None => Err(self.err(
                Location::UNKNOWN,
                format!("{} is required", field.label(context)),
            )),
        }
    }

    /// A whole-number field.
    pub(crate) fn count(
        &self,
        field: &Field<Number>,
        context: &str,
        q: &Q<Number>,
        args: &Args,
    ) -> Result<u32, MissionError> {
        debug_assert!(field.whole, "{} is not declared a count", field.name);
        let v = self.get(field, context, q, args)?;
        if v.fract() != 0.0 {
            return Err(self.err(
                q.at,
                format!("{} must be a whole number, not {v}", field.label(context)),
            ));
        }
        Ok(v as u32)
    }

    pub(crate) fn pos(&self, p: &Position, args: &Args) -> Result<[f64; 2], MissionError> {
        match &p.kind {
            PositionKind::Local { north, east } => Ok([
                self.get(&f::position::NORTH, "", north, args)?,
                self.get(&f::position::EAST, "", east, args)?,
            ]),
            PositionKind::Geodetic { lat, lon } => {
                let la = self.get(&f::position::LAT, "", lat, args)?;
                let lo = self.get(&f::position::LON, "", lon, args)?;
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
        self.mode_at.push(s.referenced);
        Ok((self.modes.len() - 1) as u16)
    }

    pub(crate) fn modes(
        &mut self,
        spec: &ModesSpec,
        base: ModeIds,
    ) -> Result<ModeIds, MissionError> {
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
        use f::defaults as D;
        let at = "defaults.";
        Ok(Behaviour {
            kind: BehaviourKind::Surface { await_fix_s: 0.0 },
            depth_m: self.value(&D::DEPTH, at, &d.depth, &a)?,
            depth_at: d.depth.as_ref().map_or(Location::UNKNOWN, |q| q.at),
            speed_mps: self.get(&D::SPEED, at, &d.speed, &a)?,
            heading_rad: None,
            roll_rad: self.value(&D::ROLL, at, &d.roll, &a)?,
            constraints: Constraints {
                timeout_s: f64::INFINITY,
                depth_tolerance_m: self.get(&D::DEPTH_TOLERANCE, at, &d.depth_tolerance, &a)?,
                acceptance_radius_m: self.get(
                    &D::ACCEPTANCE_RADIUS,
                    at,
                    &d.acceptance_radius,
                    &a,
                )?,
                pitch_min_rad: self.get(&D::PITCH_MIN, at, &d.pitch_min, &a)?,
                pitch_max_rad: self.get(&D::PITCH_MAX, at, &d.pitch_max, &a)?,
                heave_min_mps: self.value(&D::HEAVE_MIN, at, &d.heave_min, &a)?,
                heave_max_mps: self.value(&D::HEAVE_MAX, at, &d.heave_max, &a)?,
                min_altitude_m: self.value(&D::MIN_ALTITUDE, at, &d.min_altitude, &a)?,
            },
            on_timeout: OnTimeout::Success,
            modes,
        })
    }

    fn label(name: Option<&str>, kind: &str, index: usize) -> String {
        match name {
            Some(n) if !n.trim().is_empty() => n.replace('/', "∕"),
            _ => format!("{index}:{kind}"),
        }
    }

    pub(crate) fn bump(&mut self, at: Location) -> Result<(), MissionError> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(self.err(
                at,
                format!("the expanded tree has more than {MAX_NODES} nodes"),
            ));
        }
        Ok(())
    }

    pub(crate) fn children(
        &mut self,
        cs: &[Node],
        args: &Args,
        path: &str,
        at: Location,
    ) -> Result<Vec<PlanNode>, MissionError> {
        if cs.len() < f::control::MIN_CHILDREN {
            return Err(self.err(at, "a control node needs at least one child"));
        }
        cs.iter()
            .enumerate()
            .map(|(i, c)| self.node_at(c, args, path, i))
            .collect()
    }

    /// Expands one node, the `index`-th child of `parent` (a path); `args` are the arguments
    /// of the subtree being expanded.
    pub(crate) fn node_at(
        &mut self,
        n: &Node,
        args: &Args,
        parent: &str,
        index: usize,
    ) -> Result<PlanNode, MissionError> {
        self.bump(n.at)?;
        let path = format!(
            "{parent}/{}",
            Self::label(n.spec.name(), n.spec.kind(), index)
        );
        let (kind, children) = n.spec.expand(self, args, &path, n.at)?;
        Ok(PlanNode {
            path,
            key: n.spec.kind(),
            kind,
            children,
            at: n.at,
        })
    }

    pub(crate) fn polygon(
        &mut self,
        pts: &[Position],
        args: &Args,
        at: Location,
    ) -> Result<Vec<[f64; 2]>, MissionError> {
        if pts.len() < 3 {
            // At the polygon's first point (the list as written), else at its entry.
            let first = pts.first().map(|p| p.at).filter(|l| l.line() > 0);
            return Err(self.err(
                first.unwrap_or(at),
                format!("a polygon needs at least 3 points, not {}", pts.len()),
            ));
        }
        self.count_vertices(pts, "a polygon")?;
        pts.iter().map(|p| self.pos(p, args)).collect()
    }

    /// Counts a polygon's vertices against [`f::polygon::MAX_VERTICES`] and, with every
    /// polygon expanded so far, [`f::polygon::MAX_TOTAL_VERTICES`]. These bound the checks
    /// that compare each waypoint with each polygon, and each polygon's edges with each other.
    fn count_vertices(&mut self, pts: &[Position], what: &str) -> Result<(), MissionError> {
        use f::polygon::{MAX_TOTAL_VERTICES, MAX_VERTICES};
        if let Some(p) = pts.get(MAX_VERTICES) {
            return Err(self.err(
                p.at,
                format!(
                    "{what} has at most {MAX_VERTICES} vertices, this one has {}",
                    pts.len()
                ),
            ));
        }
        self.vertices += pts.len();
        if self.vertices > MAX_TOTAL_VERTICES {
            return Err(self.err(
                pts[0].at,
                format!(
                    "the mission's polygons (no-go zones, geofences, inside_polygon \
                     conditions, each subtree call counted) have more than \
                     {MAX_TOTAL_VERTICES} vertices in all"
                ),
            ));
        }
        Ok(())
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
    fn zone(
        &mut self,
        i: usize,
        z: &spec::ZoneSpec,
        at: Location,
    ) -> Result<NoGoZone, MissionError> {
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
        self.count_vertices(&z.polygon, &what)?;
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

    pub(crate) fn indices(&self, idx: &[u8], at: Location) -> Result<(), MissionError> {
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

    fn health(&mut self, h: &spec::HealthSpec, at: Location) -> Result<HealthCheck, MissionError> {
        use f::health as H;
        let a = Args::new();
        let kind = h.check.expand(self, at)?;
        Ok(HealthCheck {
            name: h.name.clone().unwrap_or_else(|| h.check.kind().to_string()),
            kind,
            action: h.action,
            debounce_s: self.value(&H::DEBOUNCE, "", &h.debounce, &a)?,
            clear_after_s: self.value(&H::CLEAR_AFTER, "", &h.clear_after, &a)?,
            escalate_after_s: self.opt(&H::ESCALATE_AFTER, "", &h.escalate_after, &a)?,
            at,
        })
    }
}
