//! PID building blocks with element-wise integral clamping (the anti-windup of Sec. 4.4).
//!
//! Both forms take the *rate of the error* from the caller instead of differentiating the
//! error themselves. The standard plugins pass minus the measured rate (derivative on the
//! measurement, from NavState body rates or kinematics), which avoids the derivative kick a
//! step in the set-point would otherwise cause, and needs no finite difference.
//!
//! Integration is forward Euler on the current error: I_k = clamp(I_{k−1} + e_k·Δt, ±I_max).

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

/// 3-DOF PID of (13)/(14) with full 3×3 gain matrices, an active flag per DOF and element-wise
/// integral clamping: u = K_p·e + K_i·I + K_d·ė.
///
/// An inactive DOF contributes nothing and receives nothing: its error and error rate are
/// taken as 0 before the (possibly full) gain matrices act, its integral is reset to 0 (so a
/// re-activated loop starts clean, without a stale integral), and its output is 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid3 {
    pub kp: Matrix3<f64>,
    pub ki: Matrix3<f64>,
    pub kd: Matrix3<f64>,
    /// Element-wise clamp on |∫e dt|, (error unit)·s, ≥ 0.
    pub integral_limit: Vector3<f64>,
    integral: Vector3<f64>,
}

impl Pid3 {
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
            integral: Vector3::zeros(),
        }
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
            if active[i] {
                let lim = self.integral_limit[i];
                self.integral[i] = (self.integral[i] + e[i] * dt_s).max(-lim).min(lim);
            } else {
                e[i] = 0.0;
                de[i] = 0.0;
                self.integral[i] = 0.0;
            }
        }
        let mut u = self.kp * e + self.ki * self.integral + self.kd * de;
        for i in 0..3 {
            if !active[i] {
                u[i] = 0.0;
            }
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

    proptest! {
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
