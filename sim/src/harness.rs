//! Test-only closed loop with hand-written P(D) controllers (NOT the GNC plugins): enough to
//! show that the plant can be flown — depth and heading hold on ALR, depth, heading and
//! strafe on AH-1 — and to drive navigation tests over long runs.

use super::{Simulator, Truth};
use seahelm_gnc::angle::wrap_pi;
use seahelm_plugin_api::MAX_EFFECTORS;

/// ALR autopilot: fixed propeller speed; cascaded depth → pitch (P) → sternplanes (PD);
/// heading → rudder (PD). Works on truth.
pub struct AlrAutopilot {
    pub propeller_rad_s: f64,
    pub depth_m: f64,
    pub heading_rad: f64,
}

impl AlrAutopilot {
    pub fn commands(&self, t: &Truth) -> [f64; MAX_EFFECTORS] {
        let mut u = [0.0; MAX_EFFECTORS];
        let [_, theta, psi] = t.euler_rad;
        let [_, q, r] = t.angular_velocity_body_radps;
        let speed = t.velocity_water_body_mps[0].max(0.3);
        // ½ρU²·A·C_Lδ of the ALR planes (0.24 m²) and rudder (0.12 m²)
        let k_planes = 0.5 * 1025.0 * speed * speed * 0.24 * 3.0;
        let k_rudder = 0.5 * 1025.0 * speed * speed * 0.12 * 3.0;
        // deeper target → nose down (θ < 0)
        let theta_d = (-0.1 * (self.depth_m - t.position_ned_m[2])).clamp(-0.5, 0.5);
        let m_d = 1500.0 * (theta_d - theta) - 3000.0 * q;
        // sternplanes: M = +1.7·f
        let lim = 20f64.to_radians();
        u[2] = (m_d / 1.7 / k_planes).clamp(-lim, lim);
        let n_d = 800.0 * wrap_pi(self.heading_rad - psi) - 2000.0 * r;
        // rudder: N = −1.7·f
        u[1] = (n_d / -1.7 / k_rudder).clamp(-lim, lim);
        u[0] = self.propeller_rad_s;
        u
    }
}

/// AH-1 hover autopilot on all six DOFs: PD on depth, roll, pitch, heading; P on the body
/// velocity demand; allocation by the exact inverse of its square TCM.
pub struct Ah1Autopilot {
    pub depth_m: f64,
    pub heading_rad: f64,
    /// Body velocity demand [u, v], m/s.
    pub velocity_mps: [f64; 2],
}

impl Ah1Autopilot {
    pub fn commands(&self, sim: &Simulator, t: &Truth) -> [f64; MAX_EFFECTORS] {
        let v = sim.vehicle();
        let tcm = nalgebra::SMatrix::<f64, 6, 6>::from_fn(|r, c| v.effectors[c].tcm_column()[r]);
        let [phi, theta, psi] = t.euler_rad;
        let [p, q, r] = t.angular_velocity_body_radps;
        let [u, vv, w] = t.velocity_body_mps;
        let depth_err = self.depth_m - t.position_ned_m[2];
        // drag feed-forward from the vehicle file: D_l·v_d + D_q·|v_d|·v_d
        let d = &v.spec.damping;
        let ff = |i: usize, x: f64| d.linear[i] * x + d.quadratic[i] * x.abs() * x;
        let [ud, vd] = self.velocity_mps;
        let tau = nalgebra::Vector6::new(
            ff(0, ud) + 600.0 * (ud - u),
            ff(1, vd) + 800.0 * (vd - vv),
            900.0 * depth_err - 900.0 * w,
            -300.0 * phi - 150.0 * p,
            -500.0 * theta - 250.0 * q,
            300.0 * wrap_pi(self.heading_rad - psi) - 250.0 * r,
        );
        let mut out = [0.0; MAX_EFFECTORS];
        let Some(inv) = tcm.try_inverse() else {
            return out;
        };
        let f = inv * tau;
        for (i, e) in v.effectors.iter().enumerate() {
            if let seahelm_vehicle::EffectorPhysics::Thruster(th) = e.physics {
                out[i] = th.command(f[i]).clamp(e.bounds[0], e.bounds[1]);
            }
        }
        out
    }
}

/// Autosub5 autopilot: both propellers at one speed; altitude → depth demand (like (6)) →
/// pitch (P, ±15°) → X planes (PD); heading → X planes (PD). The planes are mixed so that
/// plane i at angle a_i carries f_i = (M_d cos a_i + N_d sin a_i)/(2·2.6): pure pitch and yaw
/// moments, no roll (Σ cos a = Σ sin a = 0).
pub struct Autosub5Autopilot {
    pub propeller_rad_s: f64,
    pub altitude_m: f64,
    pub heading_rad: f64,
}

impl Autosub5Autopilot {
    pub fn commands(&self, t: &Truth) -> [f64; MAX_EFFECTORS] {
        let mut u = [0.0; MAX_EFFECTORS];
        let [_, theta, psi] = t.euler_rad;
        let [_, q, r] = t.angular_velocity_body_radps;
        let speed = t.velocity_water_body_mps[0].max(0.3);
        let k_plane = 0.5 * 1025.0 * speed * speed * 0.15 * 3.0;
        let depth_d = t.seabed_depth_m - self.altitude_m;
        let lim15 = 15f64.to_radians();
        let theta_d = (-0.05 * (depth_d - t.position_ned_m[2])).clamp(-lim15, lim15);
        let m_d = 6000.0 * (theta_d - theta) - 15000.0 * q;
        let n_d = 3000.0 * wrap_pi(self.heading_rad - psi) - 8000.0 * r;
        let lim = 20f64.to_radians();
        for (k, a_deg) in [-45.0f64, 45.0, 135.0, 225.0].iter().enumerate() {
            let a = a_deg.to_radians();
            let f = (m_d * a.cos() + n_d * a.sin()) / (2.0 * 2.6);
            u[2 + k] = (f / k_plane).clamp(-lim, lim);
        }
        u[0] = self.propeller_rad_s;
        u[1] = self.propeller_rad_s;
        u
    }
}
