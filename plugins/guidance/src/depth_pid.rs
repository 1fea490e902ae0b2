//! The depth PID shared by the two vertical modes (Sec. 4.3.2).
//!
//! Standard (ISA) form on the depth error d̄ = d_des − d̂ (m, positive when the vehicle is
//! above its target):
//!
//! ```text
//! y = K·(d̄ + (1/T_i)·∫d̄ dt + T_d·dd̄/dt),    ∫d̄ dt clamped to ±I_max (m·s)
//! ```
//!
//! T_i = 0 means no integral action. The derivative acts on the measurement: dd̄/dt is taken
//! as −ḋ, the depth rate from the navigation state's attitude and body velocity
//! (ḋ = −sθ·u + cθ·sφ·v + cθ·cφ·w), so that a step in d_des (the helm switching profile
//! depth) does not kick the output, and no finite difference is needed.

use seahelm_gnc::attitude::depth_rate;
use seahelm_gnc::pid::Pid;
use seahelm_plugin_api::{GuidanceInput, Params, PluginError};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthPid {
    pid: Pid,
}

/// One step of the depth PID.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthPidStep {
    /// Depth error d̄ = d_des − d̂, m.
    pub error_m: f64,
    /// The unconstrained PID output y (rad for flight, m/s for hover).
    pub output: f64,
}

impl DepthPid {
    /// From the parameters `kp`, `ti_s`, `td_s`, `integral_limit_m_s`.
    pub fn from_params(p: &Params) -> Result<DepthPid, PluginError> {
        Ok(DepthPid {
            pid: Pid::standard(
                p.f64("kp")?,
                p.f64("ti_s")?,
                p.f64("td_s")?,
                p.f64("integral_limit_m_s")?,
            ),
        })
    }

    pub fn step(&mut self, input: &GuidanceInput) -> Result<DepthPidStep, PluginError> {
        let dt = crate::step_dt(input.dt_s)?;
        let d_des = crate::finite("goal.target_depth_m", input.goal.target_depth_m)?;
        let d_hat = crate::finite("nav depth", input.nav.depth_m())?;
        let rate = crate::finite(
            "nav depth rate",
            depth_rate(&input.nav.euler_rad, &input.nav.velocity_body_mps),
        )?;
        let error_m = d_des - d_hat;
        let output = self.pid.step(error_m, -rate, dt);
        Ok(DepthPidStep { error_m, output })
    }

    /// ∫d̄ dt, m·s.
    pub fn integral(&self) -> f64 {
        self.pid.integral()
    }

    pub fn reset(&mut self) {
        self.pid.reset();
    }
}
