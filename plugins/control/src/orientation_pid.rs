//! Orientation regulator, paper (14): body moments from ZYX Euler-angle errors.
//!
//! ```text
//! m_d = J2ᵀ(Θ̂)·(K_p·Θ̃ + K_i·∫Θ̃ dt + K_d·dΘ̃/dt),   Θ̃ = wrap(Θ_d − Θ̂)   (rad; N·m in {b})
//! ```
//!
//! - Θ̃ is wrapped to (−π, π] per component, so a heading demand of 179° with the vehicle at
//!   −179° is an error of −2°, not 358°.
//! - J2 = T(Θ) of Fossen (Θ̇ = T·ω), singular at θ = ±90°; it is evaluated with θ clamped to
//!   ±85° (see `seahelm_gnc::attitude::j2`), so the moment stays finite.
//! - Derivative on the measurement: dΘ̃/dt is taken as −Θ̇ = −J2(Θ̂)·ω, from the body rates
//!   ω = [p, q, r] of NavState (exact kinematics, no finite difference, no kick on a
//!   set-point step).
//! - `decoupled: true` is the form used on ALR (Sec. 5.2): J2ᵀ is skipped, m_d is the PID
//!   output itself, i.e. (13) applied to angles — independent pitch and heading loops.
//! - Gains `kp` N·m/rad, `ki` N·m/(rad·s), `kd` N·m·s/rad; 3 values = diagonal, 9 = full.
//!   ∫Θ̃ dt (rad·s) clamped element-wise to ±`integral_limit_rad_s`.
//! - Saturation and anti-windup (beyond the paper): the PID output y is clamped to
//!   ±`output_limit_nm` per DOF, and `anti_windup` (clamp | conditional | back_calculation,
//!   see `seahelm_gnc::pid::AntiWindup`) keeps the integral from winding up against that
//!   limit. The regulator does not see the actuators: the limit is the vehicle's nominal
//!   moment authority (e.g. fin lift at cruise speed × lever arm), set in the vehicle file.
//!   It applies to y, before J2ᵀ: with `decoupled: true`, or level (J2 = I), y is the body
//!   moment itself. The default (1e12 N·m, clamp) is no saturation: the paper's PID exactly.
//! - An inactive set-point (Autosub5 and ALR: roll) has its error and integral zeroed, and its
//!   moment component is 0, as the Regulator contract asks. With a rolled vehicle this drops
//!   the share of the other loops that J2ᵀ would put on that axis.

use crate::gains;
use seahelm_gnc::angle::wrap_pi;
use seahelm_gnc::attitude::{euler_rates, j2};
use seahelm_gnc::pid::Pid3;
use seahelm_plugin_api::*;

pub struct OrientationPid {
    pid: Pid3,
    decoupled: bool,
}

impl OrientationPid {
    /// ∫Θ̃ dt per DOF, rad·s.
    pub fn integral(&self) -> [f64; 3] {
        self.pid.integral().into()
    }
}

impl Plugin for OrientationPid {
    const ID: &'static str = "seahelm.regulator.orientation_pid";
    const ROLE: PluginRole = PluginRole::RegulatorOrientation;
    const VERSION: &'static str = "1.1.0";
    const DESCRIPTION: &'static str =
        "3-DOF PID (14): body moments from roll, pitch and heading errors through J2 transpose, or decoupled (ALR)";
    const PARAMS: &'static [ParamSpec] = &[
        gains::gain_spec(
            "kp",
            "N·m/rad",
            100.0,
            "proportional gain K_p,Θ: 3 (diagonal) or 9 (row-major) values",
        ),
        gains::gain_spec(
            "ki",
            "N·m/(rad·s)",
            0.0,
            "integral gain K_i,Θ: 3 (diagonal) or 9 (row-major) values",
        ),
        gains::gain_spec(
            "kd",
            "N·m·s/rad",
            0.0,
            "derivative gain K_d,Θ, on the measured Euler rates: 3 or 9 values",
        ),
        gains::limit_spec(
            "integral_limit_rad_s",
            "rad·s",
            1.0,
            "element-wise clamp on the integral of the attitude error",
        ),
        gains::limit_spec(
            "output_limit_nm",
            "N·m",
            gains::NO_OUTPUT_LIMIT,
            "saturation of the moment demand per DOF (before J2 transpose); 1e12 = none",
        ),
        gains::ANTI_WINDUP,
        gains::TRACKING_TIME,
        ParamSpec::boolean(
            "decoupled",
            false,
            "skip J2 transpose: independent loops per axis, as on ALR (Sec. 5.2)",
        ),
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(OrientationPid {
            pid: gains::pid(params, "integral_limit_rad_s", "output_limit_nm")?,
            decoupled: params.bool("decoupled")?,
        })
    }
}

