//! Geodetic (WGS-84 latitude, longitude, depth) ⇄ local NED on the plane tangent to the
//! ellipsoid at the mission origin.
//!
//! Method: exact. A point is taken to ECEF (Earth-centred, Earth-fixed) from its geodetic
//! coordinates at height −depth, and the ECEF offset from the origin is rotated into the
//! origin's north-east-up axes; north and east are that projection onto the tangent plane.
//! The third coordinate is NOT the tangent plane's down axis (which drops ≈ 196 m below the
//! sea surface 50 km away) but the depth itself, so that depth keeps its meaning everywhere.
//! The inverse solves for the latitude and longitude whose projection is (north, east) by
//! Newton iteration on that exact forward map, to 1 mm.
//!
//! Accuracy against the surface geodesic: the projection shortens a horizontal distance s by
//! about s³/(6R²), 0.5 m at 50 km; bearings are exact to first order. So (north, east) are
//! within 1 m of the geodesic distance and azimuth from the origin out to 50 km (tested
//! against an independent Vincenty inverse).

/// WGS-84 semi-major axis a, m.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 flattening f.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// The largest |latitude| of a mission origin, degrees: ±89°. Towards the pole the tangent
/// plane's east axis turns ever faster with longitude and is undefined at ±90°, so the
/// origin stays one degree (≈ 111 km) short of it. The mission format's range for
/// `origin.lat` (its parser, its schema, REFERENCE.md) and the simulator's check both use
/// this one value.
pub const MAX_ORIGIN_LAT_DEG: f64 = 89.0;

/// A geodetic position, degrees (WGS-84).
#[derive(
    Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(deny_unknown_fields)]
pub struct GeoPoint {
    pub lat_deg: f64,
    pub lon_deg: f64,
}

/// ECEF of geodetic (φ, λ, h): [(N+h)cosφcosλ, (N+h)cosφsinλ, (N(1−e²)+h)sinφ],
/// N = a/√(1 − e² sin²φ).
pub fn geodetic_to_ecef(lat_rad: f64, lon_rad: f64, h: f64) -> [f64; 3] {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    let n = WGS84_A / (1.0 - e2 * sp * sp).sqrt();
    [
        (n + h) * cp * cl,
        (n + h) * cp * sl,
        (n * (1.0 - e2) + h) * sp,
    ]
}

/// The local tangent plane at a mission origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentPlane {
    pub origin: GeoPoint,
    ecef0: [f64; 3],
    sin_lat: f64,
    cos_lat: f64,
    sin_lon: f64,
    cos_lon: f64,
    /// Meridian and prime-vertical radii at the origin, m (for the Newton step).
    m_radius: f64,
    n_radius: f64,
}

impl TangentPlane {
    pub fn new(origin: GeoPoint) -> TangentPlane {
        let (lat, lon) = (origin.lat_deg.to_radians(), origin.lon_deg.to_radians());
        let e2 = WGS84_F * (2.0 - WGS84_F);
        let (sin_lat, cos_lat) = lat.sin_cos();
        let (sin_lon, cos_lon) = lon.sin_cos();
        let w = (1.0 - e2 * sin_lat * sin_lat).sqrt();
        TangentPlane {
            origin,
            ecef0: geodetic_to_ecef(lat, lon, 0.0),
            sin_lat,
            cos_lat,
            sin_lon,
            cos_lon,
            m_radius: WGS84_A * (1.0 - e2) / (w * w * w),
            n_radius: WGS84_A / w,
        }
    }

    /// (north, east) m of a geodetic point at the sea surface, projected on the plane.
    fn project(&self, lat_rad: f64, lon_rad: f64) -> [f64; 2] {
        let p = geodetic_to_ecef(lat_rad, lon_rad, 0.0);
        let d = [
            p[0] - self.ecef0[0],
            p[1] - self.ecef0[1],
            p[2] - self.ecef0[2],
        ];
        let east = -self.sin_lon * d[0] + self.cos_lon * d[1];
        let north = -self.sin_lat * self.cos_lon * d[0] - self.sin_lat * self.sin_lon * d[1]
            + self.cos_lat * d[2];
        [north, east]
    }

    /// Geodetic → [north m, east m, depth m].
    pub fn to_ned(&self, lat_deg: f64, lon_deg: f64, depth_m: f64) -> [f64; 3] {
        let [n, e] = self.project(lat_deg.to_radians(), lon_deg.to_radians());
        [n, e, depth_m]
    }

    /// [north, east, depth] → (lat_deg, lon_deg, depth_m). Newton iteration on `project`
    /// with the origin's radii as the Jacobian; converges to < 1 mm in a few steps within
    /// hundreds of km. Non-finite input gives non-finite output.
    pub fn to_geodetic(&self, ned: [f64; 3]) -> (f64, f64, f64) {
        let lat0 = self.origin.lat_deg.to_radians();
        let lon0 = self.origin.lon_deg.to_radians();
        let mut lat = lat0 + ned[0] / self.m_radius;
        let mut lon = lon0 + ned[1] / (self.n_radius * self.cos_lat.max(1e-9));
        for _ in 0..8 {
            let [n, e] = self.project(lat, lon);
            let (dn, de) = (ned[0] - n, ned[1] - e);
            lat += dn / self.m_radius;
            lon += de / (self.n_radius * lat.cos().max(1e-9));
            if dn.abs() < 1e-4 && de.abs() < 1e-4 {
                break;
            }
        }
        (lat.to_degrees(), lon.to_degrees(), ned[2])
    }
}

#[cfg(test)]
#[path = "geodesy_tests.rs"]
mod tests;
