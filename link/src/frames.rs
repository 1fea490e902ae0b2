//! ROS's frames against Seahelm's, converted here once, at the link.
//!
//! - World: ROS uses ENU (x East, y North, z Up; REP 103); Seahelm uses NED (x North, y East,
//!   z Down). `p_enu = (e, n, −d)`.
//! - Body: ROS uses FLU (x Forward, y Left, z Up; REP 103 `base_link`); Seahelm uses SNAME's
//!   FRD (x Forward, y Starboard, z Down). `v_flu = (u, −v, −w)`, and the same for body rates:
//!   `ω_flu = (p, −q, −r)`.
//! - Attitude: Seahelm's ZYX Euler angles (φ, θ, ψ) give R_ned←frd (Fossen's R(Θ)); ROS's
//!   quaternion is q_enu←flu. Then R_enu←flu = A · R_ned←frd · B with A = R_enu←ned (swap x and
//!   y, negate z) and B = R_frd←flu = diag(1, −1, −1). In Euler angles this is roll φ, pitch −θ,
//!   yaw π/2 − ψ: a vehicle heading 090° (East) has ROS yaw 0; a nose-up pitch (θ > 0) is a
//!   negative ROS pitch.
//!
//! Every conversion is a pure function of its arguments. Signs and swaps are exact in floating
//! point; the attitude goes through trigonometric functions and is exact to rounding only.

/// A position or world-frame vector, NED → ENU.
pub fn ned_to_enu(v: [f64; 3]) -> [f64; 3] {
    [v[1], v[0], -v[2]]
}

/// A position or world-frame vector, ENU → NED.
pub fn enu_to_ned(v: [f64; 3]) -> [f64; 3] {
    [v[1], v[0], -v[2]]
}

/// A body-frame vector (velocity, rate, force), FRD → FLU; its own inverse.
pub fn frd_to_flu(v: [f64; 3]) -> [f64; 3] {
    [v[0], -v[1], -v[2]]
}

/// A body-frame vector, FLU → FRD.
pub fn flu_to_frd(v: [f64; 3]) -> [f64; 3] {
    frd_to_flu(v)
}

/// A quaternion in ROS's field order [x, y, z, w].
pub type Quaternion = [f64; 4];

