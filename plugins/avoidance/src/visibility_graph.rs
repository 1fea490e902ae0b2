//! Visibility-graph deliberative strategy (paper Sec. 4.2): when a reactive strategy fails,
//! proposes the shortest path from the vehicle's position p̂ to the goal destination D that
//! keeps at least the margin m_p from every no-go zone.
//!
//! Graph (built once, at construction). Each zone is inflated by m_p (Minkowski sum with a
//! disk). Only the convex vertices of a polygon can be bends of a shortest path, so each
//! convex vertex v with exterior turn α ∈ (0, π) gets k + 1 nodes on a circle around it,
//! k = ⌈α / 45°⌉, at the outward normals of its two edges and k − 1 angles between, radius
//!
//! ```text
//! r = m_p · (1 + 10⁻³) / cos(α / 2k)
//! ```
//!
//! so every chord between neighbouring nodes, and every leg parallel to an edge, clears v by
//! m_p · (1 + 10⁻³) > m_p: the polygonal ring is a slightly outer approximation of the
//! inflated zone (≤ 8.3 % further out at a 45° step). Nodes closer than m_p to another part
//! of any zone are dropped. Two nodes are joined, with weight their distance in metres, when
//! the segment between them keeps ≥ m_p from every zone (exact segment–polygon distance,
//! `seahelm_gnc::zones`). The graph is a `petgraph` undirected graph; Floyd–Warshall
//! on dense matrices gives every node-to-node shortest distance and predecessor.
//!
//! Query (`propose`, allocation-free). The endpoints p̂ and D change every call, so they are
//! not graph nodes: their visibility to each node is tested into buffers allocated at
//! construction, and the shortest path is
//!
//! ```text
//! |p̂D|                                     if p̂ sees D,
//! min over a, b of |p̂a| + dist(a, b) + |bD|  otherwise (a seen from p̂, b seen from D),
//! ```
//!
//! which is the exact shortest path in the visibility graph with p̂ and D added, since any
//! such path is direct or enters and leaves the static graph once. The bends a → … → b come
//! from the predecessor matrix. An endpoint already within m_p of a zone (after tracking
//! error) gets its clearance relaxed to 0.999 of its own distance for its own edges, so it
//! can still leave; an endpoint inside a zone polygon gets no path. The path written is the
//! bends then D (the vehicle's position is not repeated), at most `MAX_PATH_POINTS`.

use crate::zones::{self, Zone, NO_GO_ZONES};
use petgraph::graph::UnGraph;
use seahelm_gnc::zones::{point_polygon_distance, segment_polygon_distance, signed_area, Point};
use seahelm_plugin_api::*;

/// The largest number of graph nodes: bounds the O(n²) matrices (≈ 0.5 MB at 200) and the
/// construction, whose O(n² · zone edges) visibility tests dominate: at 400 nodes (200 zone
/// vertices) they took over a second, which `seahelm check` must not; at 200 about 0.2 s.
pub const MAX_NODES: usize = 200;

/// Radius factor over the margin that keeps chords strictly outside it (see the module doc).
const RING_SLACK: f64 = 1.0e-3;

pub struct VisibilityGraph {
    zones: Vec<Zone>,
    margin_m: f64,
    /// Node positions [north, east], m.
    nodes: Vec<Point>,
    /// The visibility graph over `nodes` (node index = position index).
    graph: UnGraph<Point, f64>,
    /// dist[i·n + j]: shortest distance i → j through the graph, m (∞ if unreachable).
    dist: Vec<f64>,
    /// prev[i·n + j]: the node before j on the shortest path from i (u32::MAX if none).
    prev: Vec<u32>,
    /// Per query: |p̂a| where p̂ sees node a, else ∞; same for D.
    from_start: Vec<f64>,
    to_goal: Vec<f64>,
}

impl Plugin for VisibilityGraph {
    const ID: &'static str = "seahelm.avoidance.visibility_graph";
    const ROLE: PluginRole = PluginRole::AvoidanceDeliberative;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str = "Visibility graph: the shortest path from the vehicle to D around the no-go zones inflated by margin_m (petgraph, precomputed at construction)";
    const PARAMS: &'static [ParamSpec] = &[
        NO_GO_ZONES,
        ParamSpec::number(
            "margin_m",
            "m",
            30.0,
            0.1,
            10_000.0,
            "planning margin m_p kept from every zone (make it larger than the reactive strategy's margin)",
        ),
    ];

    fn new(p: &Params, _: &Context) -> Result<Self, PluginError> {
        VisibilityGraph::build(zones::parse(p)?, p.f64("margin_m")?)
    }
}

