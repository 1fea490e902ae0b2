//! Linear-velocity regulator, paper (13): forces in {b} from body-velocity errors.
//!
//! ```text
//! f_d = K_p·ṽ + K_i·∫ṽ dt + K_d·dṽ/dt,   ṽ = ν₁,d − ν̂₁  (m/s, {b}: surge, sway, heave)
//! ```
//!
//! - Gains: `kp` N·s/m, `ki` N/m, `kd` N·s²/m; 3 values = diagonal, 9 = full, row-major.
//! - The integral ∫ṽ dt (m) is clamped element-wise to ±`integral_limit_m`.
//! - Saturation and anti-windup (beyond the paper): f_d is clamped to ±`output_limit_n` per
//!   DOF (the vehicle's nominal force authority, e.g. maximum thrust; the regulator does not
//!   see the actuators), and `anti_windup` (clamp | conditional | back_calculation, see
//!   `seahelm_gnc::pid::AntiWindup`) keeps the integral from winding up against it. The
//!   default (1e12 N, clamp) is no saturation: the paper's PID exactly.
//! - Derivative on the measurement: dṽ/dt is taken as −dν̂₁/dt, the backward difference of the
//!   measured body velocity over Δt (NavState carries no acceleration). It is 0 on the first
//!   step after construction or reset. Autosub5 runs (13) as a PI (K_d = 0, the default).
//! - An inactive set-point (Autosub5: sway and heave) outputs 0 N and its integral is reset;
//!   with full gains its error does not leak into the other DOFs.
//! - Error filter (beyond the paper, which leaves the signals unfiltered): with
//!   `error_filter_s` = T_f > 0 the P and I terms act on ṽ_f, a first-order low-pass of ṽ,
//!   ṽ_f ← ṽ_f + (1 − e^(−Δt/T_f))·(ṽ − ṽ_f), started at ṽ on the first step (and for a DOF
//!   whose set-point was inactive). On a hovering vehicle both halves of ṽ carry the
//!   navigation's noise: the demand ν₁,d through the position and depth loops (AH-1: 0.05 m of
//!   INS position noise × 0.3 1/s = 0.015 m/s), the measurement directly. At K_p = 400 N·s/m
//!   that is ±6 N of force changing every tick, which the thrusters' inverse (16) turns into
//!   shaft-speed steps. T_f = 1 s cuts a white error's tick-to-tick change by
//!   (1 − a)/√(1 + a) = 0.07 (a = e^(−Δt/T_f), Δt = 0.1 s) and lags the loop by about T_f;
//!   keep it well below the loop's own time constant (m + X_u̇)/K_p, ≈ 1.5 s on AH-1 surge).
//!   The default 0 is the paper's (13) exactly. The derivative term is not filtered.

use crate::gains;
use seahelm_gnc::nalgebra::Vector3;
use seahelm_gnc::pid::Pid3;
use seahelm_plugin_api::*;

pub struct VelocityPid {
    pid: Pid3,
    previous: Option<Vector3<f64>>,
    /// T_f of the error filter, s (0: none).
    filter_s: f64,
    /// ṽ_f per DOF, m/s; `None` before the first step.
    filtered: Option<Vector3<f64>>,
}

impl VelocityPid {
    /// ∫ṽ dt per DOF, m.
    pub fn integral(&self) -> [f64; 3] {
        self.pid.integral().into()
    }
}

impl Plugin for VelocityPid {
    const ID: &'static str = "seahelm.regulator.velocity_pid";
    const ROLE: PluginRole = PluginRole::RegulatorVelocity;
    const VERSION: &'static str = "1.2.0";
    const DESCRIPTION: &'static str =
        "3-DOF PID (13): body forces from surge, sway and heave velocity errors, with anti-windup and an optional error filter";
    const PARAMS: &'static [ParamSpec] = &[
        gains::gain_spec(
            "kp",
            "N·s/m",
            100.0,
            "proportional gain K_p,v: 3 (diagonal) or 9 (row-major) values",
        ),
        gains::gain_spec(
            "ki",
            "N/m",
            0.0,
            "integral gain K_i,v: 3 (diagonal) or 9 (row-major) values",
        ),
        gains::gain_spec(
            "kd",
            "N·s²/m",
            0.0,
            "derivative gain K_d,v, on the measured acceleration: 3 or 9 values",
        ),
        gains::limit_spec(
            "integral_limit_m",
            "m",
            10.0,
            "element-wise clamp on the integral of the velocity error",
        ),
        gains::limit_spec(
            "output_limit_n",
            "N",
            gains::NO_OUTPUT_LIMIT,
            "saturation of the force demand per DOF; 1e12 = none",
        ),
        gains::ANTI_WINDUP,
        gains::TRACKING_TIME,
        ParamSpec::number(
            "error_filter_s",
            "s",
            0.0,
            0.0,
            60.0,
            "time constant T_f of a first-order low-pass on the velocity error for the P and I terms; 0 = none",
        ),
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(VelocityPid {
            pid: gains::pid(params, "integral_limit_m", "output_limit_n")?,
            previous: None,
            filter_s: params.f64("error_filter_s")?,
            filtered: None,
        })
    }
}

