//! Geodesy checked against two independent computations: the WGS-84 ECEF→ENU rotation as
//! written in textbooks, and Vincenty's inverse geodesic on the ellipsoid.
use super::*;
use approx::assert_relative_eq;

/// Vincenty (1975) inverse: distance (m) and initial azimuth (rad from north) between two
/// points on the WGS-84 ellipsoid.
fn vincenty(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> (f64, f64) {
    let (a, f) = (WGS84_A, WGS84_F);
    let b = a * (1.0 - f);
    let u1 = ((1.0 - f) * lat1.to_radians().tan()).atan();
    let u2 = ((1.0 - f) * lat2.to_radians().tan()).atan();
    let l = (lon2 - lon1).to_radians();
    let mut lam = l;
    let (mut sin_s, mut cos_s, mut sigma, mut cos2a, mut cos2sm) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..200 {
        let (sl, cl) = lam.sin_cos();
        sin_s = ((u2.cos() * sl).powi(2)
            + (u1.cos() * u2.sin() - u1.sin() * u2.cos() * cl).powi(2))
        .sqrt();
        cos_s = u1.sin() * u2.sin() + u1.cos() * u2.cos() * cl;
        sigma = sin_s.atan2(cos_s);
        let sin_a = u1.cos() * u2.cos() * sl / sin_s;
        cos2a = 1.0 - sin_a * sin_a;
        // on the equator cos²α = 0 and the term vanishes
        cos2sm = if cos2a.abs() < 1e-15 {
            0.0
        } else {
            cos_s - 2.0 * u1.sin() * u2.sin() / cos2a
        };
        let c = f / 16.0 * cos2a * (4.0 + f * (4.0 - 3.0 * cos2a));
        let prev = lam;
        lam = l
            + (1.0 - c)
                * f
                * sin_a
                * (sigma + c * sin_s * (cos2sm + c * cos_s * (-1.0 + 2.0 * cos2sm * cos2sm)));
        if (lam - prev).abs() < 1e-13 {
            break;
        }
    }
    let u_sq = cos2a * (a * a - b * b) / (b * b);
    let aa = 1.0 + u_sq / 16384.0 * (4096.0 + u_sq * (-768.0 + u_sq * (320.0 - 175.0 * u_sq)));
    let bb = u_sq / 1024.0 * (256.0 + u_sq * (-128.0 + u_sq * (74.0 - 47.0 * u_sq)));
    let ds = bb
        * sin_s
        * (cos2sm
            + bb / 4.0
                * (cos_s * (-1.0 + 2.0 * cos2sm * cos2sm)
                    - bb / 6.0
                        * cos2sm
                        * (-3.0 + 4.0 * sin_s * sin_s)
                        * (-3.0 + 4.0 * cos2sm * cos2sm)));
    let s = b * aa * (sigma - ds);
    let (sl, cl) = lam.sin_cos();
    let az = (u2.cos() * sl).atan2(u1.cos() * u2.sin() - u1.sin() * u2.cos() * cl);
    (s, az)
}

/// A point roughly s metres from (lat, lon) towards azimuth az (local radii, one step):
/// only a way to place test points about 50 km out; the comparison uses Vincenty's exact
/// distance and azimuth to wherever the point lands.
fn roughly(lat: f64, lon: f64, s: f64, az: f64) -> (f64, f64) {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let p = lat.to_radians();
    let w = (1.0 - e2 * p.sin().powi(2)).sqrt();
    let m = WGS84_A * (1.0 - e2) / w.powi(3);
    let n = WGS84_A / w;
    (
        lat + (s * az.cos() / m).to_degrees(),
        lon + (s * az.sin() / (n * p.cos())).to_degrees(),
    )
}

#[test]
fn tangent_plane_agrees_with_a_textbook_ecef_to_enu_rotation() {
    let origin = GeoPoint {
        lat_deg: 50.5,
        lon_deg: -4.0,
    };
    let plane = TangentPlane::new(origin);
    let (lat0, lon0) = (origin.lat_deg.to_radians(), origin.lon_deg.to_radians());
    let p0 = geodetic_to_ecef(lat0, lon0, 0.0);
    for (dlat, dlon) in [(0.3, 0.0), (0.0, 0.4), (-0.25, 0.3), (0.1, -0.6)] {
        let (lat, lon) = (origin.lat_deg + dlat, origin.lon_deg + dlon);
        let p = geodetic_to_ecef(lat.to_radians(), lon.to_radians(), 0.0);
        let d = nalgebra::Vector3::new(p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]);
        // R_enu = [−sinλ cosλ 0; −sinφcosλ −sinφsinλ cosφ; cosφcosλ cosφsinλ sinφ]
        let r = nalgebra::Matrix3::new(
            -lon0.sin(),
            lon0.cos(),
            0.0,
            -lat0.sin() * lon0.cos(),
            -lat0.sin() * lon0.sin(),
            lat0.cos(),
            lat0.cos() * lon0.cos(),
            lat0.cos() * lon0.sin(),
            lat0.sin(),
        );
        let enu = r * d;
        let ned = plane.to_ned(lat, lon, 12.0);
        assert_relative_eq!(ned[0], enu[1], epsilon = 1e-6);
        assert_relative_eq!(ned[1], enu[0], epsilon = 1e-6);
        assert_eq!(ned[2], 12.0, "depth is kept, not the tangent plane's drop");
    }
}

#[test]
fn within_50_km_north_east_match_the_geodesic_to_1_m() {
    for origin in [
        GeoPoint {
            lat_deg: 50.5,
            lon_deg: -4.0,
        },
        GeoPoint {
            lat_deg: -70.0,
            lon_deg: 100.0,
        },
        GeoPoint {
            lat_deg: 0.0,
            lon_deg: 0.0,
        },
    ] {
        let plane = TangentPlane::new(origin);
        for az_deg in [0.0f64, 37.0, 90.0, 145.0, 200.0, 271.0, 333.0] {
            let az = az_deg.to_radians();
            let (lat, lon) = roughly(origin.lat_deg, origin.lon_deg, 50_000.0, az);
            let (s, a) = vincenty(origin.lat_deg, origin.lon_deg, lat, lon);
            assert!(s > 49_000.0 && s < 51_000.0, "{origin:?} az {az_deg}: {s}");
            let ned = plane.to_ned(lat, lon, 0.0);
            let (gn, ge) = (s * a.cos(), s * a.sin());
            let err = ((ned[0] - gn).powi(2) + (ned[1] - ge).powi(2)).sqrt();
            assert!(err < 1.0, "origin {origin:?} az {az_deg}: {err} m");
        }
    }
}

#[test]
fn geodetic_round_trip_is_exact_to_a_millimetre() {
    let plane = TangentPlane::new(GeoPoint {
        lat_deg: 50.5,
        lon_deg: -4.0,
    });
    for ned in [
        [0.0, 0.0, 5.0],
        [49_000.0, -3_000.0, 100.0],
        [-20_000.0, 45_000.0, 0.0],
        [123.4, 567.8, 1500.0],
    ] {
        let (lat, lon, d) = plane.to_geodetic(ned);
        let back = plane.to_ned(lat, lon, d);
        for i in 0..3 {
            assert!((back[i] - ned[i]).abs() < 1e-3, "{ned:?} → {back:?}");
        }
    }
    let (lat, lon, _) = plane.to_geodetic([f64::NAN, 0.0, 0.0]);
    assert!(lat.is_nan() || lon.is_nan());
}
