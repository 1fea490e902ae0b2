//! The rigid-body plant in Fossen's form (Fossen 2021, Ch. 6–8):
//!
//! M·ν̇ + C_RB(ν)·ν + C_A(ν_r)·ν_r + D(ν_r)·ν_r + g(η) = τ + τ_hull + M_A·ν̇_c,
//!
//! with M = M_RB + M_A, ν_r = ν − ν_c the velocity through the water (irrotational current:
//! ν_c has no angular part), and η̇ = J(η)·ν. Frames: η = [north, east, down m, φ, θ, ψ rad] in
//! {n}; ν = [u, v, w m/s, p, q, r rad/s] in {b} (SNAME), origin at the CG. So M_RB =
//! diag(m, m, m, I_x, I_y, I_z) and only the buoyancy has a lever arm r_b = CB − CG.
//!
//! Simplifications (documented here, where they are made):
//! - M_A and the damping are given about the body origin (the CG), not transformed from the
//!   hull's centre; the CG–CO offsets are centimetres on metre-long hulls.
//! - Effector forces come from `seahelm_gnc::effector` (the allocation side's h(u), (16)). A
//!   control surface also gets the incidence lift of its local flow, −½ρA·C_Lδ·u_r·v_n (what
//!   makes a finned hull stable in yaw and pitch); allocation sees only h(δ).
//! - The hull lift acts at its centre of pressure on the hull's axis (`hull.lift_centre_x_m`),
//!   from the angle of attack at the CG, so its moment about the CG opposes the Munk moment
//!   of C_A when the centre is aft of the CG. The translational damping acts at the hull's
//!   centre of drag
//!   (`damping.centre_m`), so a thrust line off the CG balances it without a couple when the
//!   two are on one line; its linear part fades with speed (`damping.linear_fade_per_mps`).
//! - Energy: νᵀC(ν)ν = 0, damping, cross-flow drag and fin incidence lift only remove
//!   energy, hull lift is perpendicular to the flow. The one exception is the moment of a
//!   hull lift centred off the CG, a function of the angle of attack alone (as the Munk
//!   moment it opposes), which can do work; with the lift at the CG the plant is
//!   energy-consistent (tested).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::{EffectorPhysics, Vehicle};

pub type Vec6 = SVector<f64, 6>;
pub type Mat6 = SMatrix<f64, 6, 6>;
/// State x = [η; ν].
pub type State = SVector<f64, 12>;

/// Strips of the cross-flow drag integral.
const STRIPS: usize = 16;

/// A passive lifting surface (control surface incidence or fixed fin) as the plant sees it.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Fin {
    pub position: Vector3<f64>,
    pub normal: Vector3<f64>,
    /// ½ρ·A·C_Lα, N·s²/m² per rad.
    pub k: f64,
}

/// Effector physics in fixed-size form.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Phys {
    None,
    Thruster(seahelm_gnc::effector::Thruster),
    Surface(seahelm_gnc::effector::ControlSurface),
}

/// Everything constant about the vehicle's dynamics, built once.
#[derive(Debug, Clone)]
pub struct Plant {
    pub(crate) m_rb: Mat6,
    pub(crate) m_a: Mat6,
    pub(crate) m_inv: Mat6,
    pub(crate) inertia: Matrix3<f64>,
    pub(crate) mass: f64,
    pub(crate) d_lin: Vec6,
    pub(crate) d_quad: Vec6,
    /// Fade c_i of the linear damping, exp(−c_i·U_r), 1/(m/s).
    pub(crate) d_fade: Vec6,
    /// Where the translational damping acts, m from the CG.
    pub(crate) d_centre: Vector3<f64>,
    /// x of the hull lift's centre of pressure, m from the CG.
    pub(crate) hull_lift_x: f64,
    pub(crate) weight: f64,
    pub(crate) buoyancy: f64,
    pub(crate) r_b: Vector3<f64>,
    pub(crate) rho: f64,
    pub(crate) diameter: f64,
    /// ½ρ·S·C_Lα of the hull.
    pub(crate) hull_lift_k: f64,
    /// ½ρ·D·C_dc·dx per strip, and the strip centres (x from the CG).
    pub(crate) cross_k: f64,
    pub(crate) strip_x: [f64; STRIPS],
    pub(crate) fixed_fins: [Fin; seahelm_vehicle::MAX_FIXED_FINS],
    pub(crate) n_fixed: usize,
    pub(crate) n: usize,
    pub(crate) phys: [Phys; MAX_EFFECTORS],
    pub(crate) columns: [Vec6; MAX_EFFECTORS],
    pub(crate) surface_fins: [Fin; MAX_EFFECTORS],
}

