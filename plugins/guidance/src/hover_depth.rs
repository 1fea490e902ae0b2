//! Vertical plane, hover-style depth control (Sec. 4.3.2, Fig. 6(b)): a PID on the depth
//! error gives the heave demand, clamped to the heave limits; the pitch demand is active at 0
//! (the vehicle stays level).
//!
//! Sign: body heave w is positive *down* (SNAME z down), and a vehicle above its target has
//! d̄ = d_des − d̂ > 0 and must move down, so the demand is the PID output itself:
//!
//! ```text
//! w_d = clamp(K·(d̄ + (1/T_i)·∫d̄ dt − T_d·ḋ), w_min, w_max),    θ_d = 0 (active)
//! ```
//!
//! (derivative on the measurement, see [`crate::depth_pid`]).

use crate::depth_pid::DepthPid;
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;

pub struct HoverDepth {
    pid: DepthPid,
}

impl Plugin for HoverDepth {
    const ID: &'static str = "seahelm.guidance.hover_depth";
    const ROLE: PluginRole = PluginRole::GuidanceVertical;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Hover-style depth: PID on the depth error to a heave demand within the heave limits, pitch 0 (Sec. 4.3.2)";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::number(
            "kp",
            "1/s",
            0.2,
            0.0,
            100.0,
            "proportional gain K: heave demand (m/s) per metre of depth error",
        ),
        ParamSpec::number(
            "ti_s",
            "s",
            0.0,
            0.0,
            1.0e5,
            "integral time T_i; 0 disables the integral",
        ),
        ParamSpec::number(
            "td_s",
            "s",
            0.0,
            0.0,
            1.0e3,
            "derivative time T_d, acting on the measured depth rate",
        ),
        ParamSpec::number(
            "integral_limit_m_s",
            "m·s",
            50.0,
            0.0,
            1.0e6,
            "element-wise clamp on the integral of the depth error (anti-windup)",
        ),
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(HoverDepth {
            pid: DepthPid::from_params(params)?,
        })
    }
}

impl Guidance for HoverDepth {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        let c = &input.constraints;
        let s = self.pid.step(input)?;
        let heave = crate::clamp_to("heave limits", s.output, c.heave_min_mps, c.heave_max_mps)?;
        *out = PlaneOutput::INACTIVE;
        out.setpoints.linear[2] = Setpoint::active(heave);
        out.setpoints.angular[1] = Setpoint::active(0.0);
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
        i.goal.target_depth_m = target;
        i
    }

    #[test]
    fn heave_down_when_above_the_target_on_worked_numbers() {
        // K = 0.2 /s (default, no I, no D). d̂ = 0 m, d_des = 2 m (AH-1 at 2 m): d̄ = +2 m,
        // w_d = +0.2·2 = 0.4 m/s (down), inside ±0.5 m/s. Pitch active at 0.
        let mut g = make::<HoverDepth>("");
        let mut out = PlaneOutput::INACTIVE;
        g.step(&at(0.0, 2.0), &mut out).unwrap();
        assert_eq!(out.setpoints.linear[2], Setpoint::active(0.4));
        assert_eq!(out.setpoints.angular[1], Setpoint::active(0.0));
        assert_eq!(out.feedback.depth_error_m, ROption::RSome(2.0));
        // d̄ = −5 m: w_d = −1.0 m/s, clamped to w_min = −0.5 m/s (upwards).
        g.step(&at(7.0, 2.0), &mut out).unwrap();
        assert_relative_eq!(out.setpoints.linear[2].value, -0.5);
    }

    #[test]
    fn derivative_damps_the_measured_descent() {
        // K = 0.2, T_d = 2 s: descending level at w = 0.1 m/s → ḋ = 0.1, dd̄/dt = −0.1.
        // d̄ = 1 m: w_d = 0.2·(1 + 2·(−0.1)) = 0.16 m/s.
        let mut g = make::<HoverDepth>(r#"{"td_s": 2}"#);
        let mut i = at(1.0, 2.0);
        i.nav.velocity_body_mps = [0.0, 0.0, 0.1];
        let mut out = PlaneOutput::INACTIVE;
        g.step(&i, &mut out).unwrap();
        assert_relative_eq!(out.setpoints.linear[2].value, 0.16, epsilon = 1e-12);
    }
}