/// The ring nodes around the convex vertices of a polygon (module doc).
fn ring_nodes(poly: &[Point], margin: f64, out: &mut Vec<Point>) {
    let n = poly.len();
    // Counter-clockwise in the (north, east) plane means convex vertices turn left.
    let ccw = signed_area(poly) > 0.0;
    for i in 0..n {
        let (a, v, b) = (poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]);
        let (mut din, mut dout) = ([v[0] - a[0], v[1] - a[1]], [b[0] - v[0], b[1] - v[1]]);
        if !ccw {
            // Walk the polygon the other way round: reverse and swap the two edges.
            (din, dout) = ([-dout[0], -dout[1]], [-din[0], -din[1]]);
        }
        let turn = (din[0] * dout[1] - din[1] * dout[0]).atan2(din[0] * dout[0] + din[1] * dout[1]);
        if turn <= 0.0 {
            continue; // reflex or straight: never a bend of a shortest path
        }
        // Outward normal of the incoming edge of a CCW polygon: the direction turned right.
        let theta0 = (-din[0]).atan2(din[1]);
        let k = (turn / std::f64::consts::FRAC_PI_4).ceil().max(1.0);
        let r = margin * (1.0 + RING_SLACK) / (turn / (2.0 * k)).cos();
        for j in 0..=(k as usize) {
            let th = theta0 + turn * j as f64 / k;
            out.push([v[0] + r * th.cos(), v[1] + r * th.sin()]);
        }
    }
}

impl VisibilityGraph {
    /// Builds the graph and its all-pairs shortest paths for `zones` and margin m_p.
    pub fn build(zones: Vec<Zone>, margin_m: f64) -> Result<VisibilityGraph, PluginError> {
        let mut cand = Vec::new();
        for z in &zones {
            ring_nodes(&z.polygon, margin_m, &mut cand);
            if cand.len() > 8 * MAX_NODES {
                break;
            }
        }
        let nodes: Vec<Point> = cand
            .into_iter()
            .filter(|&p| {
                zones
                    .iter()
                    .all(|z| point_polygon_distance(p, &z.polygon) >= margin_m)
            })
            .collect();
        if nodes.len() > MAX_NODES {
            return Err(PluginError::invalid_parameter(format!(
                "parameter `no_go_zones`: the zones give {} graph nodes, at most {MAX_NODES} \
                 (fewer or simpler zones)",
                nodes.len()
            )));
        }
        let n = nodes.len();
        let mut graph = UnGraph::<Point, f64>::with_capacity(n, n * n / 2);
        let ids: Vec<_> = nodes.iter().map(|&p| graph.add_node(p)).collect();
        for i in 0..n {
            for j in (i + 1)..n {
                if zones::clearance(nodes[i], nodes[j], &zones) >= margin_m {
                    graph.add_edge(ids[i], ids[j], zones::dist_ne(nodes[i], nodes[j]));
                }
            }
        }
        // Floyd–Warshall on dense matrices: petgraph's `floyd_warshall_path` answers in hash
        // maps, about ten times slower at MAX_NODES, where it took over a second.
        let mut dist = vec![f64::INFINITY; n * n];
        let mut prev = vec![u32::MAX; n * n];
        for i in 0..n {
            dist[i * n + i] = 0.0;
        }
        for e in graph.edge_indices() {
            if let (Some((a, b)), Some(&w)) = (graph.edge_endpoints(e), graph.edge_weight(e)) {
                let (a, b) = (a.index(), b.index());
                if w < dist[a * n + b] {
                    dist[a * n + b] = w;
                    dist[b * n + a] = w;
                    prev[a * n + b] = a as u32;
                    prev[b * n + a] = b as u32;
                }
            }
        }
        for k in 0..n {
            for i in 0..n {
                let ik = dist[i * n + k];
                if ik == f64::INFINITY {
                    continue;
                }
                for j in 0..n {
                    let through = ik + dist[k * n + j];
                    if through < dist[i * n + j] {
                        dist[i * n + j] = through;
                        prev[i * n + j] = prev[k * n + j];
                    }
                }
            }
        }
        Ok(VisibilityGraph {
            zones,
            margin_m,
            from_start: vec![f64::INFINITY; n],
            to_goal: vec![f64::INFINITY; n],
            nodes,
            graph,
            dist,
            prev,
        })
    }