fn skew_cross(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    a.cross(b)
}

pub use seahelm_gnc::attitude::{rotation, rotation_from};

/// The forces the plant evaluates besides τ from h(u); returned for telemetry and tests.
#[derive(Debug, Clone, Copy, Default)]
pub struct Inputs<'a> {
    /// Actuator positions u_i (rad/s or rad), held over the step.
    pub positions: &'a [f64],
    /// Force multiplier per effector (fault "reduced effectiveness"), 1 = healthy.
    pub effectiveness: &'a [f64],
    /// Current over ground in {n}, [north, east] m/s, and its depth derivative, 1/s.
    pub current_ne: [f64; 2],
    pub current_gradient: [f64; 2],
}

impl Plant {
    /// Builds the plant of a validated vehicle. Fails only if M is singular, which positive
    /// mass and inertia rule out; it is reported rather than unwrapped all the same.
    pub fn new(v: &Vehicle) -> Result<Plant, String> {
        let s = &v.spec;
        let m = s.mass.mass_kg;
        let i = s.mass.inertia_kgm2;
        let m_rb = Mat6::from_diagonal(&Vec6::new(m, m, m, i[0], i[1], i[2]));
        let mut m_a = Mat6::from_diagonal(&Vec6::from_row_slice(&s.added_mass.diagonal));
        for c in &s.added_mass.coupling {
            m_a[(c.row.index(), c.col.index())] = c.value;
            m_a[(c.col.index(), c.row.index())] = c.value;
        }
        let m_inv = (m_rb + m_a)
            .try_inverse()
            .ok_or_else(|| format!("{}: the mass matrix M_RB + M_A is singular", s.name))?;
        let rho = s.water_density_kgpm3;
        let l = s.dimensions.length_m;
        let d = s.dimensions.diameter_m;
        let x_co = -s.mass.cg_m[0];
        let dx = l / STRIPS as f64;
        let mut strip_x = [0.0; STRIPS];
        for (k, x) in strip_x.iter_mut().enumerate() {
            *x = x_co - l / 2.0 + (k as f64 + 0.5) * dx;
        }
        let (hull_lift_k, cross_k) = match &s.hull {
            Some(h) => (
                0.5 * rho * h.lift_area_m2 * h.lift_slope_per_rad,
                0.5 * rho * d * h.cross_flow_drag_coefficient * dx,
            ),
            None => (0.0, 0.0),
        };
        let mut fixed_fins = [Fin::default(); seahelm_vehicle::MAX_FIXED_FINS];
        let mut n_fixed = 0;
        if let Some(h) = &s.hull {
            for f in h.fixed_fins.iter().take(seahelm_vehicle::MAX_FIXED_FINS) {
                fixed_fins[n_fixed] = Fin {
                    position: Vector3::from(f.position_m),
                    normal: Vector3::from(f.normal),
                    k: 0.5 * rho * f.area_m2 * f.lift_slope_per_rad,
                };
                n_fixed += 1;
            }
        }
        let mut phys = [Phys::None; MAX_EFFECTORS];
        let mut columns = [Vec6::zeros(); MAX_EFFECTORS];
        let mut surface_fins = [Fin::default(); MAX_EFFECTORS];
        for (k, e) in v.effectors.iter().enumerate().take(MAX_EFFECTORS) {
            columns[k] = Vec6::from_row_slice(&e.tcm_column());
            phys[k] = match e.physics {
                EffectorPhysics::Thruster(t) => Phys::Thruster(t),
                EffectorPhysics::ControlSurface(c) => {
                    surface_fins[k] = Fin {
                        position: Vector3::from(e.position_m),
                        normal: Vector3::from(e.direction),
                        k: 0.5 * rho * c.area * c.lift_slope,
                    };
                    Phys::Surface(c)
                }
            };
        }
        Ok(Plant {
            m_rb,
            m_a,
            m_inv,
            inertia: Matrix3::from_diagonal(&Vector3::from(i)),
            mass: m,
            d_lin: Vec6::from_row_slice(&s.damping.linear),
            d_quad: Vec6::from_row_slice(&s.damping.quadratic),
            d_fade: Vec6::from_row_slice(&s.damping.linear_fade_per_mps),
            d_centre: Vector3::from(s.damping.centre_m),
            hull_lift_x: s.hull.as_ref().map_or(0.0, |h| h.lift_centre_x_m),
            weight: v.weight_n(),
            buoyancy: v.buoyancy_n(),
            r_b: Vector3::from(v.cb_from_cg_m()),
            rho,
            diameter: d,
            hull_lift_k,
            cross_k,
            strip_x,
            fixed_fins,
            n_fixed,
            n: v.effectors.len().min(MAX_EFFECTORS),
            phys,
            columns,
            surface_fins,
        })
    }

