//! Vertical plane, flight-style depth control (Sec. 4.3.2, Fig. 6(a)): a PID on the depth
//! error gives the pitch demand, clamped to the behaviour's pitch limits; heave inactive.
//!
//! Sign: NED, depth positive down, pitch positive nose *up*. A vehicle above its target has
//! d̄ = d_des − d̂ > 0 and must pitch nose *down* to dive, so the demand is the negated PID
//! output:
//!
//! ```text
//! θ_d = clamp(−K·(d̄ + (1/T_i)·∫d̄ dt − T_d·ḋ), θ_min, θ_max),    w_d inactive
//! ```
//!
//! (the derivative term on the measurement, see [`crate::depth_pid`]). Autosub5 runs this
//! with T_i = 135 s and T_d = 0.74 s (Sec. 5.1), the defaults here. On ALR the helm sets
//! θ_min = θ_max during ascents and descents, which overrides the PID (Sec. 5.2).

use crate::depth_pid::DepthPid;
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;

pub struct FlightDepth {
    pid: DepthPid,
}

impl Plugin for FlightDepth {
    const ID: &'static str = "seahelm.guidance.flight_depth";
    const ROLE: PluginRole = PluginRole::GuidanceVertical;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Flight-style depth: PID on the depth error to a pitch demand within the pitch limits (Sec. 4.3.2)";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::number(
            "kp",
            "rad/m",
            0.1,
            0.0,
            10.0,
            "proportional gain K: pitch demand per metre of depth error",
        ),
        ParamSpec::number(
            "ti_s",
            "s",
            135.0,
            0.0,
            1.0e5,
            "integral time T_i (Autosub5: 135 s); 0 disables the integral",
        ),
        ParamSpec::number(
            "td_s",
            "s",
            0.74,
            0.0,
            1.0e3,
            "derivative time T_d (Autosub5: 0.74 s), acting on the measured depth rate",
        ),
        ParamSpec::number(
            "integral_limit_m_s",
            "m·s",
            200.0,
            0.0,
            1.0e6,
            "element-wise clamp on the integral of the depth error (anti-windup)",
        ),
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(FlightDepth {
            pid: DepthPid::from_params(params)?,
        })
    }
}

impl Guidance for FlightDepth {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        let c = &input.constraints;
        let s = self.pid.step(input)?;
        let pitch = crate::clamp_to("pitch limits", -s.output, c.pitch_min_rad, c.pitch_max_rad)?;
        *out = PlaneOutput::INACTIVE;
        out.setpoints.angular[1] = Setpoint::active(pitch);
        out.feedback.depth_error_m = ROption::RSome(s.error_m);
        Ok(())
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

    fn at(depth: f64, target: f64) -> GuidanceInput {
        let mut i = input();
        i.nav.position_ned_m[2] = depth;
        i.nav.velocity_body_mps = [1.5, 0.0, 0.0];
        i.goal.target_depth_m = target;
        i
    }

    #[test]
    fn above_the_target_pitches_nose_down_on_worked_numbers() {
        // K = 0.1 rad/m, T_i = 135 s, T_d = 0.74 s (defaults). d̂ = 100 m, d_des = 105 m:
        // d̄ = +5 m (above the target). Level at 1.5 m/s: ḋ = 0. Δt = 1 s: ∫d̄ = 5 m·s.
        // y = 0.1·(5 + 5/135) = 0.5037037 → θ_d = −0.5037037 rad (nose down), within ±30°.
        let mut g = make::<FlightDepth>("");
        let mut out = PlaneOutput::INACTIVE;
        g.step(&at(100.0, 105.0), &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[1].value, -0.503_703_7, epsilon = 1e-7);
        assert!(out.setpoints.angular[1].active);
        assert!(!out.setpoints.linear[2].active, "heave must be inactive");
        assert_eq!(out.feedback.depth_error_m, ROption::RSome(5.0));
        assert_eq!(out.feedback.range_to_go_m, ROption::RNone);
    }

    #[test]
    fn derivative_on_the_measured_depth_rate() {
        // As above, but already diving at θ = −10°: ḋ = sin 10°·1.5 = 0.2604723 m/s,
        // dd̄/dt = −ḋ. y = 0.1·(5 + 5/135 + 0.74·(−0.2604723)) = 0.4844288 → θ_d = −0.4844288.
        let mut g = make::<FlightDepth>("");
        let mut i = at(100.0, 105.0);
        i.nav.euler_rad[1] = -10f64.to_radians();
        let mut out = PlaneOutput::INACTIVE;
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[1].value, -0.484_428_8, epsilon = 1e-7);
    }

    #[test]
    fn below_the_target_pitches_up_and_the_limits_clamp() {
        let mut g = make::<FlightDepth>(r#"{"ti_s": 0, "td_s": 0}"#);
        let mut out = PlaneOutput::INACTIVE;
        // d̄ = −2 m: y = −0.2 → θ_d = +0.2 rad (nose up).
        g.step(&at(102.0, 100.0), &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[1].value, 0.2, epsilon = 1e-12);
        // d̄ = +50 m: y = 5 rad, clamped to θ_min = −15°.
        let mut i = at(50.0, 100.0);
        i.constraints.pitch_min_rad = -15f64.to_radians();
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[1].value, -15f64.to_radians());
        // ALR's forced ascent: θ_min = θ_max = 30° overrides the PID whatever d̄ is.
        i.constraints.pitch_min_rad = 30f64.to_radians();
        i.constraints.pitch_max_rad = 30f64.to_radians();
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[1].value, 30f64.to_radians());
        // Crossed limits are an input error, not a panic.
        i.constraints.pitch_min_rad = 0.5;
        i.constraints.pitch_max_rad = 0.1;
        assert!(g.step(&i, &mut out).is_err());
    }

    #[test]
    fn integral_accumulates_and_reset_clears_it() {
        // K = 0.1, T_i = 10 s, no D. d̄ = 1 m for 3 s: y = 0.1·(1 + 3/10) = 0.13.
        let mut g = make::<FlightDepth>(r#"{"ti_s": 10, "td_s": 0}"#);
        let mut out = PlaneOutput::INACTIVE;
        for _ in 0..3 {
            g.step(&at(99.0, 100.0), &mut out).unwrap();
        }
        assert_relative_eq!(out.setpoints.angular[1].value, -0.13, epsilon = 1e-12);
        g.reset();
        g.step(&at(99.0, 100.0), &mut out).unwrap();
        assert_relative_eq!(out.setpoints.angular[1].value, -0.11, epsilon = 1e-12);
    }

    #[test]
    fn bad_dt_is_an_input_error() {
        let mut g = make::<FlightDepth>("");
        let mut i = at(0.0, 10.0);
        i.dt_s = 0.0;
        let mut out = PlaneOutput::INACTIVE;
        assert!(g.step(&i, &mut out).is_err());
    }
}
