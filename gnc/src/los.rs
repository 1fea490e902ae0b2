//! Line-of-sight heading (11) and the strafe velocity generator (12).
//!
//! Angles in rad from North towards East (NED yaw), positions [north, east] in m.

use nalgebra::Vector2;

/// Below this distance to the target, m, the direction to it is undefined.
pub const MIN_LOS_DISTANCE_M: f64 = 1e-6;

/// Heading demand of (11): ψ_d = atan2(e_PT, n_PT), the bearing from the vehicle P to the
/// target T, in (−π, π]. When P is on T (closer than [`MIN_LOS_DISTANCE_M`]) the bearing is
/// undefined and `current_heading` is held instead of turning to North (atan2(0, 0) = 0).
pub fn los_heading(p: &Vector2<f64>, target: &Vector2<f64>, current_heading: f64) -> f64 {
    let pt = target - p;
    if pt.norm() < MIN_LOS_DISTANCE_M {
        current_heading
    } else {
        pt[1].atan2(pt[0])
    }
}

/// Strafe velocity generator of (12), for a levelled vehicle: the course γ (angle of the
/// desired velocity from North) and cruise speed s_cr, m/s, split into body surge and sway,
///
/// ```text
/// u_d = s_cr·cos(γ − ψ̂),   v_d = s_cr·sin(γ − ψ̂)
/// ```
///
/// v_d > 0 is to starboard (SNAME). Returns (u_d, v_d) in m/s.
pub fn strafe_velocity(gamma: f64, heading: f64, cruise_speed: f64) -> (f64, f64) {
    let (s, c) = (gamma - heading).sin_cos();
    (cruise_speed * c, cruise_speed * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn eq11_bearing_on_worked_numbers() {
        // P = (20, 5), T = (70, 0): p_PT = (50, −5), ψ_d = atan2(−5, 50) = −0.0996687 rad.
        let h = los_heading(&Vector2::new(20.0, 5.0), &Vector2::new(70.0, 0.0), 1.0);
        assert_relative_eq!(h, -0.099_668_7, epsilon = 1e-7);
        // Due south: atan2(0, −1) = π (inside (−π, π]).
        let h = los_heading(&Vector2::zeros(), &Vector2::new(-10.0, 0.0), 0.0);
        assert_relative_eq!(h, std::f64::consts::PI);
        // On the target: hold the current heading.
        assert_eq!(
            los_heading(&Vector2::new(3.0, 4.0), &Vector2::new(3.0, 4.0), 0.7),
            0.7
        );
    }

    #[test]
    fn eq12_strafe_split_on_worked_numbers() {
        // γ = 30°, ψ̂ = −60°: γ − ψ̂ = 90° → pure sway to starboard, u = 0, v = s_cr = 1.
        let (u, v) = strafe_velocity(30f64.to_radians(), -60f64.to_radians(), 1.0);
        assert_relative_eq!(u, 0.0, epsilon = 1e-12);
        assert_relative_eq!(v, 1.0, epsilon = 1e-12);
        // γ = 0 (north), ψ̂ = 45° (facing NE), s_cr = 2: north is 45° to port:
        // u = 2·cos(−45°) = √2 = 1.4142136, v = 2·sin(−45°) = −√2.
        let (u, v) = strafe_velocity(0.0, 45f64.to_radians(), 2.0);
        assert_relative_eq!(u, std::f64::consts::SQRT_2, epsilon = 1e-12);
        assert_relative_eq!(v, -std::f64::consts::SQRT_2, epsilon = 1e-12);
    }
}