    /// Control surfaces lose authority near the surface (ventilation, free-surface effect):
    /// their forces are scaled by 0.5 at depth 0, rising linearly to 1 at one hull diameter.
    pub fn surface_factor(&self, depth: f64) -> f64 {
        (0.5 + 0.5 * depth / self.diameter).clamp(0.5, 1.0)
    }

    /// Water-relative body velocity ν_r and ν̇_c (the body-frame rate of change of the
    /// current, from rotation and from the depth profile) at state x.
    fn relative(&self, x: &State, r: &Matrix3<f64>, inp: &Inputs) -> (Vec6, Vector3<f64>) {
        let vc_n = Vector3::new(inp.current_ne[0], inp.current_ne[1], 0.0);
        let vc_b = r.transpose() * vc_n;
        let nu = x.fixed_rows::<6>(6);
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        let depth_rate = (r * v)[2];
        let dvc_n = Vector3::new(
            inp.current_gradient[0] * depth_rate,
            inp.current_gradient[1] * depth_rate,
            0.0,
        );
        // d/dt (Rᵀ v_c) = −ω × (Rᵀ v_c) + Rᵀ v̇_c
        let nu_c_dot = -w.cross(&vc_b) + r.transpose() * dvc_n;
        let mut nr = Vec6::zeros();
        nr.copy_from(&nu);
        nr[0] -= vc_b[0];
        nr[1] -= vc_b[1];
        nr[2] -= vc_b[2];
        (nr, nu_c_dot)
    }

    /// Generalised force of the effectors, τ = Σ t_i·f_i, at water-relative velocity ν_r.
    /// Writes each f_i (N, along f̄_i, including the incidence lift) into `forces`.
    pub fn effector_wrench(&self, nr: &Vec6, depth: f64, inp: &Inputs, forces: &mut [f64]) -> Vec6 {
        let mut tau = Vec6::zeros();
        let ur = nr[0];
        let surf = self.surface_factor(depth);
        for k in 0..self.n {
            let u = inp.positions.get(k).copied().unwrap_or(0.0);
            let eff = inp.effectiveness.get(k).copied().unwrap_or(1.0);
            let f = match self.phys[k] {
                Phys::None => 0.0,
                Phys::Thruster(t) => t.force(u),
                Phys::Surface(c) => {
                    let fin = &self.surface_fins[k];
                    let vn = self.local_normal_velocity(nr, fin);
                    surf * (c.force(u, ur.abs(), self.rho) - fin.k * ur.abs() * vn)
                }
            } * eff;
            if let Some(slot) = forces.get_mut(k) {
                *slot = f;
            }
            tau += self.columns[k] * f;
        }
        tau
    }

    /// v_n = f̄ · (v_r + ω × r): the fin's water-relative velocity along its normal.
    fn local_normal_velocity(&self, nr: &Vec6, fin: &Fin) -> f64 {
        let v = Vector3::new(nr[0], nr[1], nr[2]);
        let w = Vector3::new(nr[3], nr[4], nr[5]);
        fin.normal.dot(&(v + w.cross(&fin.position)))
    }