    /// Number of graph nodes and edges.
    pub fn size(&self) -> (usize, usize) {
        (self.graph.node_count(), self.graph.edge_count())
    }

    /// Whether the segment from endpoint `e` to `q` keeps the margin, with the endpoint's
    /// clearance relaxed where `e` itself is closer than the margin to a zone.
    fn sees(&self, e: Point, q: Point, relaxed: &[f64]) -> bool {
        self.zones
            .iter()
            .zip(relaxed)
            .all(|(z, &m)| segment_polygon_distance(e, q, &z.polygon) >= m)
    }

    /// Shortest path from `s` to `g` into `out` (bends then g); false when there is none
    /// or it has more than `MAX_PATH_POINTS` points. Allocation-free.
    pub fn shortest(&mut self, s: Point, g: Point, out: &mut Path) -> bool {
        *out = Path::EMPTY;
        // Per-zone clearance for edges at s and at g: m_p, or 0.999 of the endpoint's own
        // distance when it is already within m_p; inside a polygon there is no way out.
        const MAXZ: usize = zones::MAX_ZONES;
        let (mut ms, mut mg) = ([0.0; MAXZ], [0.0; MAXZ]);
        for (k, z) in self.zones.iter().enumerate() {
            let (ds, dg) = (
                point_polygon_distance(s, &z.polygon),
                point_polygon_distance(g, &z.polygon),
            );
            if ds == 0.0 || dg == 0.0 {
                return false;
            }
            ms[k] = self.margin_m.min(0.999 * ds);
            mg[k] = self.margin_m.min(0.999 * dg);
        }
        let nz = self.zones.len();
        let mut both = [0.0; MAXZ];
        for k in 0..nz {
            both[k] = ms[k].min(mg[k]);
        }
        if self.sees(s, g, &both[..nz]) {
            return out.push(g);
        }
        let n = self.nodes.len();
        for a in 0..n {
            let p = self.nodes[a];
            self.from_start[a] = if self.sees(s, p, &ms[..nz]) {
                zones::dist_ne(s, p)
            } else {
                f64::INFINITY
            };
            self.to_goal[a] = if self.sees(g, p, &mg[..nz]) {
                zones::dist_ne(p, g)
            } else {
                f64::INFINITY
            };
        }
        let mut best = (f64::INFINITY, 0, 0);
        for a in (0..n).filter(|&a| self.from_start[a].is_finite()) {
            for b in (0..n).filter(|&b| self.to_goal[b].is_finite()) {
                let c = self.from_start[a] + self.dist[a * n + b] + self.to_goal[b];
                if c < best.0 {
                    best = (c, a, b);
                }
            }
        }
        let (cost, a, b) = best;
        if !cost.is_finite() {
            return false;
        }
        // Walk back from b to a through the predecessors.
        let mut rev = [0u32; MAX_PATH_POINTS];
        let mut len = 0;
        let mut j = b;
        loop {
            if len + 1 >= MAX_PATH_POINTS {
                return false; // no room for the bends and D
            }
            rev[len] = j as u32;
            len += 1;
            if j == a {
                break;
            }
            let k = self.prev[a * n + j];
            if k == u32::MAX {
                return false;
            }
            j = k as usize;
        }
        for &k in rev[..len].iter().rev() {
            out.push(self.nodes[k as usize]);
        }
        out.push(g)
    }
}

impl Avoidance for VisibilityGraph {
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> Result<(), PluginError> {
        zones::check_finite(input)?;
        out.goal = input.goal;
        out.constraints = input.constraints;
        out.status = AvoidanceStatus::Clear;
        Ok(())
    }

    fn propose(&mut self, input: &AvoidanceInput, out: &mut Path) -> Result<bool, PluginError> {
        zones::check_finite(input)?;
        Ok(self.shortest(input.nav.ne_m(), input.goal.destination_ne_m, out))
    }
}

