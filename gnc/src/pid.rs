//! PID building blocks with anti-windup (Sec. 4.4 and beyond).
//!
//! Both forms take the *rate of the error* from the caller instead of differentiating the
//! error themselves. The standard plugins pass minus the measured rate (derivative on the
//! measurement, from NavState body rates or kinematics), which avoids the derivative kick a
//! step in the set-point would otherwise cause, and needs no finite difference.
//!
//! Integration is forward Euler on the current error: I_k = clamp(I_{k−1} + e_k·Δt, ±I_max).
//!
//! [`Pid3`] can also saturate its output, |u_i| ≤ u_max,i, and keep the integral from winding
//! up against that saturation ([`AntiWindup`]): the paper's element-wise clamp of ∫e alone
//! (Sec. 4.4), conditional integration, or back-calculation (Åström & Hägglund 2006,
//! Sec. 3.5). The clamp of ∫e to ±I_max applies in every mode, after the mode's update.

use nalgebra::{Matrix3, Vector3};

/// Scalar PID in parallel form, u = k_p·e + k_i·I + k_d·ė, with I = ∫e dt clamped to ±I_max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Clamp on |∫e dt|, in (error unit)·s, ≥ 0.
    pub integral_limit: f64,
    integral: f64,
}

impl Pid {
    pub fn new(kp: f64, ki: f64, kd: f64, integral_limit: f64) -> Pid {
        Pid {
            kp,
            ki,
            kd,
            integral_limit: integral_limit.abs(),
            integral: 0.0,
        }
    }

    /// From the standard (ISA) form u = K·(e + (1/T_i)·∫e + T_d·ė): k_p = K, k_i = K/T_i,
    /// k_d = K·T_d. `ti_s` = 0 means no integral action (k_i = 0), not an infinite gain.
    pub fn standard(k: f64, ti_s: f64, td_s: f64, integral_limit: f64) -> Pid {
        let ki = if ti_s > 0.0 { k / ti_s } else { 0.0 };
        Pid::new(k, ki, k * td_s, integral_limit)
    }

    /// One step: integrates `error` over `dt_s`, returns k_p·e + k_i·I + k_d·`error_rate`.
    pub fn step(&mut self, error: f64, error_rate: f64, dt_s: f64) -> f64 {
        if self.ki != 0.0 {
            let lim = self.integral_limit;
            self.integral = (self.integral + error * dt_s).max(-lim).min(lim);
        }
        self.kp * error + self.ki * self.integral + self.kd * error_rate
    }

    /// The clamped integral ∫e dt.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    pub fn reset(&mut self) {
        self.integral = 0.0;
    }
}

/// How [`Pid3`] keeps its integral from winding up while its output is saturated.
///
/// Notation per DOF i (output units: N or N·m; error units: m/s or rad):
/// v_i = (K_p·e + K_i·I + K_d·ė)_i is the unsaturated output with the integral *before* this
/// step, sat(v_i) = clamp(v_i, ±u_max,i), and k_i = (K_i)_ii the diagonal integral gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AntiWindup {
    /// The paper's default (Sec. 4.4): only the element-wise clamp |I_i| ≤ I_max,i. The
    /// integral keeps integrating while the output is saturated.
    Clamp,
    /// Conditional integration: I_i is held (not integrated) on a step where output i is
    /// saturated, |v_i| ≥ u_max,i, and integrating would drive it further, v_i·k_i·e_i > 0.
    /// An error of the other sign integrates at once, so the integral unwinds without delay.
    Conditional,
    /// Back-calculation with tracking time T_t (s): dI_i/dt = e_i + (sat(v_i) − v_i)/(k_i·T_t),
    /// so the integral *term* k_i·I_i is pulled back towards the saturation at rate 1/T_t.
    /// Forward Euler with the gain Δt/T_t capped at 1 (a T_t shorter than Δt is taken as Δt,
    /// where the tracking would otherwise overshoot and, below Δt/2, diverge).
    BackCalculation { tracking_time_s: f64 },
}