    /// Hull lift, cross-flow drag and fixed-fin lift at ν_r (Fossen 2021, Sec. 8.4).
    pub fn hull_wrench(&self, nr: &Vec6) -> Vec6 {
        let mut tau = Vec6::zeros();
        let (u, v, w, q, r) = (nr[0], nr[1], nr[2], nr[4], nr[5]);
        if self.hull_lift_k > 0.0 {
            // Lift ½ρS·C_Lα·U²·sinα·cosα = k·u·w, perpendicular to the flow (u, w) at the CG,
            // acting at the centre of pressure x_l on the axis: its moment about the CG is
            // M = −x_l·Z (Prestero 2001's body lift moment M_uwl·u·w). Likewise k·u·v with
            // N = x_l·Y. The angle of attack is the CG's, as in Fossen's and Prestero's
            // models: the local flow at x_l would add a rotational damping k·u·x_l² that
            // the hull does not show.
            let xl = self.hull_lift_x;
            let uxz = (u * u + w * w).sqrt();
            if uxz > 1e-9 {
                let l = self.hull_lift_k * u * w;
                let z = -l * u / uxz;
                tau[0] += l * w / uxz;
                tau[2] += z;
                tau[4] -= xl * z;
            }
            let uxy = (u * u + v * v).sqrt();
            if uxy > 1e-9 {
                let l = self.hull_lift_k * u * v;
                let y = -l * u / uxy;
                tau[0] += l * v / uxy;
                tau[1] += y;
                tau[5] += xl * y;
            }
        }
        if self.cross_k > 0.0 {
            for &x in &self.strip_x {
                let vs = v + x * r;
                let ws = w - x * q;
                let y = -self.cross_k * vs * vs.abs();
                let z = -self.cross_k * ws * ws.abs();
                tau[1] += y;
                tau[2] += z;
                tau[4] -= x * z;
                tau[5] += x * y;
            }
        }
        let ur = u.abs();
        for fin in &self.fixed_fins[..self.n_fixed] {
            let f = -fin.k * ur * self.local_normal_velocity(nr, fin);
            let force = fin.normal * f;
            let moment = fin.position.cross(&force);
            tau[0] += force[0];
            tau[1] += force[1];
            tau[2] += force[2];
            tau[3] += moment[0];
            tau[4] += moment[1];
            tau[5] += moment[2];
        }
        tau
    }

    /// Restoring forces g(η) = −[f_W + f_B; r_b × f_B], f_W = Rᵀ[0,0,W], f_B = −Rᵀ[0,0,B].
    pub fn restoring(&self, r: &Matrix3<f64>) -> Vec6 {
        let down = r.transpose() * Vector3::new(0.0, 0.0, 1.0);
        let fw = down * self.weight;
        let fb = -down * self.buoyancy;
        let m = self.r_b.cross(&fb);
        let f = fw + fb;
        -Vec6::new(f[0], f[1], f[2], m[0], m[1], m[2])
    }

    /// C_RB(ν)·ν = [m·ω×v; ω×(I·ω)] about the CG.
    pub fn coriolis_rb(&self, nu: &Vec6) -> Vec6 {
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        let f = skew_cross(&w, &v) * self.mass;
        let m = w.cross(&(self.inertia * w));
        Vec6::new(f[0], f[1], f[2], m[0], m[1], m[2])
    }

    /// C_A(ν_r)·ν_r = [ω×a₁; v×a₁ + ω×a₂], [a₁; a₂] = M_A·ν_r (Fossen 2021, (6.43)).
    pub fn coriolis_a(&self, nr: &Vec6) -> Vec6 {
        let a = self.m_a * nr;
        let a1 = Vector3::new(a[0], a[1], a[2]);
        let a2 = Vector3::new(a[3], a[4], a[5]);
        let v = Vector3::new(nr[0], nr[1], nr[2]);
        let w = Vector3::new(nr[3], nr[4], nr[5]);
        let f = w.cross(&a1);
        let m = v.cross(&a1) + w.cross(&a2);
        Vec6::new(f[0], f[1], f[2], m[0], m[1], m[2])
    }