/// Length of the polyline from `s` through the path's points, m.
pub fn path_length(s: Point, path: &Path) -> f64 {
    let mut at = s;
    let mut l = 0.0;
    for &p in path.points() {
        l += zones::dist_ne(at, p);
        at = p;
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn graph(zones: &str, margin: f64) -> VisibilityGraph {
        let json = format!(r#"{{"no_go_zones": {zones}, "margin_m": {margin}}}"#);
        let p = Params::parse(&json, VisibilityGraph::PARAMS).unwrap();
        VisibilityGraph::new(
            &p,
            &Context {
                log: Logger::new(HostServices::SILENT, "t"),
            },
        )
        .unwrap()
    }

    const SQUARE: &str =
        r#"[{"name": "box", "polygon": [[400, -50], [400, 50], [500, 50], [500, -50]]}]"#;

    #[test]
    fn one_square_detour_on_hand_worked_geometry() {
        // Box north 400–500 m, east −50–50 m; margin 10 m. Each corner is convex with a 90°
        // turn: k = 2 steps of 45°, radius r = 10.01 / cos 22.5° = 10.8347 m.
        let mut g = graph(SQUARE, 10.0);
        assert_eq!(g.size().0, 12, "3 ring nodes per corner");
        let (s, d) = ([0.0, 0.0], [900.0, 0.0]);
        let mut path = Path::EMPTY;
        assert!(g.shortest(s, d, &mut path));
        // By symmetry the path goes round one side (say east, +): from s tangent to the
        // ring at corner (400, 50), along the side at east 50 + 10.01, round (500, 50), to D.
        // Bends are ring nodes; the length is bounded below by the tangent path around the
        // box inflated by exactly 10 m and above by the path through the ring's outer points.
        let pts = path.points();
        assert_eq!(*pts.last().unwrap(), d);
        let l = path_length(s, &path);
        // Round one side (east or west, the same by symmetry) through the ring nodes on the
        // corners' outward normals, (400, ±(50 + r)) and (500, ±(50 + r)): the 45° nodes
        // would only lengthen it, and s sees (400, 50 + r) (it passes the corner 10.7 m off).
        let r = 10.0 * (1.0 + RING_SLACK) / (std::f64::consts::PI / 8.0).cos();
        let expected = 2.0 * 400.0f64.hypot(50.0 + r) + 100.0;
        assert!((l - expected).abs() < 1e-9, "{l} vs {expected}");
        assert_eq!(pts.len(), 3);
        assert!((pts[0][0] - 400.0).abs() < 1e-9 && (pts[0][1].abs() - 50.0 - r).abs() < 1e-9);
        // A lower bound that does not depend on the ring: any path clear of the 10 m
        // Minkowski sum clears the rectangle north 400–500, east ±60 it contains.
        assert!(l >= 2.0 * 400.0f64.hypot(60.0) + 100.0);
        // Every leg keeps the margin.
        let mut at = s;
        for &p in pts {
            let c = zones::clearance(at, p, &g.zones);
            assert!(c >= 10.0 - 1e-9, "leg {at:?} → {p:?} clears {c} m");
            at = p;
        }
        // The straight line is 900 m; the detour is longer.
        assert!(l > 900.0);
    }

    #[test]
    fn exact_length_through_a_known_gap() {
        // Two boxes side by side with a 100 m gap between east 50 and 150; margin 10 m.
        // From (0, 100) to (900, 100) the straight line runs down the middle of the gap,
        // 50 m from both: visible, so the path is D alone, 900 m.
        let two = r#"[{"polygon": [[400, -50], [400, 50], [500, 50], [500, -50]]},
                      {"polygon": [[400, 150], [400, 250], [500, 250], [500, 150]]}]"#;
        let mut g = graph(two, 10.0);
        let mut path = Path::EMPTY;
        assert!(g.shortest([0.0, 100.0], [900.0, 100.0], &mut path));
        assert_eq!(path.points(), &[[900.0, 100.0]]);
        // A margin of 60 m closes the gap (needs 120 m): round the outside instead.
        let mut g = graph(two, 60.0);
        assert!(g.shortest([0.0, 100.0], [900.0, 100.0], &mut path));
        assert!(path.points().len() > 1);
        let l = path_length([0.0, 100.0], &path);
        // Round the outer east side of the east box at 250 + 60: at least
        // 2·hypot(400, 210) + 100 (tangent path with the corner offset along east only).
        assert!(l >= 2.0 * 400.0f64.hypot(210.0) + 100.0 - 1e-6, "{l}");
    }

    #[test]
    fn a_direct_line_wins_when_it_is_clear() {
        let mut g = graph(SQUARE, 10.0);
        let mut path = Path::EMPTY;
        assert!(g.shortest([0.0, 200.0], [900.0, 200.0], &mut path));
        assert_eq!(path.points(), &[[900.0, 200.0]]);
    }

    #[test]
    fn no_path_from_inside_a_zone_and_relaxed_start_near_one() {
        let mut g = graph(SQUARE, 30.0);
        let mut path = Path::EMPTY;
        assert!(!g.shortest([450.0, 0.0], [900.0, 0.0], &mut path));
        // 5 m south of the box, inside the 30 m margin, headed through it: still a path,
        // and no leg comes closer than the 5 m the vehicle already has.
        assert!(g.shortest([395.0, 0.0], [900.0, 0.0], &mut path));
        let mut at = [395.0, 0.0];
        for &p in path.points() {
            assert!(zones::clearance(at, p, &g.zones) >= 4.99);
            at = p;
        }
    }

    #[test]
    fn concave_zone_bends_only_at_convex_vertices() {
        // A U open to the north; going from inside the U's mouth... instead: from south of
        // the U to north of it, around the outside. Every bend must be on a ring.
        let u = r#"[{"polygon": [[0, 0], [0, 300], [300, 300], [300, 200], [100, 200], [100, 100], [300, 100], [300, 0]]}]"#;
        let mut g = graph(u, 20.0);
        let mut path = Path::EMPTY;
        assert!(g.shortest([-100.0, 150.0], [400.0, 150.0], &mut path));
        let mut at = [-100.0, 150.0];
        for &p in path.points() {
            assert!(zones::clearance(at, p, &g.zones) >= 20.0 - 1e-9);
            at = p;
        }
        // Into the U's mouth (north 200, east 150, between the arms) from the north.
        assert!(g.shortest([400.0, 150.0], [250.0, 150.0], &mut path));
        assert_eq!(path.points(), &[[250.0, 150.0]]);
    }

    const TWO: &str = r#"[{"polygon": [[300, -100], [300, 80], [420, 80], [420, -100]]},
                          {"polygon": [[600, -20], [650, 150], [760, 60]]}]"#;

    /// Shortest s → g over the same nodes by a plain Dijkstra written here, with s and g as
    /// nodes and every edge tested directly: an independent check of the precomputed
    /// Floyd–Warshall matrices and the endpoint composition.
    fn reference_length(g: &VisibilityGraph, s: Point, d: Point) -> f64 {
        let mut pts = vec![s, d];
        pts.extend_from_slice(&g.nodes);
        let n = pts.len();
        let m = g.margin_m;
        let edge = |i: usize, j: usize| -> Option<f64> {
            (zones::clearance(pts[i], pts[j], &g.zones) >= m)
                .then(|| zones::dist_ne(pts[i], pts[j]))
        };
        let mut dist = vec![f64::INFINITY; n];
        let mut done = vec![false; n];
        dist[0] = 0.0;
        for _ in 0..n {
            let Some(u) = (0..n)
                .filter(|&i| !done[i] && dist[i].is_finite())
                .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
            else {
                break;
            };
            done[u] = true;
            for v in 0..n {
                if !done[v] {
                    if let Some(w) = edge(u, v) {
                        dist[v] = dist[v].min(dist[u] + w);
                    }
                }
            }
        }
        dist[1]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// For endpoints clear of the margin: a path is found, ends at D, every leg keeps
        /// the margin, and its length equals the independent shortest path.
        #[test]
        fn paths_keep_the_margin_and_are_shortest(
            s in prop::array::uniform2(-300.0f64..1100.0),
            d in prop::array::uniform2(-300.0f64..1100.0),
        ) {
            let mut g = graph(TWO, 25.0);
            let m = 25.0;
            prop_assume!(g.zones.iter().all(|z| {
                point_polygon_distance(s, &z.polygon) >= m && point_polygon_distance(d, &z.polygon) >= m
            }));
            let mut path = Path::EMPTY;
            prop_assert!(g.shortest(s, d, &mut path));
            prop_assert_eq!(*path.points().last().unwrap(), d);
            let mut at = s;
            for &p in path.points() {
                prop_assert!(zones::clearance(at, p, &g.zones) >= m - 1e-9);
                at = p;
            }
            let l = path_length(s, &path);
            let r = reference_length(&g, s, d);
            prop_assert!((l - r).abs() < 1e-6 * (1.0 + r), "{} vs reference {}", l, r);
            prop_assert!(l >= zones::dist_ne(s, d) - 1e-9);
        }
    }
}
