//! Geodetic ⇄ local {n} for positions written as lat/lon, on the tangent plane at the mission
//! origin. The conversion is the workspace's one convention, the exact WGS-84 projection of
//! [`seahelm_common::geodesy::TangentPlane`] (ECEF offset rotated into the origin's
//! north-east axes), so a waypoint lands where navigation's estimate says it is: the two agree
//! to well under a millimetre at any distance the mission format accepts.

use seahelm_common::geodesy::{GeoPoint, TangentPlane};

/// The tangent plane at a mission origin, as the mission format uses it.
#[derive(Debug, Clone, Copy)]
pub struct Tangent {
    plane: TangentPlane,
}

impl Tangent {
    /// Origin latitude and longitude in degrees (WGS-84).
    pub fn new(lat0_deg: f64, lon0_deg: f64) -> Self {
        Tangent {
            plane: TangentPlane::new(GeoPoint {
                lat_deg: lat0_deg,
                lon_deg: lon0_deg,
            }),
        }
    }

    /// [north, east] in metres of a sea-surface point given in degrees.
    pub fn to_ne(&self, lat_deg: f64, lon_deg: f64) -> [f64; 2] {
        let [n, e, _] = self.plane.to_ned(lat_deg, lon_deg, 0.0);
        [n, e]
    }

    /// (lat, lon) in degrees of the point at [north, east] metres: the inverse of [`to_ne`].
    ///
    /// [`to_ne`]: Tangent::to_ne
    pub fn to_lat_lon(&self, ne: [f64; 2]) -> (f64, f64) {
        let (lat, lon, _) = self.plane.to_geodetic([ne[0], ne[1], 0.0]);
        (lat, lon)
    }

    /// The common tangent plane this is a view of.
    pub fn plane(&self) -> &TangentPlane {
        &self.plane
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_arc_minute_of_latitude_is_about_a_nautical_mile() {
        // The meridian arc from 45° to 45° 1′ is ∫M dφ = 1852.1990 m (M = a(1 − e²)/
        // (1 − e² sin²φ)^{3/2}, 6 367 382 m at 45°, integrated numerically). Its projection
        // on the tangent plane is shorter by ≈ s³/(6R²) = 2.6e-5 m: 1852.19898 m.
        let t = Tangent::new(45.0, 0.0);
        let ne = t.to_ne(45.0 + 1.0 / 60.0, 0.0);
        assert!((ne[0] - 1852.19898).abs() < 1e-4, "{ne:?}");
        assert!(ne[1].abs() < 1e-9);
    }

    #[test]
    fn east_shrinks_with_cos_latitude() {
        // At 60° the parallel's radius is r = N·cos60° = 6 394 209.17 · 0.5 m. One degree east
        // along it projects on the plane to r·sin(1°) = 55 797.17 m east, and the parallel's
        // curve towards the pole shows as r·sin60°·(1 − cos1°) = 421.70 m north.
        let t = Tangent::new(60.0, 10.0);
        let ne = t.to_ne(60.0, 11.0);
        let r = 6_394_209.17 * 0.5;
        let one = 1f64.to_radians();
        assert!((ne[1] - r * one.sin()).abs() < 0.01, "{ne:?}");
        assert!((ne[0] - r * 60f64.to_radians().sin() * (1.0 - one.cos())).abs() < 0.01);
    }

    /// The mission's conversion and navigation's are one convention: a lat/lon waypoint
    /// 10 km N + 10 km E and one 50 km E of the origin land at the same NED point under both
    /// (the small-area formula used before disagreed by ≈ 21 m and ≈ 234 m there), and the
    /// round trip through lat/lon returns the point.
    #[test]
    fn mission_and_navigation_agree_on_waypoints_10_km_ne_and_50_km_e() {
        let origin = GeoPoint {
            lat_deg: 50.5,
            lon_deg: -4.0,
        };
        let mission = Tangent::new(origin.lat_deg, origin.lon_deg);
        // Navigation's own plane, built from the origin as the navigation crate builds it.
        let navigation = TangentPlane::new(origin);
        for target in [[10_000.0, 10_000.0], [0.0, 50_000.0]] {
            let (lat, lon, _) = navigation.to_geodetic([target[0], target[1], 0.0]);
            let from_mission = mission.to_ne(lat, lon);
            let from_navigation = navigation.to_ned(lat, lon, 0.0);
            for k in 0..2 {
                assert!(
                    (from_mission[k] - from_navigation[k]).abs() < 1e-3,
                    "{target:?}: mission {from_mission:?}, navigation {from_navigation:?}"
                );
                assert!(
                    (from_mission[k] - target[k]).abs() < 1e-3,
                    "{from_mission:?}"
                );
            }
            let (lat2, lon2) = mission.to_lat_lon(from_mission);
            assert!((lat2 - lat).abs() < 1e-9, "{lat2} vs {lat}");
            assert!((lon2 - lon).abs() < 1e-9, "{lon2} vs {lon}");
        }
    }
}
