//! Track geometry on the horizontal plane of {n} (North-East), shared by the LOS modes.

use seahelm_gnc::angle::wrap_pi;

/// Tracks shorter than this are treated as a single point (S = D), m.
pub const MIN_TRACK_LENGTH_M: f64 = 1e-6;

/// Where the vehicle is relative to the track S→D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackError {
    /// Path-tangential angle π_p = atan2(D_e − S_e, D_n − S_n), rad from North, in (−π, π].
    pub path_angle_rad: f64,
    /// Along-track distance from S towards D, m: (p − S)·t̂.
    pub along_track_m: f64,
    /// Track length ‖D − S‖, m.
    pub length_m: f64,
    /// Cross-track error y_e = −(p_n − S_n) sin π_p + (p_e − S_e) cos π_p, m: positive when the
    /// vehicle is to starboard (right) of the track looking from S to D.
    pub cross_track_m: f64,
}

/// Along- and cross-track errors of `p` for the track `s` → `d` (all [north, east] in {n},
/// m); `None` when S = D, where neither is defined.
pub fn track_error(s: [f64; 2], d: [f64; 2], p: [f64; 2]) -> Option<TrackError> {
    let (dn, de) = (d[0] - s[0], d[1] - s[1]);
    let length_m = dn.hypot(de);
    if length_m < MIN_TRACK_LENGTH_M {
        return None;
    }
    let pi_p = de.atan2(dn);
    let (sin, cos) = pi_p.sin_cos();
    let (xn, xe) = (p[0] - s[0], p[1] - s[1]);
    Some(TrackError {
        path_angle_rad: pi_p,
        along_track_m: xn * cos + xe * sin,
        length_m,
        cross_track_m: -xn * sin + xe * cos,
    })
}

/// Bounds how fast the heading demand may turn: at most `max_rate_radps · dt` per call, taking
/// the short way round. Keeps its last output across track changes — bounding the heading
/// step at a waypoint switch is what it is for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingLimiter {
    pub max_rate_radps: f64,
    last: Option<f64>,
}

impl HeadingLimiter {
    pub fn new(max_rate_radps: f64) -> HeadingLimiter {
        HeadingLimiter {
            max_rate_radps,
            last: None,
        }
    }

    /// The demand to output this tick, moving from the last output towards `target` (both
    /// rad). On the first call it starts from `start` (the vehicle's heading), so that even
    /// the first demand is no step away from where the vehicle points.
    pub fn step(&mut self, target: f64, start: f64, dt_s: f64) -> f64 {
        let from = self.last.unwrap_or(start);
        let max = self.max_rate_radps * dt_s;
        let out = wrap_pi(from + wrap_pi(target - from).clamp(-max, max));
        self.last = Some(out);
        out
    }

    /// The last output, if any.
    pub fn last(&self) -> Option<f64> {
        self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn cross_track_is_positive_to_starboard() {
        // Track due East (π_p = 90°): a vehicle south of it is on its right.
        let e = track_error([0.0, 0.0], [0.0, 100.0], [-3.0, 40.0]).unwrap();
        assert!((e.path_angle_rad - PI / 2.0).abs() < 1e-15);
        assert!((e.cross_track_m - 3.0).abs() < 1e-12);
        assert!((e.along_track_m - 40.0).abs() < 1e-12);
        assert!(track_error([5.0, 5.0], [5.0, 5.0], [0.0, 0.0]).is_none());
    }

    #[test]
    fn the_limiter_turns_the_short_way_across_the_wrap() {
        // From 170° to −170° is 20° to starboard through 180°, not 340° to port.
        let mut l = HeadingLimiter::new(10f64.to_radians());
        let a = l.step((-170f64).to_radians(), 170f64.to_radians(), 1.0);
        assert!((a - PI).abs() < 1e-12, "{}", a.to_degrees());
        let b = l.step((-170f64).to_radians(), 0.0, 1.0);
        assert!((b - (-170f64).to_radians()).abs() < 1e-12);
    }
}
