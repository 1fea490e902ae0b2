//! `inside_polygon`: SUCCESS when the vehicle's horizontal position (north, east in {n}) is
//! inside the polygon, by the even–odd ray-casting rule. Points exactly on an edge may fall
//! either way.

use super::status;
use crate::{HelmInputs, Status};
use seahelm_gnc::zones::point_in_polygon;

pub(crate) fn check(inp: &HelmInputs, poly: &[[f64; 2]]) -> Status {
    // The one even–odd test, shared with the zone geometry.
    status(point_in_polygon(inp.nav.ne_m(), poly))
}

#[cfg(test)]
mod tests {
    use seahelm_gnc::zones::point_in_polygon;

    fn contains(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
        point_in_polygon(p, poly)
    }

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