/// 3-DOF PID of (13)/(14) with full 3×3 gain matrices, an active flag per DOF, element-wise
/// integral clamping, and optional output saturation with [`AntiWindup`]:
/// u = sat(K_p·e + K_i·I + K_d·ė).
///
/// An inactive DOF contributes nothing and receives nothing: its error and error rate are
/// taken as 0 before the (possibly full) gain matrices act, its integral is reset to 0 (so a
/// re-activated loop starts clean, without a stale integral), and its output is 0.
///
/// With the default output limit (+∞) no DOF ever saturates, every mode reduces to the
/// paper's clamp, and the output is exactly that of [`Pid3::new`]'s plain PI(D).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid3 {
    pub kp: Matrix3<f64>,
    pub ki: Matrix3<f64>,
    pub kd: Matrix3<f64>,
    /// Element-wise clamp on |∫e dt|, (error unit)·s, ≥ 0.
    pub integral_limit: Vector3<f64>,
    /// Output saturation |u_i| ≤ u_max,i, output unit, ≥ 0; +∞ = none.
    pub output_limit: Vector3<f64>,
    pub anti_windup: AntiWindup,
    integral: Vector3<f64>,
}

impl Pid3 {
    /// The paper's form: no output saturation, integral clamp only.
    pub fn new(
        kp: Matrix3<f64>,
        ki: Matrix3<f64>,
        kd: Matrix3<f64>,
        integral_limit: Vector3<f64>,
    ) -> Pid3 {
        Pid3 {
            kp,
            ki,
            kd,
            integral_limit: integral_limit.abs(),
            output_limit: Vector3::repeat(f64::INFINITY),
            anti_windup: AntiWindup::Clamp,
            integral: Vector3::zeros(),
        }
    }

    /// The same PID saturating its output at ±`output_limit` (per DOF, output unit) and
    /// protecting its integral with `anti_windup`.
    pub fn with_saturation(mut self, output_limit: Vector3<f64>, anti_windup: AntiWindup) -> Pid3 {
        self.output_limit = output_limit.abs();
        self.anti_windup = anti_windup;
        self
    }

    pub fn step(
        &mut self,
        error: &Vector3<f64>,
        error_rate: &Vector3<f64>,
        active: [bool; 3],
        dt_s: f64,
    ) -> Vector3<f64> {
        let mut e = *error;
        let mut de = *error_rate;
        for i in 0..3 {
            if !active[i] {
                e[i] = 0.0;
                de[i] = 0.0;
                self.integral[i] = 0.0;
            }
        }
        // Unsaturated output with the integral before this step: what the saturation test of
        // the anti-windup looks at.
        let v = self.kp * e + self.ki * self.integral + self.kd * de;
        for i in 0..3 {
            if !active[i] {
                continue;
            }
            let lim = self.output_limit[i];
            let k = self.ki[(i, i)];
            let rate = match self.anti_windup {
                AntiWindup::Clamp => e[i],
                AntiWindup::Conditional => {
                    if v[i].abs() >= lim && v[i] * k * e[i] > 0.0 {
                        0.0
                    } else {
                        e[i]
                    }
                }
                AntiWindup::BackCalculation { tracking_time_s } => {
                    let excess = v[i].max(-lim).min(lim) - v[i];
                    if k != 0.0 && excess != 0.0 {
                        // Δt/T_t capped at 1: see the variant's doc.
                        let g = (dt_s / tracking_time_s).min(1.0);
                        e[i] + g * excess / (k * dt_s)
                    } else {
                        e[i]
                    }
                }
            };
            let il = self.integral_limit[i];
            // max/min, not clamp: they cannot panic on a NaN limit.
            self.integral[i] = (self.integral[i] + rate * dt_s).max(-il).min(il);
        }
        let mut u = self.kp * e + self.ki * self.integral + self.kd * de;
        for i in 0..3 {
            u[i] = if active[i] {
                u[i].max(-self.output_limit[i]).min(self.output_limit[i])
            } else {
                0.0
            };
        }
        u
    }

    /// The clamped integral ∫e dt per DOF.
    pub fn integral(&self) -> Vector3<f64> {
        self.integral
    }