/// Hamilton product a ⊗ b, [x, y, z, w].
fn mul(a: Quaternion, b: Quaternion) -> Quaternion {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

fn conj(q: Quaternion) -> Quaternion {
    [-q[0], -q[1], -q[2], q[3]]
}

/// R_enu←ned: a half turn about the axis (1, 1, 0)/√2 (it swaps x and y and negates z).
const ENU_FROM_NED: Quaternion = [
    std::f64::consts::FRAC_1_SQRT_2,
    std::f64::consts::FRAC_1_SQRT_2,
    0.0,
    0.0,
];

/// R_frd←flu: a half turn about x.
const FRD_FROM_FLU: Quaternion = [1.0, 0.0, 0.0, 0.0];

/// q_ned←frd of ZYX Euler angles [φ, θ, ψ], rad (Fossen's R(Θ) = Rz(ψ) Ry(θ) Rx(φ)).
pub fn quaternion_ned_frd(euler_rad: [f64; 3]) -> Quaternion {
    let (sr, cr) = (0.5 * euler_rad[0]).sin_cos();
    let (sp, cp) = (0.5 * euler_rad[1]).sin_cos();
    let (sy, cy) = (0.5 * euler_rad[2]).sin_cos();
    [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
}

/// ZYX Euler angles [φ, θ, ψ], rad, of a unit quaternion q_ned←frd; ψ and φ in (−π, π],
/// θ in [−π/2, π/2].
pub fn euler_of_quaternion_ned_frd(q: Quaternion) -> [f64; 3] {
    let [x, y, z, w] = q;
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    [roll, pitch, yaw]
}

/// Seahelm's attitude (ZYX Euler of the FRD body in NED, rad) as ROS's orientation
/// (quaternion of the FLU body in ENU, [x, y, z, w], w ≥ 0).
pub fn orientation_to_ros(euler_ned_frd_rad: [f64; 3]) -> Quaternion {
    let q = mul(
        mul(ENU_FROM_NED, quaternion_ned_frd(euler_ned_frd_rad)),
        FRD_FROM_FLU,
    );
    if q[3] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// ROS's orientation (quaternion of the FLU body in ENU, [x, y, z, w]) as Seahelm's ZYX Euler
/// angles of the FRD body in NED, rad; `None` unless the quaternion is finite and of unit norm
/// within 1e-3 (anything else is not an orientation). It is normalised before it is converted.
pub fn orientation_from_ros(q_enu_flu: Quaternion) -> Option<[f64; 3]> {
    let n2: f64 = q_enu_flu.iter().map(|c| c * c).sum();
    if !n2.is_finite() || (n2.sqrt() - 1.0).abs() > 1e-3 {
        return None;
    }
    let n = n2.sqrt();
    let q = q_enu_flu.map(|c| c / n);
    let q_ned_frd = mul(mul(conj(ENU_FROM_NED), q), conj(FRD_FROM_FLU));
    Some(euler_of_quaternion_ned_frd(q_ned_frd))
}

/// Depth (m, positive down) as a ROS altitude or ENU z (m, positive up), and back: the same
/// negation both ways. A NavSatFix's altitude is above the WGS-84 ellipsoid; the link takes
/// the sea surface as the ellipsoid (the geoid's offset, tens of metres, is the vehicle's to
/// correct: a GPS fix is only used on the surface, for latitude and longitude).
pub fn depth_to_up(depth_m: f64) -> f64 {
    -depth_m
}

/// See [`depth_to_up`].
pub fn up_to_depth(up_m: f64) -> f64 {
    -up_m
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, PI};

    /// ROS's roll, pitch, yaw (ZYX, FLU body in ENU) of a quaternion, computed with the same
    /// formula as Seahelm's but read in ROS's frames: the worked numbers below are stated
    /// in those terms.
    fn ros_rpy(q: Quaternion) -> [f64; 3] {
        euler_of_quaternion_ned_frd(q)
    }

    #[test]
    fn heading_090_in_ned_is_ros_yaw_0() {
        // East is ENU's x axis: a vehicle pointing East has ROS yaw 0, the identity quaternion.
        let q = orientation_to_ros([0.0, 0.0, FRAC_PI_2]);
        assert_relative_eq!(q[0], 0.0, epsilon = 1e-15);
        assert_relative_eq!(q[1], 0.0, epsilon = 1e-15);
        assert_relative_eq!(q[2], 0.0, epsilon = 1e-15);
        assert_relative_eq!(q[3], 1.0, epsilon = 1e-15);
        // Heading North (000°) is ROS yaw +90° (North is ENU's y, a left turn from East).
        assert_relative_eq!(
            ros_rpy(orientation_to_ros([0.0, 0.0, 0.0]))[2],
            FRAC_PI_2,
            epsilon = 1e-15
        );
        // Heading 180° (South) is ROS yaw −90°; 270° (West) is ±180°.
        assert_relative_eq!(
            ros_rpy(orientation_to_ros([0.0, 0.0, PI]))[2],
            -FRAC_PI_2,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            ros_rpy(orientation_to_ros([0.0, 0.0, -FRAC_PI_2]))[2].abs(),
            PI,
            epsilon = 1e-15
        );
    }

    #[test]
    fn a_nose_up_pitch_is_a_negative_ros_pitch() {
        // θ = +10° nose up, heading East: ROS pitch −10° (about the left axis, positive turns
        // the nose down), roll and yaw 0.
        let theta = 10f64.to_radians();
        let rpy = ros_rpy(orientation_to_ros([0.0, theta, FRAC_PI_2]));
        assert_relative_eq!(rpy[0], 0.0, epsilon = 1e-15);
        assert_relative_eq!(rpy[1], -theta, epsilon = 1e-15);
        assert_relative_eq!(rpy[2], 0.0, epsilon = 1e-15);
        // The nose, body x, points up in ENU: z component sin 10° > 0.
        let q = orientation_to_ros([0.0, theta, FRAC_PI_2]);
        let [x, y, z, w] = q;
        let nose_z = 2.0 * (x * z - w * y);
        assert_relative_eq!(nose_z, theta.sin(), epsilon = 1e-15);
    }

    #[test]
    fn a_starboard_roll_keeps_its_sign() {
        // φ = +20° (starboard side down) is ROS roll +20° (left side up), heading East.
        let phi = 20f64.to_radians();
        let rpy = ros_rpy(orientation_to_ros([phi, 0.0, FRAC_PI_2]));
        assert_relative_eq!(rpy[0], phi, epsilon = 1e-15);
        assert_relative_eq!(rpy[1], 0.0, epsilon = 1e-15);
        assert_relative_eq!(rpy[2], 0.0, epsilon = 1e-15);
    }

    #[test]
    fn a_starboard_sway_is_a_negative_flu_y() {
        // u = 1.5 m/s ahead, v = 0.2 m/s to starboard, w = 0.1 m/s down.
        assert_eq!(frd_to_flu([1.5, 0.2, 0.1]), [1.5, -0.2, -0.1]);
        // A turn to starboard (r > 0) is a negative yaw rate about FLU's up axis.
        assert_eq!(frd_to_flu([0.0, 0.0, 0.05]), [0.0, 0.0, -0.05]);
        assert_eq!(flu_to_frd(frd_to_flu([1.5, 0.2, 0.1])), [1.5, 0.2, 0.1]);
    }

    #[test]
    fn positions_swap_north_and_east_and_negate_depth() {
        // 100 m North, 20 m East, 30 m deep.
        assert_eq!(ned_to_enu([100.0, 20.0, 30.0]), [20.0, 100.0, -30.0]);
        assert_eq!(enu_to_ned([20.0, 100.0, -30.0]), [100.0, 20.0, 30.0]);
        assert_eq!(depth_to_up(30.0), -30.0);
        assert_eq!(up_to_depth(depth_to_up(30.0)), 30.0);
    }

    #[test]
    fn a_quaternion_worked_by_hand() {
        // Heading 045° (North-East), level: ROS yaw 45°, so q = (0, 0, sin 22.5°, cos 22.5°).
        let q = orientation_to_ros([0.0, 0.0, FRAC_PI_4]);
        let h = (FRAC_PI_4 / 2.0).sin_cos();
        assert_relative_eq!(q[0], 0.0, epsilon = 1e-15);
        assert_relative_eq!(q[1], 0.0, epsilon = 1e-15);
        assert_relative_eq!(q[2], h.0, epsilon = 1e-15);
        assert_relative_eq!(q[3], h.1, epsilon = 1e-15);
        // Heading North, level: ROS yaw 90°: q = (0, 0, 1/√2, 1/√2).
        let q = orientation_to_ros([0.0, 0.0, 0.0]);
        assert_relative_eq!(q[2], FRAC_1_SQRT_2, epsilon = 1e-15);
        assert_relative_eq!(q[3], FRAC_1_SQRT_2, epsilon = 1e-15);
    }

    #[test]
    fn the_attitude_goes_there_and_back_on_a_grid() {
        let mut worst: f64 = 0.0;
        for i in -8..=8 {
            for j in -8..=8 {
                for k in -8..=8 {
                    let e = [
                        f64::from(i) * 0.39,
                        f64::from(j) * 0.18, // |θ| ≤ 1.44 rad, clear of ±90°
                        f64::from(k) * 0.39,
                    ];
                    let back = orientation_from_ros(orientation_to_ros(e)).unwrap();
                    for a in 0..3 {
                        let d = (back[a] - e[a] + PI).rem_euclid(2.0 * PI) - PI;
                        worst = worst.max(d.abs());
                    }
                }
            }
        }
        assert!(worst < 1e-12, "worst angle error {worst:e} rad");
    }

    #[test]
    fn a_quaternion_that_is_not_a_rotation_is_refused() {
        assert_eq!(orientation_from_ros([0.0, 0.0, 0.0, 0.0]), None);
        assert_eq!(orientation_from_ros([0.0, 0.0, 0.0, 2.0]), None);
        assert_eq!(orientation_from_ros([f64::NAN, 0.0, 0.0, 1.0]), None);
        assert!(orientation_from_ros([0.0, 0.0, 0.0, 1.0005]).is_some());
    }
}
