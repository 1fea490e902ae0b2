//! Geodetic ⇄ local {n} on the tangent plane at the mission origin, for positions written as
//! lat/lon. Small-area approximation: north = M·Δφ, east = N·cos φ₀·Δλ with the WGS-84 meridian
//! (M) and prime-vertical (N) radii of curvature at the origin; the error is below 0.1 % within
//! 50 km, far inside the acceptance radius of a waypoint.

const A: f64 = 6_378_137.0;
const E2: f64 = 6.694_379_990_14e-3;

#[derive(Debug, Clone, Copy)]
pub struct Tangent {
    lat0: f64,
    lon0: f64,
    m: f64,
    n_cos: f64,
}

impl Tangent {
    /// Origin latitude and longitude in degrees.
    pub fn new(lat0_deg: f64, lon0_deg: f64) -> Self {
        let phi = lat0_deg.to_radians();
        let s2 = phi.sin().powi(2);
        let w = (1.0 - E2 * s2).sqrt();
        Tangent {
            lat0: lat0_deg,
            lon0: lon0_deg,
            m: A * (1.0 - E2) / (w * w * w),
            n_cos: A / w * phi.cos(),
        }
    }

    /// [north, east] in metres of a point given in degrees.
    pub fn to_ne(&self, lat_deg: f64, lon_deg: f64) -> [f64; 2] {
        let mut dlon = lon_deg - self.lon0;
        if dlon > 180.0 {
            dlon -= 360.0;
        } else if dlon < -180.0 {
            dlon += 360.0;
        }
        [
            self.m * (lat_deg - self.lat0).to_radians(),
            self.n_cos * dlon.to_radians(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_arc_minute_of_latitude_is_about_a_nautical_mile() {
        // At 45° the meridian arc is 1852.2 m per minute (M = 6 367 381 m there).
        let t = Tangent::new(45.0, 0.0);
        let ne = t.to_ne(45.0 + 1.0 / 60.0, 0.0);
        assert!((ne[0] - 1852.25).abs() < 1.0, "{ne:?}");
        assert!(ne[1].abs() < 1e-9);
    }

    #[test]
    fn east_shrinks_with_cos_latitude() {
        // At 60° one degree of longitude is N·cos60°·π/180 = 6 394 209·0.5·0.017453 = 55 800 m.
        let t = Tangent::new(60.0, 10.0);
        let ne = t.to_ne(60.0, 11.0);
        assert!((ne[1] - 55_800.0).abs() < 20.0, "{ne:?}");
    }
}