    pub fn reset(&mut self) {
        self.integral = Vector3::zeros();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn scalar_pid_on_worked_numbers() {
        // K = 0.2, T_i = 135 s, T_d = 0.74 s (Autosub5's depth regulator timing):
        // k_i = 0.2/135 = 0.00148148, k_d = 0.2·0.74 = 0.148.
        let mut p = Pid::standard(0.2, 135.0, 0.74, 100.0);
        assert_relative_eq!(p.ki, 0.2 / 135.0);
        assert_relative_eq!(p.kd, 0.148);
        // e = 5, ė = −0.1, Δt = 1: I = 5; u = 0.2·5 + 0.00148148·5 + 0.148·(−0.1)
        //                                  = 1 + 0.0074074 − 0.0148 = 0.9926074.
        assert_relative_eq!(p.step(5.0, -0.1, 1.0), 0.992_607_4, epsilon = 1e-7);
        // Second step, same error: I = 10; u = 1 + 0.0148148 − 0.0148 = 1.0000148.
        assert_relative_eq!(p.step(5.0, -0.1, 1.0), 1.000_014_8, epsilon = 1e-7);
        p.reset();
        assert_eq!(p.integral(), 0.0);
    }

    #[test]
    fn ti_zero_means_no_integral() {
        let mut p = Pid::standard(1.0, 0.0, 0.0, 10.0);
        for _ in 0..100 {
            assert_eq!(p.step(2.0, 0.0, 1.0), 2.0);
        }
    }

    #[test]
    fn integral_clamped_element_wise() {
        // Limit [1, 2, 3] m·s; error [10, 10, −10] for 1 s: I = [1, 2, −3].
        let mut p = Pid3::new(
            Matrix3::zeros(),
            Matrix3::identity(),
            Matrix3::zeros(),
            Vector3::new(1.0, 2.0, 3.0),
        );
        let u = p.step(
            &Vector3::new(10.0, 10.0, -10.0),
            &Vector3::zeros(),
            [true; 3],
            1.0,
        );
        assert_relative_eq!(u, Vector3::new(1.0, 2.0, -3.0));
    }

    #[test]
    fn full_gains_and_inactive_dof() {
        // K_p = [[1, 2, 0], [0, 1, 0], [3, 0, 1]], e = [1, 1, 1], DOF 1 (sway) inactive:
        // e' = [1, 0, 1] → K_p·e' = [1, 0, 4]; output of DOF 1 forced to 0.
        let kp = Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let mut p = Pid3::new(
            kp,
            Matrix3::identity(),
            Matrix3::zeros(),
            Vector3::repeat(10.0),
        );
        let u = p.step(
            &Vector3::repeat(1.0),
            &Vector3::zeros(),
            [true, false, true],
            0.5,
        );
        // Integral: [0.5, 0, 0.5] → K_i·I = [0.5, 0, 0.5]; total [1.5, 0, 4.5].
        assert_relative_eq!(u, Vector3::new(1.5, 0.0, 4.5));
        assert_eq!(p.integral()[1], 0.0);
    }

    /// DOF 0 only (roll/surge), K_p = 10, K_i = 1, u_max = 5, Δt = 1 s; DOFs 1, 2 inactive.
    fn saturating(anti_windup: AntiWindup, kp: f64) -> Pid3 {
        Pid3::new(
            Matrix3::from_diagonal(&Vector3::new(kp, 0.0, 0.0)),
            Matrix3::from_diagonal(&Vector3::new(1.0, 0.0, 0.0)),
            Matrix3::zeros(),
            Vector3::repeat(100.0),
        )
        .with_saturation(Vector3::new(5.0, 0.0, 0.0), anti_windup)
    }

    fn step0(p: &mut Pid3, e: f64) -> f64 {
        let on = [true, false, false];
        p.step(&Vector3::new(e, 0.0, 0.0), &Vector3::zeros(), on, 1.0)[0]
    }

    #[test]
    fn clamp_winds_up_against_a_saturated_output() {
        // e = 1 twice: v = 10 ≥ 5, yet I = 1, 2; u = sat(11), sat(12) = 5.
        let mut p = saturating(AntiWindup::Clamp, 10.0);
        assert_eq!(step0(&mut p, 1.0), 5.0);
        assert_eq!(step0(&mut p, 1.0), 5.0);
        assert_eq!(p.integral()[0], 2.0);
        // e = 0.3: I = 2.3, u = 3 + 2.3 = 5.3 → still saturated although K_p·e is only 3.
        assert_eq!(step0(&mut p, 0.3), 5.0);
    }

    #[test]
    fn conditional_integration_holds_while_winding_and_unwinds_at_once() {
        // The same sequence: v = 10 ≥ 5 with v·k·e = 10 > 0 → I held at 0, u = 5.
        let mut p = saturating(AntiWindup::Conditional, 10.0);
        assert_eq!(step0(&mut p, 1.0), 5.0);
        assert_eq!(step0(&mut p, 1.0), 5.0);
        assert_eq!(p.integral()[0], 0.0);
        // e = 0.3: v = 3 < 5 → integrates, I = 0.3, u = 3.3; then I = 0.6, u = 3.6.
        assert_relative_eq!(step0(&mut p, 0.3), 3.3, epsilon = 1e-12);
        assert_relative_eq!(step0(&mut p, 0.3), 3.6, epsilon = 1e-12);

        // K_p = 1: e = 3 → v = 3 < 5, I = 3, u = sat(6) = 5. Next e = 3: v = 6 ≥ 5 and
        // winding → I held at 3. e = −1: v = −1 + 3 = 2 → I = 2, u = −1 + 2 = 1.
        let mut p = saturating(AntiWindup::Conditional, 1.0);
        assert_eq!(step0(&mut p, 3.0), 5.0);
        assert_eq!(step0(&mut p, 3.0), 5.0);
        assert_eq!(p.integral()[0], 3.0);
        assert_eq!(step0(&mut p, -1.0), 1.0);
        assert_eq!(p.integral()[0], 2.0);
    }

    #[test]
    fn back_calculation_tracks_the_saturation_with_time_constant_t_t() {
        // T_t = 2 s, Δt = 1 s (gain 0.5), e = 1:
        // I₁ = 0 + 1 + 0.5·(5 − 10)/1 = −1.5, u = sat(8.5) = 5;
        // I₂ = −1.5 + 1 + 0.5·(5 − 8.5) = −2.25.
        let bc = |t| AntiWindup::BackCalculation { tracking_time_s: t };
        let mut p = saturating(bc(2.0), 10.0);
        assert_eq!(step0(&mut p, 1.0), 5.0);
        assert_relative_eq!(p.integral()[0], -1.5, epsilon = 1e-12);
        step0(&mut p, 1.0);
        assert_relative_eq!(p.integral()[0], -2.25, epsilon = 1e-12);
        // Fixed point I = 0.5·I − 1.5 → I = −3: the integral term settles at
        // u_max − K_p·e + k_i·T_t·e = 5 − 10 + 2 = −3.
        for _ in 0..60 {
            step0(&mut p, 1.0);
        }
        assert_relative_eq!(p.integral()[0], -3.0, epsilon = 1e-9);
        // T_t = 0.1 s < Δt: gain capped at 1, dead-beat: I₁ = 0 + 1 + (5 − 10) = −4, and stays.
        let mut p = saturating(bc(0.1), 10.0);
        step0(&mut p, 1.0);
        assert_eq!(p.integral()[0], -4.0);
        step0(&mut p, 1.0);
        assert_eq!(p.integral()[0], -4.0);
    }

    /// The unsaturated output K_p·e + K_i·I + K_d·ė with p's integral before a step.
    fn pre_output(
        p: &Pid3,
        e: &Vector3<f64>,
        de: &Vector3<f64>,
        active: [bool; 3],
    ) -> Vector3<f64> {
        let mask = Vector3::from_fn(|i, _| if active[i] { 1.0 } else { 0.0 });
        let (e, de, i) = (
            e.component_mul(&mask),
            de.component_mul(&mask),
            p.integral().component_mul(&mask),
        );
        p.kp * e + p.ki * i + p.kd * de
    }

    proptest! {

        /// Until the first saturation, every anti-windup mode gives exactly the plain PID's
        /// output and integral (same gains, no output limit).
        #[test]
        fn unsaturated_is_identical_to_plain_pi(
            kp in prop::array::uniform9(-50.0f64..50.0),
            ki in prop::array::uniform3(-5.0f64..5.0),
            kd in prop::array::uniform3(-5.0f64..5.0),
            steps in prop::collection::vec(
                (prop::array::uniform3(-2.0f64..2.0), prop::array::uniform3(-1.0f64..1.0),
                 prop::array::uniform3(any::<bool>())), 1..60),
            lim in prop::array::uniform3(1.0f64..400.0),
            mode in 0usize..3,
            dt in 0.01f64..1.0,
        ) {
            let gains = (
                Matrix3::from_row_slice(&kp),
                Matrix3::from_diagonal(&Vector3::from(ki)),
                Matrix3::from_diagonal(&Vector3::from(kd)),
            );
            let mut plain = Pid3::new(gains.0, gains.1, gains.2, Vector3::repeat(20.0));
            let aw = [AntiWindup::Clamp, AntiWindup::Conditional,
                      AntiWindup::BackCalculation { tracking_time_s: 3.0 }][mode];
            let mut sat = plain.with_saturation(Vector3::from(lim), aw);
            for (e, de, on) in steps {
                let (e, de) = (Vector3::from(e), Vector3::from(de));
                let v = pre_output(&plain, &e, &de, on);
                let u = plain.step(&e, &de, on, dt);
                if (0..3).any(|i| v[i].abs() >= lim[i] || u[i].abs() >= lim[i]) {
                    break;
                }
                prop_assert_eq!(sat.step(&e, &de, on, dt), u);
                prop_assert_eq!(sat.integral(), plain.integral());
            }
        }

        /// Conditional integration: while output i is saturated, ∫e_i never moves in the
        /// direction that drives the output further into saturation (held, or unwinding).
        #[test]
        fn conditional_integral_never_winds_while_saturated(
            kp in prop::array::uniform9(-50.0f64..50.0),
            ki in prop::array::uniform3(-5.0f64..5.0),
            steps in prop::collection::vec(prop::array::uniform3(-2.0f64..2.0), 1..80),
            lim in prop::array::uniform3(0.0f64..60.0),
        ) {
            let mut p = Pid3::new(
                Matrix3::from_row_slice(&kp),
                Matrix3::from_diagonal(&Vector3::from(ki)),
                Matrix3::zeros(),
                Vector3::repeat(1.0e3),
            )
            .with_saturation(Vector3::from(lim), AntiWindup::Conditional);
            for e in steps {
                let e = Vector3::from(e);
                let v = pre_output(&p, &e, &Vector3::zeros(), [true; 3]);
                let before = p.integral();
                let u = p.step(&e, &Vector3::zeros(), [true; 3], 0.5);
                for i in 0..3 {
                    prop_assert!(u[i].abs() <= lim[i]);
                    if v[i].abs() >= lim[i] {
                        let winding = v[i].signum() * ki[i] * (p.integral()[i] - before[i]);
                        prop_assert!(winding <= 0.0, "DOF {} wound by {}", i, winding);
                    }
                }
            }
        }

        #[test]
        fn integral_never_exceeds_its_clamp(
            errs in prop::collection::vec(prop::array::uniform3(-100.0f64..100.0), 1..50),
            lim in prop::array::uniform3(0.0f64..10.0),
        ) {
            let mut p = Pid3::new(Matrix3::identity(), Matrix3::identity(), Matrix3::zeros(), Vector3::from(lim));
            for e in errs {
                p.step(&Vector3::from(e), &Vector3::zeros(), [true; 3], 0.1);
                for (i, l) in lim.iter().enumerate() {
                    prop_assert!(p.integral()[i].abs() <= *l);
                }
            }
        }
    }
}
