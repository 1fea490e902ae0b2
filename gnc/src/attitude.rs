//! Attitude kinematics for ZYX Euler angles Θ = [φ, θ, ψ] (roll, pitch, yaw, rad) of {b}
//! relative to {n}, after Fossen (2002): Θ̇ = J2(Θ)·ω with ω = [p, q, r] the body rates.

use nalgebra::{Matrix3, Vector3};

/// R(Θ) = R_z(ψ)·R_y(θ)·R_x(φ), the rotation {b} → {n} for ZYX Euler angles (Fossen 2002):
/// a body-frame vector v_b is v_n = R(Θ)·v_b in NED.
#[inline]
pub fn rotation(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (ss, cs) = psi.sin_cos();
    rotation_from(sf, cf, st, ct, ss, cs)
}

/// R(Θ) from the sines and cosines of φ, θ, ψ.
#[inline]
pub fn rotation_from(sf: f64, cf: f64, st: f64, ct: f64, ss: f64, cs: f64) -> Matrix3<f64> {
    Matrix3::new(
        cs * ct,
        -ss * cf + cs * st * sf,
        ss * sf + cs * cf * st,
        ss * ct,
        cs * cf + sf * st * ss,
        -cs * sf + st * ss * cf,
        -st,
        ct * sf,
        ct * cf,
    )
}

/// Largest |θ| at which J2 is evaluated, rad (85°). See [`j2`].
pub const J2_PITCH_LIMIT_RAD: f64 = 85.0 * std::f64::consts::PI / 180.0;

/// J2(Θ) = T(Θ), the Euler-rate matrix of Fossen (2002) for ZYX angles, used in (14):
///
/// ```text
///        ⎡ 1   sφ·tθ    cφ·tθ  ⎤
/// T(Θ) = ⎢ 0   cφ       −sφ    ⎥ ,   Θ̇ = T(Θ)·ω
///        ⎣ 0   sφ/cθ    cφ/cθ  ⎦
/// ```
///
/// T is singular at θ = ±90° (gimbal lock), where tθ and 1/cθ diverge. Rather than return NaN
/// or ±∞ into the wrench, θ is clamped to ±[`J2_PITCH_LIMIT_RAD`] (85°) before evaluation:
/// exact for every attitude an AUV flies (pitch limits are ±30° on ALR), finite and continuous
/// everywhere (the largest entry is then 1/cos 85° ≈ 11.5), and the clamp is a documented
/// choice, not a silent one.
pub fn j2(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sphi, cphi) = euler[0].sin_cos();
    let theta = euler[1].clamp(-J2_PITCH_LIMIT_RAD, J2_PITCH_LIMIT_RAD);
    let (stheta, ctheta) = theta.sin_cos();
    let ttheta = stheta / ctheta;
    Matrix3::new(
        1.0,
        sphi * ttheta,
        cphi * ttheta,
        0.0,
        cphi,
        -sphi,
        0.0,
        sphi / ctheta,
        cphi / ctheta,
    )
}

/// Euler-angle rates Θ̇ = J2(Θ)·ω, rad/s, from the body rates ω = [p, q, r] in {b}, rad/s.
/// The orientation regulator uses −Θ̇ as the derivative of the error (derivative on the
/// measurement).
pub fn euler_rates(euler: &Vector3<f64>, body_rates: &Vector3<f64>) -> Vector3<f64> {
    j2(euler) * body_rates
}

/// Depth rate ḋ, m/s (positive descending), from the body velocity ν₁ = [u, v, w] in {b}:
/// the third row of the ZYX rotation R_b^n of (4), ḋ = −sθ·u + cθ·sφ·v + cθ·cφ·w.
pub fn depth_rate(euler: &[f64; 3], velocity_body: &[f64; 3]) -> f64 {
    let (sphi, cphi) = euler[0].sin_cos();
    let (stheta, ctheta) = euler[1].sin_cos();
    -stheta * velocity_body[0] + ctheta * sphi * velocity_body[1] + ctheta * cphi * velocity_body[2]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn j2_transpose_on_worked_numbers() {
        // φ = 30°, θ = 45°: sφ = 0.5, cφ = 0.8660254, tθ = 1, cθ = 0.7071068.
        // T = [[1, 0.5, 0.8660254], [0, 0.8660254, −0.5], [0, 0.7071068, 1.2247449]].
        // Tᵀ·[1, 2, 3]:
        //   x = 1
        //   y = 0.5·1 + 0.8660254·2 + 0.7071068·3 = 4.3533712
        //   z = 0.8660254·1 − 0.5·2 + 1.2247449·3 = 3.5402601
        let e = Vector3::new(30f64.to_radians(), 45f64.to_radians(), 1.0);
        let m = j2(&e).transpose() * Vector3::new(1.0, 2.0, 3.0);
        assert_relative_eq!(
            m,
            Vector3::new(1.0, 4.353_371_2, 3.540_260_1),
            epsilon = 1e-6
        );
        // Level: T = I, so the moment is the PID output itself.
        assert_relative_eq!(j2(&Vector3::new(0.0, 0.0, 2.0)), Matrix3::identity());
    }

    #[test]
    fn j2_is_finite_at_and_beyond_gimbal_lock() {
        for theta in [90f64, -90.0, 89.999, 120.0] {
            let t = j2(&Vector3::new(0.3, theta.to_radians(), 0.0));
            assert!(t.iter().all(|x| x.is_finite()), "θ = {theta}°: {t}");
        }
        // At the limit and beyond, the clamped value: cφ/cθ with φ = 0, θ = 85°.
        let t = j2(&Vector3::new(0.0, 90f64.to_radians(), 0.0));
        assert_relative_eq!(t[(2, 2)], 1.0 / 85f64.to_radians().cos(), epsilon = 1e-9);
    }

    #[test]
    fn depth_rate_of_a_diving_vehicle() {
        // θ = −10° (nose down), u = 1.5 m/s: ḋ = −sin(−10°)·1.5 = 0.1736482·1.5 = 0.2604723.
        let d = depth_rate(&[0.0, -10f64.to_radians(), 0.0], &[1.5, 0.0, 0.0]);
        assert_relative_eq!(d, 0.260_472_3, epsilon = 1e-7);
        // Level, heave 0.2 m/s down: ḋ = w.
        assert_relative_eq!(depth_rate(&[0.0, 0.0, 1.0], &[0.0, 0.0, 0.2]), 0.2);
    }

    proptest! {
        /// J2ᵀ maps a generalised force in Euler coordinates to a body moment doing the same
        /// work: mᵀω = τ_Θᵀ Θ̇ for every ω (away from the clamp).
        #[test]
        fn j2_transpose_preserves_power(
            phi in -3.0f64..3.0, theta in -1.4f64..1.4, psi in -3.0f64..3.0,
            t in prop::array::uniform3(-10.0f64..10.0), w in prop::array::uniform3(-1.0f64..1.0),
        ) {
            let e = Vector3::new(phi, theta, psi);
            let tau = Vector3::from(t);
            let omega = Vector3::from(w);
            let m = j2(&e).transpose() * tau;
            let lhs = m.dot(&omega);
            let rhs = tau.dot(&euler_rates(&e, &omega));
            prop_assert!((lhs - rhs).abs() < 1e-9 * (1.0 + lhs.abs()));
        }
    }
}
