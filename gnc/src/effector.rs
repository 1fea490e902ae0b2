//! Effector models f = h(u) of (16) and their inverses, shared by the effector plugins (the
//! allocation side) and the simulator (the physics side), so both see the same forces.
//!
//! Sign convention: f is the signed force along the effector's positive direction f̄ (15).

/// Propeller or tunnel thruster: f = k·|n|·n, n in rad/s, k in N·s²/rad², with an optional
/// symmetric dead-zone |n| < n₀ in which no thrust is produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thruster {
    /// Thrust coefficient k, N/(rad/s)², > 0.
    pub k: f64,
    /// Dead-zone half-width n₀, rad/s, ≥ 0.
    pub dead_zone: f64,
}

impl Thruster {
    /// f = h(n) = k·|n|·n outside the dead-zone, 0 inside.
    pub fn force(&self, n: f64) -> f64 {
        if n.abs() < self.dead_zone {
            0.0
        } else {
            self.k * n.abs() * n
        }
    }

    /// n = h⁻¹(f) = sign(f)·√(|f|/k). Exact, h(h⁻¹(f)) = f, for every |f| ≥ k·n₀² (the smallest
    /// thrust outside the dead-zone). Smaller demands are unreachable and are rounded to the
    /// nearer of 0 and ±k·n₀², i.e. n = 0 or n = ±n₀.
    pub fn command(&self, f: f64) -> f64 {
        let n = f.signum() * (f.abs() / self.k).sqrt();
        if n.abs() < self.dead_zone {
            let f_min = self.k * self.dead_zone * self.dead_zone;
            if f.abs() * 2.0 >= f_min {
                self.dead_zone * f.signum()
            } else {
                0.0
            }
        } else if f == 0.0 {
            0.0
        } else {
            n
        }
    }
}

/// Control surface (fin, rudder, sternplane): lift f = ½·ρ·U²·A·C_Lδ·δ, δ in rad, with U the
/// speed of the water past the surface (m/s), A the planform area (m²) and C_Lδ the lift-curve
/// slope (1/rad).
///
/// Low speed: below `min_speed` the surface is treated as having no authority for
/// allocation purposes, and its inverse returns δ = 0 (centred) rather than dividing by a
/// vanishing dynamic pressure. The forward map still uses the true U, so the simulator sees
/// the small real lift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlSurface {
    /// Planform area A, m².
    pub area: f64,
    /// Lift-curve slope C_Lδ, 1/rad.
    pub lift_slope: f64,
    /// Speed below which the inverse is undefined and returns 0, m/s, > 0.
    pub min_speed: f64,
}

impl ControlSurface {
    /// ∂f/∂δ = ½·ρ·U²·A·C_Lδ, N/rad.
    pub fn gain(&self, speed: f64, density: f64) -> f64 {
        0.5 * density * speed * speed * self.area * self.lift_slope
    }

    /// f = h(δ) at speed U and density ρ.
    pub fn force(&self, delta: f64, speed: f64, density: f64) -> f64 {
        self.gain(speed, density) * delta
    }

    /// δ = h⁻¹(f) = f / (½ρU²A·C_Lδ) for U ≥ `min_speed`; 0 below it.
    pub fn command(&self, f: f64, speed: f64, density: f64) -> f64 {
        if speed.abs() < self.min_speed {
            return 0.0;
        }
        f / self.gain(speed, density)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn thruster_quadratic_law_on_worked_numbers() {
        let t = Thruster {
            k: 0.02,
            dead_zone: 0.0,
        };
        // 0.02 · |−50| · (−50) = −50 N
        assert_relative_eq!(t.force(-50.0), -50.0);
        assert_relative_eq!(t.command(-50.0), -50.0);
        assert_relative_eq!(t.command(200.0), 100.0);
    }

    #[test]
    fn thruster_inverse_is_exact_outside_the_dead_zone() {
        let t = Thruster {
            k: 0.01,
            dead_zone: 5.0,
        };
        for f in [-90.0, -1.0, -0.25, 0.0, 0.25, 2.0, 40.0] {
            let n = t.command(f);
            assert!(n == 0.0 || n.abs() >= 5.0);
            if f.abs() >= 0.25 {
                assert_relative_eq!(t.force(n), f, max_relative = 1e-12);
            }
        }
        assert_eq!(t.force(4.9), 0.0);
    }

    #[test]
    fn control_surface_lift_on_worked_numbers() {
        // ½ · 1025 · 1.1² · 0.1 · 3.0 = 186.0375 N/rad; at 10° that is 32.4682 N.
        let s = ControlSurface {
            area: 0.1,
            lift_slope: 3.0,
            min_speed: 0.2,
        };
        let d = 10f64.to_radians();
        assert_relative_eq!(s.force(d, 1.1, 1025.0), 186.0375 * d, max_relative = 1e-12);
        assert_relative_eq!(
            s.command(s.force(d, 1.1, 1025.0), 1.1, 1025.0),
            d,
            max_relative = 1e-12
        );
        assert_eq!(s.command(10.0, 0.1, 1025.0), 0.0);
    }
}