    /// D(ν_r)·ν_r: per DOF D_l,i·e^(−c_i·U_r)·ν_i + D_q,i·|ν_i|·ν_i, U_r = |v_r|. The force
    /// part is evaluated at the centre of drag r_d from the water velocity there,
    /// v_d = v_r + ω × r_d, and adds its moment r_d × f to the rotational part (about the CG).
    pub fn damping(&self, nr: &Vec6) -> Vec6 {
        let speed = (nr[0] * nr[0] + nr[1] * nr[1] + nr[2] * nr[2]).sqrt();
        let w = Vector3::new(nr[3], nr[4], nr[5]);
        let vd = Vector3::new(nr[0], nr[1], nr[2]) + w.cross(&self.d_centre);
        let mut x = *nr;
        x[0] = vd[0];
        x[1] = vd[1];
        x[2] = vd[2];
        let mut d = Vec6::from_fn(|i, _| {
            let lin = if self.d_fade[i] > 0.0 {
                self.d_lin[i] * (-self.d_fade[i] * speed).exp()
            } else {
                self.d_lin[i]
            };
            lin * x[i] + self.d_quad[i] * x[i].abs() * x[i]
        });
        let m = self.d_centre.cross(&Vector3::new(d[0], d[1], d[2]));
        d[3] += m[0];
        d[4] += m[1];
        d[5] += m[2];
        d
    }

    /// ẋ = f(x, u): the state derivative, and τ of the effectors into `forces`.
    pub fn derivative(&self, x: &State, inp: &Inputs, forces: &mut [f64]) -> State {
        let (sf, cf) = x[3].sin_cos();
        let (st, ct) = x[4].sin_cos();
        let (ss, cs) = x[5].sin_cos();
        let r = rotation_from(sf, cf, st, ct, ss, cs);
        let nu: Vec6 = x.fixed_rows::<6>(6).into_owned();
        let (nr, nu_c_dot) = self.relative(x, &r, inp);
        let tau = self.effector_wrench(&nr, x[2], inp, forces);
        let mut nu_c_dot6 = Vec6::zeros();
        nu_c_dot6[0] = nu_c_dot[0];
        nu_c_dot6[1] = nu_c_dot[1];
        nu_c_dot6[2] = nu_c_dot[2];
        let rhs = tau + self.hull_wrench(&nr)
            - self.coriolis_rb(&nu)
            - self.coriolis_a(&nr)
            - self.damping(&nr)
            - self.restoring(&r)
            + self.m_a * nu_c_dot6;
        let nu_dot = self.m_inv * rhs;
        // η̇ = J(η)ν: ṗ = R·v, Θ̇ = T(Θ)·ω, T singular at θ = ±90° (cos θ guarded).
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let p_dot = r * v;
        let ct = if ct.abs() < 1e-6 {
            1e-6f64.copysign(ct)
        } else {
            ct
        };
        let tt = st / ct;
        let (p, q, rr) = (nu[3], nu[4], nu[5]);
        let mut dx = State::zeros();
        dx[0] = p_dot[0];
        dx[1] = p_dot[1];
        dx[2] = p_dot[2];
        dx[3] = p + sf * tt * q + cf * tt * rr;
        dx[4] = cf * q - sf * rr;
        dx[5] = (sf * q + cf * rr) / ct;
        for i in 0..6 {
            dx[6 + i] = nu_dot[i];
        }
        dx
    }

    /// Kinetic energy ½νᵀ(M_RB + M_A)ν with no current, J.
    pub fn kinetic_energy(&self, nu: &Vec6) -> f64 {
        0.5 * (nu.transpose() * (self.m_rb + self.m_a) * nu)[0]
    }

    /// Potential energy of weight and buoyancy relative to the CG at the surface, J:
    /// U = (B − W)·d + B·(R·r_b)_z (d down, so sinking lowers the weight's energy).
    pub fn potential_energy(&self, x: &State) -> f64 {
        let r = rotation(x[3], x[4], x[5]);
        (self.buoyancy - self.weight) * x[2] + self.buoyancy * (r * self.r_b)[2]
    }
}