impl Regulator for VelocityPid {
    fn step(&mut self, input: &RegulatorInput) -> Result<Vec3, PluginError> {
        let dt = gains::step_dt(input.dt_s)?;
        let (active, demand) = gains::setpoints(&input.setpoints.linear, "velocity")?;
        let v = gains::measured(&input.nav.velocity_body_mps, "body velocity")?;
        let rate = match self.previous {
            Some(prev) => -(v - prev) / dt,
            None => Vector3::zeros(),
        };
        self.previous = Some(v);
        let error = demand - v;
        let error = if self.filter_s > 0.0 {
            let k = 1.0 - (-dt / self.filter_s).exp();
            let mut e = self.filtered.unwrap_or(error);
            for i in 0..3 {
                e[i] = if active[i] {
                    e[i] + k * (error[i] - e[i])
                } else {
                    error[i]
                };
            }
            self.filtered = Some(e);
            e
        } else {
            error
        };
        let f = self.pid.step(&error, &rate, active, dt);
        Ok(f.into())
    }

    fn reset(&mut self) {
        self.pid.reset();
        self.previous = None;
        self.filtered = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::*;
    use approx::assert_relative_eq;

    #[test]
    fn eq13_on_worked_numbers() {
        // K_p = diag(100, 200, 300), K_i = diag(10, 0, 0); ν₁,d = [1.2, 0, 0.1], ν̂₁ = [1, 0.1, 0].
        // ṽ = [0.2, −0.1, 0.1]; Δt = 0.5 s → ∫ṽ = [0.1, −0.05, 0.05].
        // f = [100·0.2 + 10·0.1, 200·(−0.1), 300·0.1] = [21, −20, 30] N.
        let mut r = make::<VelocityPid>(r#"{"kp": [100, 200, 300], "ki": [10, 0, 0]}"#);
        let mut i = input(0.5);
        i.setpoints.linear = [
            Setpoint::active(1.2),
            Setpoint::active(0.0),
            Setpoint::active(0.1),
        ];
        i.nav.velocity_body_mps = [1.0, 0.1, 0.0];
        let f = r.step(&i).unwrap();
        assert_relative_eq!(
            Vector3::from(f),
            Vector3::new(21.0, -20.0, 30.0),
            epsilon = 1e-12
        );
        // Sway inactive (Autosub5): its force is 0 and its integral reset.
        i.setpoints.linear[1] = Setpoint::INACTIVE;
        let f = r.step(&i).unwrap();
        // ∫ṽ_x = 0.2 now: f_x = 20 + 2 = 22.
        assert_relative_eq!(
            Vector3::from(f),
            Vector3::new(22.0, 0.0, 30.0),
            epsilon = 1e-12
        );
        assert_eq!(r.integral()[1], 0.0);
    }

    #[test]
    fn derivative_acts_on_the_measurement() {
        // K_p = 0, K_d = diag(50, 0, 0). Surge 1.0 → 1.1 m/s over Δt = 0.5 s: dν̂/dt = 0.2 m/s²,
        // f_x = 50·(−0.2) = −10 N. A set-point step on the same tick adds nothing.
        let mut r = make::<VelocityPid>(r#"{"kp": [0, 0, 0], "kd": [50, 0, 0]}"#);
        let mut i = input(0.5);
        i.setpoints.linear[0] = Setpoint::active(1.0);
        i.nav.velocity_body_mps = [1.0, 0.0, 0.0];
        assert_eq!(r.step(&i).unwrap(), [0.0; 3]);
        i.nav.velocity_body_mps = [1.1, 0.0, 0.0];
        i.setpoints.linear[0] = Setpoint::active(3.0);
        let f = r.step(&i).unwrap();
        assert_relative_eq!(f[0], -10.0, epsilon = 1e-9);
        r.reset();
        assert_eq!(r.step(&i).unwrap(), [0.0; 3]);
    }

    #[test]
    fn error_filter_is_a_first_order_low_pass_on_worked_numbers() {
        // K_p = 100, T_f = 1 s, Δt = 1 s: k = 1 − e^(−1) = 0.632121. ṽ = 1 m/s on the first
        // step starts the filter at 1: f = 100 N. Then ṽ = 0: ṽ_f = e^(−1) = 0.367879 → 36.79 N,
        // then e^(−2) = 0.135335 → 13.53 N. Without the filter the second step gives 0 N.
        let mut r = make::<VelocityPid>(r#"{"kp": [100, 0, 0], "error_filter_s": 1.0}"#);
        let mut i = input(1.0);
        i.setpoints.linear[0] = Setpoint::active(1.0);
        assert_relative_eq!(r.step(&i).unwrap()[0], 100.0, epsilon = 1e-12);
        i.setpoints.linear[0] = Setpoint::active(0.0);
        assert_relative_eq!(r.step(&i).unwrap()[0], 36.787944, epsilon = 1e-6);
        assert_relative_eq!(r.step(&i).unwrap()[0], 13.533528, epsilon = 1e-6);
        // reset forgets the filter: the next step starts at its own error
        r.reset();
        i.setpoints.linear[0] = Setpoint::active(0.5);
        assert_relative_eq!(r.step(&i).unwrap()[0], 50.0, epsilon = 1e-12);
        let mut plain = make::<VelocityPid>(r#"{"kp": [100, 0, 0]}"#);
        i.setpoints.linear[0] = Setpoint::active(1.0);
        plain.step(&i).unwrap();
        i.setpoints.linear[0] = Setpoint::active(0.0);
        assert_eq!(plain.step(&i).unwrap()[0], 0.0);
    }

    #[test]
    fn full_gain_matrix_and_anti_windup() {
        // K_p row-major [[1, 2, 0], [0, 1, 0], [0, 0, 1]], ṽ = [1, 1, 1]: f = [3, 1, 1].
        let mut r = make::<VelocityPid>(r#"{"kp": [1, 2, 0, 0, 1, 0, 0, 0, 1]}"#);
        let mut i = input(1.0);
        i.setpoints.linear = [Setpoint::active(1.0); 3];
        assert_eq!(r.step(&i).unwrap(), [3.0, 1.0, 1.0]);
        // K_i = I, limit 2 m: ṽ = 1 m/s for 5 s gives ∫ = 2, not 5.
        let mut r = make::<VelocityPid>(
            r#"{"kp": [0, 0, 0], "ki": [1, 1, 1], "integral_limit_m": [2, 2, 2]}"#,
        );
        for _ in 0..5 {
            r.step(&i).unwrap();
        }
        assert_eq!(r.integral(), [2.0; 3]);
    }

    #[test]
    fn wrong_gain_count_names_the_parameter() {
        let ctx = Context {
            log: Logger::new(HostServices::SILENT, "t"),
        };
        let p = Params::parse(r#"{"ki": [1, 2, 3, 4]}"#, VelocityPid::PARAMS).unwrap();
        let e = VelocityPid::new(&p, &ctx).err().unwrap();
        assert!(
            e.message.contains("`ki`") && e.message.contains("found 4"),
            "{}",
            e.message
        );
    }

    #[test]
    fn back_calculation_on_a_saturated_surge_demand() {
        // K_p = 100 N·s/m, K_i = 10 N/m, |f_x| ≤ 50 N, T_t = 2 s, Δt = 1 s; ṽ = 1 m/s.
        // v = 100 N → sat 50; ∫ṽ = 0 + 1 + (1/2)·(50 − 100)/10 = −1.5 m; f_x = sat(85) = 50 N.
        let mut r = make::<VelocityPid>(
            r#"{"kp": [100, 0, 0], "ki": [10, 0, 0], "output_limit_n": [50, 0, 0],
                "anti_windup": "back_calculation", "tracking_time_s": 2.0}"#,
        );
        let mut i = input(1.0);
        i.setpoints.linear[0] = Setpoint::active(1.0);
        assert_eq!(r.step(&i).unwrap(), [50.0, 0.0, 0.0]);
        assert_relative_eq!(r.integral()[0], -1.5, epsilon = 1e-12);
    }
}