impl Regulator for OrientationPid {
    fn step(&mut self, input: &RegulatorInput) -> Result<Vec3, PluginError> {
        let dt = gains::step_dt(input.dt_s)?;
        let (active, demand) = gains::setpoints(&input.setpoints.angular, "attitude")?;
        let euler = gains::measured(&input.nav.euler_rad, "Euler angles")?;
        let omega = gains::measured(&input.nav.angular_velocity_body_radps, "body rates")?;
        let error = (demand - euler).map(wrap_pi);
        let rate = -euler_rates(&euler, &omega);
        let y = self.pid.step(&error, &rate, active, dt);
        let mut m = if self.decoupled {
            y
        } else {
            j2(&euler).transpose() * y
        };
        for i in 0..3 {
            if !active[i] {
                m[i] = 0.0;
            }
        }
        Ok(m.into())
    }

    fn reset(&mut self) {
        self.pid.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::*;
    use approx::assert_relative_eq;
    use seahelm_gnc::nalgebra::Vector3;

    fn demand(pitch_deg: f64, yaw_deg: f64) -> RegulatorInput {
        let mut i = input(0.1);
        i.setpoints.angular[1] = Setpoint::active(pitch_deg.to_radians());
        i.setpoints.angular[2] = Setpoint::active(yaw_deg.to_radians());
        i
    }

    #[test]
    fn eq14_level_with_wrapped_heading_error() {
        // K_p = diag(0, 50, 20). Level, ψ̂ = 170°; demand θ_d = 5°, ψ_d = −170° (roll inactive).
        // ψ̃ = wrap(−170° − 170°) = wrap(−340°) = +20° = 0.3490659 rad; θ̃ = 0.0872665 rad.
        // Level: J2 = I, so m = [0, 50·0.0872665, 20·0.3490659] = [0, 4.3633231, 6.9813170].
        let mut r = make::<OrientationPid>(r#"{"kp": [0, 50, 20]}"#);
        let mut i = demand(5.0, -170.0);
        i.nav.euler_rad = [0.0, 0.0, 170f64.to_radians()];
        let m = r.step(&i).unwrap();
        assert_relative_eq!(
            Vector3::from(m),
            Vector3::new(0.0, 4.363_323_1, 6.981_317_0),
            epsilon = 1e-7
        );
    }

    #[test]
    fn eq14_j2_transpose_couples_pitch_and_yaw_when_rolled() {
        // Same errors (θ̃ = 5°, ψ̃ = 20°) with φ̂ = 10°, θ̂ = 20°: y = [0, 4.3633231, 6.9813170].
        // m_y = cφ·y_θ + (sφ/cθ)·y_ψ = 0.9848078·4.3633231 + 0.1847925·6.9813170 = 5.5871297
        // m_z = −sφ·y_θ + (cφ/cθ)·y_ψ = −0.1736482·4.3633231 + 1.0480105·6.9813170 = 6.5588106
        // m_x: roll inactive → 0 (row 0 of J2ᵀ is [1, 0, 0] anyway).
        let mut r = make::<OrientationPid>(r#"{"kp": [0, 50, 20]}"#);
        let mut i = demand(25.0, 20.0);
        i.nav.euler_rad = [10f64.to_radians(), 20f64.to_radians(), 0.0];
        let m = r.step(&i).unwrap();
        assert_relative_eq!(
            Vector3::from(m),
            Vector3::new(0.0, 5.587_129_7, 6.558_810_6),
            epsilon = 1e-6
        );
        // Decoupled (ALR): no J2ᵀ, the PID output itself.
        let mut r = make::<OrientationPid>(r#"{"kp": [0, 50, 20], "decoupled": true}"#);
        let m = r.step(&i).unwrap();
        assert_relative_eq!(
            Vector3::from(m),
            Vector3::new(0.0, 4.363_323_1, 6.981_317_0),
            epsilon = 1e-7
        );
    }

    #[test]
    fn derivative_on_the_measured_body_rate() {
        // K_p = 0, K_d = diag(0, 10, 0); level, q = 0.1 rad/s → Θ̇ = [0, 0.1, 0], m_y = −1 N·m.
        let mut r = make::<OrientationPid>(r#"{"kp": [0, 0, 0], "kd": [0, 10, 0]}"#);
        let mut i = demand(30.0, 0.0);
        i.nav.angular_velocity_body_radps = [0.0, 0.1, 0.0];
        let m = r.step(&i).unwrap();
        assert_relative_eq!(m[1], -1.0, epsilon = 1e-12);
    }

    #[test]
    fn finite_at_gimbal_lock_and_integral_clamped() {
        let mut r =
            make::<OrientationPid>(r#"{"ki": [1, 1, 1], "integral_limit_rad_s": [0.5, 0.5, 0.5]}"#);
        let mut i = demand(0.0, 90.0);
        i.setpoints.angular[0] = Setpoint::active(0.0);
        i.nav.euler_rad = [0.2, std::f64::consts::FRAC_PI_2, 0.0];
        i.dt_s = 1.0;
        for _ in 0..5 {
            let m = r.step(&i).unwrap();
            assert!(m.iter().all(|x| x.is_finite()), "{m:?}");
        }
        // ψ̃ = 90° = 1.5708 rad for 5 s would be 7.85 rad·s; clamped to 0.5.
        assert_eq!(r.integral()[2], 0.5);
        r.reset();
        assert_eq!(r.integral(), [0.0; 3]);
    }

    #[test]
    fn all_inactive_outputs_zero() {
        let mut r = make::<OrientationPid>(r#"{"kp": [1, 2, 3, 4, 5, 6, 7, 8, 9]}"#);
        let mut i = input(0.1);
        i.nav.euler_rad = [0.3, 0.2, 0.1];
        assert_eq!(r.step(&i).unwrap(), [0.0; 3]);
    }

    #[test]
    fn saturated_pitch_conditional_integration_against_clamp() {
        // Decoupled, K_p,θ = 100 N·m/rad, K_i,θ = 10 N·m/(rad·s), |m_y| ≤ 50 N·m, Δt = 1 s,
        // level. θ_d = 30° (0.5235988 rad): v = 52.36 ≥ 50 → m_y = 50 both times.
        //   clamp:       ∫θ̃ = 0.5235988, 1.0471976 rad·s (winds up);
        //   conditional: held at 0.
        // Then θ_d = 20° (θ̃ = 0.3490659): conditional v = 34.907 < 50 → ∫ = 0.3490659,
        // m_y = 34.906585 + 3.490659 = 38.397244 N·m; clamp ∫ = 1.3962634,
        // m_y = 34.906585 + 13.962634 = 48.869219 N·m, still almost saturated.
        let cfg = |mode: &str| {
            format!(
                r#"{{"kp": [0, 100, 0], "ki": [0, 10, 0], "integral_limit_rad_s": [0, 100, 0],
                    "output_limit_nm": [0, 50, 0], "anti_windup": "{mode}", "decoupled": true}}"#
            )
        };
        let mut i = demand(30.0, 0.0);
        i.setpoints.angular[2] = Setpoint::INACTIVE;
        i.dt_s = 1.0;
        let mut cond = make::<OrientationPid>(&cfg("conditional"));
        let mut clamp = make::<OrientationPid>(&cfg("clamp"));
        for _ in 0..2 {
            assert_eq!(cond.step(&i).unwrap(), [0.0, 50.0, 0.0]);
            assert_eq!(clamp.step(&i).unwrap(), [0.0, 50.0, 0.0]);
        }
        assert_eq!(cond.integral()[1], 0.0);
        // 2 × 0.5235988 = 1.0471976 rad·s (π/3: two 30° steps of 1 s).
        assert_relative_eq!(
            clamp.integral()[1],
            2.0 * 30f64.to_radians(),
            epsilon = 1e-12
        );
        i.setpoints.angular[1] = Setpoint::active(20f64.to_radians());
        assert_relative_eq!(cond.step(&i).unwrap()[1], 38.397_244, epsilon = 1e-6);
        assert_relative_eq!(clamp.step(&i).unwrap()[1], 48.869_219, epsilon = 1e-6);
    }

    #[test]
    fn an_unknown_anti_windup_mode_is_rejected_by_name() {
        let p = Params::parse(r#"{"anti_windup": "freeze"}"#, OrientationPid::PARAMS);
        let e = p.expect_err("rejected");
        assert!(e.to_string().contains("anti_windup"), "{e}");
    }
}
