//! Plane geometry of no-go zones (paper Sec. 4.2, deliberative avoidance): polygons in the
//! horizontal plane of {n}, points `[north, east]` in metres.
//!
//! A zone inflated by a margin m is the set of points within m of the polygon (its Minkowski
//! sum with a disk of radius m), so "a segment enters the inflated zone" is exactly
//! `segment_polygon_distance(a, b, poly) < m`: no offset polygon is built, which keeps
//! non-convex zones and sharp vertices exact. Every function here is pure, allocation-free
//! and total: degenerate input (zero-length segments, collinear overlaps, touching vertices)
//! gets a defined answer, and a polygon that [`polygon_error`] accepts is simple.

/// A point `[north, east]` in {n}, m.
pub type Point = [f64; 2];

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Euclidean distance, m.
pub fn dist(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Distance from `p` to the closed segment `a`–`b`, m (the distance to `a` when a = b).
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    if l2 == 0.0 {
        return dist(p, a);
    }
    let t = (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0);
    dist(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
}

/// Orientation of c relative to the directed line a→b: +1 left (counter-clockwise in the
/// (north, east) plane), −1 right, 0 collinear within a relative tolerance.
fn orient(a: Point, b: Point, c: Point) -> i8 {
    let ab = sub(b, a);
    let ac = sub(c, a);
    let x = cross(ab, ac);
    let scale = (dot(ab, ab) * dot(ac, ac)).sqrt();
    if x.abs() <= 1e-12 * scale {
        0
    } else if x > 0.0 {
        1
    } else {
        -1
    }
}

fn on_segment(p: Point, a: Point, b: Point) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Whether the closed segments a–b and c–d share a point (touching and collinear overlap
/// count).
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    // A proper crossing, or an endpoint lying on the other segment (touching, overlapping).
    (o1 * o2 < 0 && o3 * o4 < 0)
        || (o1 == 0 && on_segment(c, a, b))
        || (o2 == 0 && on_segment(d, a, b))
        || (o3 == 0 && on_segment(a, c, d))
        || (o4 == 0 && on_segment(b, c, d))
}

/// Distance between the closed segments a–b and c–d, m (0 when they intersect).
pub fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Edges of a polygon (closed: the last vertex joins the first).
pub fn edges(poly: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let n = poly.len();
    (0..n).map(move |i| (poly[i], poly[(i + 1) % n]))
}

/// Whether `p` is strictly inside the polygon (crossing number; a point on the boundary
/// may go either way, which [`point_polygon_distance`] makes irrelevant: it is 0 there).
pub fn point_in_polygon(p: Point, poly: &[Point]) -> bool {
    let mut inside = false;
    for (a, b) in edges(poly) {
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let n_at = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < n_at {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the polygon as a region, m: 0 inside or on the boundary.
pub fn point_polygon_distance(p: Point, poly: &[Point]) -> f64 {
    if point_in_polygon(p, poly) {
        return 0.0;
    }
    edges(poly)
        .map(|(a, b)| point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Distance from the closed segment a–b to the polygon as a region, m: 0 when the segment
/// crosses the boundary or lies inside. The segment enters the zone inflated by m exactly
/// when this is < m.
pub fn segment_polygon_distance(a: Point, b: Point, poly: &[Point]) -> f64 {
    if point_in_polygon(a, poly) || point_in_polygon(b, poly) {
        return 0.0;
    }
    edges(poly)
        .map(|(c, d)| segment_segment_distance(a, b, c, d))
        .fold(f64::INFINITY, f64::min)
}

/// Signed area, m²: positive when the vertices run counter-clockwise in the (north, east)
/// plane, i.e. clockwise seen from above on a chart with north up and east right.
pub fn signed_area(poly: &[Point]) -> f64 {
    0.5 * edges(poly).map(|(a, b)| cross(a, b)).sum::<f64>()
}

/// Why a polygon is not a usable zone. Vertex and edge indices are 0-based; edge `i` runs
/// from vertex `i` to vertex `i + 1` (mod n).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolygonError {
    /// Fewer than 3 vertices.
    TooFew { count: usize },
    /// A coordinate is NaN or infinite.
    NotFinite { vertex: usize, point: Point },
    /// Two consecutive vertices coincide (`next` is `vertex + 1` mod n).
    Repeated { vertex: usize, next: usize },
    /// Adjacent edges fold back onto each other.
    Overlap { edge: usize, other: usize },
    /// Non-adjacent edges meet: the polygon is not simple.
    Cross { edge: usize, other: usize },
    /// The vertices are collinear.
    ZeroArea,
}

impl PolygonError {
    /// The first vertex the error is about (an edge's start), `None` for the whole polygon.
    pub fn vertex(&self) -> Option<usize> {
        match *self {
            PolygonError::TooFew { .. } | PolygonError::ZeroArea => None,
            PolygonError::NotFinite { vertex, .. } | PolygonError::Repeated { vertex, .. } => {
                Some(vertex)
            }
            PolygonError::Overlap { edge, .. } | PolygonError::Cross { edge, .. } => Some(edge),
        }
    }
}

impl std::fmt::Display for PolygonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonError::TooFew { count } => {
                write!(f, "a polygon needs at least 3 vertices, not {count}")
            }
            PolygonError::NotFinite { vertex, point } => {
                write!(f, "vertex {vertex} is not finite: {point:?}")
            }
            PolygonError::Repeated { vertex, next } => {
                write!(f, "vertices {vertex} and {next} are the same point")
            }
            PolygonError::Overlap { edge, other } => write!(f, "edges {edge} and {other} overlap"),
            PolygonError::Cross { edge, other } => {
                write!(
                    f,
                    "edges {edge} and {other} cross: the polygon must be simple"
                )
            }
            PolygonError::ZeroArea => {
                write!(f, "the polygon has zero area (its vertices are collinear)")
            }
        }
    }
}

impl std::error::Error for PolygonError {}

/// Why `poly` is not a usable zone, or `None`: at least 3 vertices, all finite, no repeated
/// consecutive vertex, non-zero area and simple (no two non-adjacent edges meet, adjacent
/// edges meet only at their shared vertex).
pub fn polygon_error(poly: &[Point]) -> Option<PolygonError> {
    let n = poly.len();
    if n < 3 {
        return Some(PolygonError::TooFew { count: n });
    }
    if let Some(i) = poly
        .iter()
        .position(|p| !p[0].is_finite() || !p[1].is_finite())
    {
        return Some(PolygonError::NotFinite {
            vertex: i,
            point: poly[i],
        });
    }
    for i in 0..n {
        if poly[i] == poly[(i + 1) % n] {
            return Some(PolygonError::Repeated {
                vertex: i,
                next: (i + 1) % n,
            });
        }
    }
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        for j in (i + 1)..n {
            let (c, d) = (poly[j], poly[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // Adjacent edges share one vertex; they must not fold back onto each other.
                let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                if orient(p, shared, q) == 0 && dot(sub(p, shared), sub(q, shared)) > 0.0 {
                    return Some(PolygonError::Overlap { edge: i, other: j });
                }
            } else if segments_intersect(a, b, c, d) {
                return Some(PolygonError::Cross { edge: i, other: j });
            }
        }
    }
    let scale = poly
        .iter()
        .flat_map(|p| p.iter())
        .fold(1.0f64, |m, x| m.max(x.abs()));
    if signed_area(poly).abs() <= 1e-9 * scale * scale {
        return Some(PolygonError::ZeroArea);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const SQUARE: [Point; 4] = [[0.0, 0.0], [0.0, 10.0], [10.0, 10.0], [10.0, 0.0]];

    #[test]
    fn distances_on_hand_worked_numbers() {
        // (3, 4) to the origin segment of length 0: 5.
        assert_eq!(
            point_segment_distance([3.0, 4.0], [0.0, 0.0], [0.0, 0.0]),
            5.0
        );
        // Perpendicular foot inside the segment.
        assert_eq!(
            point_segment_distance([5.0, 3.0], [0.0, 0.0], [10.0, 0.0]),
            3.0
        );
        // Beyond the end: distance to the end point, hypot(3, 4) = 5.
        assert_eq!(
            point_segment_distance([13.0, 4.0], [0.0, 0.0], [10.0, 0.0]),
            5.0
        );
        // A segment passing 2 m north of the square's north edge (north = 10).
        let d = segment_polygon_distance([12.0, -5.0], [12.0, 15.0], &SQUARE);
        assert!((d - 2.0).abs() < 1e-12, "{d}");
        // Corner: the segment from (13, 14) to (20, 20) is nearest the corner (10, 10): 5.
        let d = segment_polygon_distance([13.0, 14.0], [20.0, 20.0], &SQUARE);
        assert!((d - 5.0).abs() < 1e-12, "{d}");
        assert_eq!(point_polygon_distance([5.0, 5.0], &SQUARE), 0.0);
        assert_eq!(point_polygon_distance([5.0, 13.0], &SQUARE), 3.0);
    }

    #[test]
    fn crossings_touches_and_containment() {
        // Straight through the middle.
        assert_eq!(
            segment_polygon_distance([-5.0, 5.0], [15.0, 5.0], &SQUARE),
            0.0
        );
        // Wholly inside: no edge crossed, still 0.
        assert_eq!(
            segment_polygon_distance([2.0, 2.0], [8.0, 8.0], &SQUARE),
            0.0
        );
        // Grazing a vertex and running along an edge.
        assert!(segments_intersect(
            [-1.0, -1.0],
            [1.0, 1.0],
            [0.0, 0.0],
            [0.0, 10.0]
        ));
        assert!(segments_intersect(
            [0.0, -5.0],
            [0.0, 5.0],
            [0.0, 0.0],
            [0.0, 10.0]
        ));
        // Collinear but disjoint.
        assert!(!segments_intersect(
            [0.0, 11.0],
            [0.0, 12.0],
            [0.0, 0.0],
            [0.0, 10.0]
        ));
        // Parallel, 1 m apart.
        assert!(!segments_intersect(
            [1.0, 0.0],
            [1.0, 10.0],
            [0.0, 0.0],
            [0.0, 10.0]
        ));
        assert_eq!(
            segment_segment_distance([1.0, 0.0], [1.0, 10.0], [0.0, 0.0], [0.0, 10.0]),
            1.0
        );
    }

    #[test]
    fn polygon_validation_names_the_problem() {
        assert!(polygon_error(&SQUARE).is_none());
        assert_eq!(
            polygon_error(&SQUARE[..2]),
            Some(PolygonError::TooFew { count: 2 })
        );
        let bowtie = [[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]];
        let e = polygon_error(&bowtie).unwrap();
        assert_eq!(e, PolygonError::Cross { edge: 0, other: 2 });
        assert!(e.to_string().contains("simple"));
        assert_eq!(e.vertex(), Some(0));
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert!(matches!(
            polygon_error(&line),
            Some(PolygonError::Overlap { .. })
        ));
        let nan = [[0.0, 0.0], [f64::NAN, 1.0], [2.0, 0.0]];
        let e = polygon_error(&nan).unwrap();
        assert!(matches!(e, PolygonError::NotFinite { vertex: 1, .. }));
        assert_eq!(e.vertex(), Some(1));
        let dup = [[0.0, 0.0], [0.0, 0.0], [2.0, 0.0], [1.0, 3.0]];
        assert_eq!(
            polygon_error(&dup),
            Some(PolygonError::Repeated { vertex: 0, next: 1 })
        );
        // A spike folding back along its own edge.
        let spike = [[0.0, 0.0], [10.0, 0.0], [5.0, 0.0], [5.0, 5.0]];
        assert!(polygon_error(&spike).is_some());
        // Non-convex but simple (an L).
        let l = [
            [0.0, 0.0],
            [0.0, 10.0],
            [5.0, 10.0],
            [5.0, 5.0],
            [10.0, 5.0],
            [10.0, 0.0],
        ];
        assert!(polygon_error(&l).is_none());
        // The notch of the L is outside it.
        assert!(!point_in_polygon([8.0, 8.0], &l));
        assert!(point_in_polygon([8.0, 2.0], &l));
    }

    proptest! {
        /// The segment distance is never more than the distance of either endpoint or of any
        /// sampled point of the segment, and 0 exactly when some sampled point is inside.
        #[test]
        fn segment_distance_bounds_sampled_points(
            a in prop::array::uniform2(-30.0f64..40.0),
            b in prop::array::uniform2(-30.0f64..40.0),
        ) {
            let d = segment_polygon_distance(a, b, &SQUARE);
            let mut sampled = f64::INFINITY;
            for k in 0..=200 {
                let t = k as f64 / 200.0;
                let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                sampled = sampled.min(point_polygon_distance(p, &SQUARE));
            }
            prop_assert!(d <= sampled + 1e-9);
            // Sampling at 1/200 of the length finds the minimum to within half a step.
            prop_assert!(sampled - d <= dist(a, b) / 200.0 + 1e-9);
        }

        /// Segment intersection is symmetric and agrees with the distance being 0.
        #[test]
        fn intersection_is_symmetric(
            a in prop::array::uniform2(-10.0f64..10.0), b in prop::array::uniform2(-10.0f64..10.0),
            c in prop::array::uniform2(-10.0f64..10.0), d in prop::array::uniform2(-10.0f64..10.0),
        ) {
            let x = segments_intersect(a, b, c, d);
            prop_assert_eq!(x, segments_intersect(c, d, a, b));
            prop_assert_eq!(x, segments_intersect(b, a, d, c));
            if !x {
                prop_assert!(segment_segment_distance(a, b, c, d) > 0.0);
            }
        }

        /// Inside test against an independent reference for convex polygons: inside a
        /// counter-clockwise convex polygon is left of every edge.
        #[test]
        fn inside_agrees_with_half_planes(p in prop::array::uniform2(-5.0f64..15.0)) {
            let ccw = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
            let left_of_all = edges(&ccw).all(|(a, b)| cross(sub(b, a), sub(p, a)) > 1e-9);
            let right_of_some = edges(&ccw).any(|(a, b)| cross(sub(b, a), sub(p, a)) < -1e-9);
            if left_of_all {
                prop_assert!(point_in_polygon(p, &ccw));
            }
            if right_of_some {
                prop_assert!(!point_in_polygon(p, &ccw));
            }
        }
    }
}
