//! `inside_polygon`: SUCCESS when the vehicle's horizontal position (north, east in {n}) is
//! inside the polygon, by the even–odd ray-casting rule. Points exactly on an edge may fall
//! either way.

use super::status;
use crate::{HelmInputs, Status};

/// Even–odd test of `p` against the closed polygon `poly` (vertices [north, east], m).
pub fn contains(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

pub(crate) fn check(inp: &HelmInputs, poly: &[[f64; 2]]) -> Status {
    status(contains(poly, inp.nav.ne_m()))
}

#[cfg(test)]
mod tests {
    use super::contains;

    #[test]
    fn square_and_concave_polygon() {
        let sq = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        assert!(contains(&sq, [5.0, 5.0]));
        assert!(!contains(&sq, [15.0, 5.0]));
        assert!(!contains(&sq, [-0.1, 5.0]));
        // An L shape: the notch at north 5..10, east 5..10 is outside.
        let l = [
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 5.0],
            [5.0, 5.0],
            [5.0, 10.0],
            [0.0, 10.0],
        ];
        assert!(contains(&l, [2.0, 8.0]));
        assert!(contains(&l, [8.0, 2.0]));
        assert!(!contains(&l, [8.0, 8.0]));
    }
}
