//! Control surface (fin, rudder, sternplane) model of (16), lift only:
//!
//! ```text
//! f = h(δ; U) = ½·ρ·U²·A·C_Lδ·δ            δ = h⁻¹(f; U) = f / (½·ρ·U²·A·C_Lδ)
//! ```
//!
//! δ in rad (positive produces lift along f̄), U the speed of the water past the surface in
//! m/s (`FlowState::speed_mps`; only U² enters, astern flow is not modelled), ρ the density in
//! kg/m³ (`FlowState::density_kgpm3`), A the planform area in m², C_Lδ the lift-curve slope
//! in 1/rad. The force is speed-dependent: the executive recomputes the force bounds
//! h(δ_min), h(δ_max) at the current speed each tick, so the allocation sees the authority
//! shrink as the vehicle slows down.
//!
//! Low-speed rule: the inverse exists for every U > 0, but it diverges as U → 0. Below
//! `min_speed_mps` the surface is treated as having no authority and h⁻¹ returns δ = 0
//! (centred) instead of a huge deflection. The forward map always uses the true U, so the
//! small real lift is not hidden.

use seahelm_gnc::effector as model;
use seahelm_plugin_api::*;

pub struct ControlSurface {
    model: model::ControlSurface,
    bounds: [f64; 2],
}

impl ControlSurface {
    fn flow(flow: &FlowState) -> Result<(f64, f64), PluginError> {
        let u = crate::finite("flow speed", flow.speed_mps)?;
        let rho = crate::finite("water density", flow.density_kgpm3)?;
        if rho <= 0.0 {
            return Err(PluginError::invalid_input(format!(
                "water density must be > 0 kg/m³, found {rho}"
            )));
        }
        Ok((u, rho))
    }
}

impl Plugin for ControlSurface {
    const ID: &'static str = "seahelm.effector.control_surface";
    const ROLE: PluginRole = PluginRole::Effector;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Control surface lift f = 1/2 rho U^2 A C_L delta, speed-dependent, inverse centred below min_speed_mps (16)";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::number("area_m2", "m²", 0.05, 1e-6, 100.0, "planform area A"),
        ParamSpec::number(
            "lift_slope_per_rad",
            "1/rad",
            3.0,
            1e-6,
            100.0,
            "lift-curve slope C_Lδ",
        ),
        ParamSpec::number(
            "min_speed_mps",
            "m/s",
            0.1,
            1e-6,
            10.0,
            "below this flow speed the inverse returns δ = 0",
        ),
        ParamSpec::number(
            "input_min",
            "rad",
            -0.436_332_312_998_582_4,
            -1.6,
            1.6,
            "lowest deflection δ_min (default −25°)",
        ),
        ParamSpec::number(
            "input_max",
            "rad",
            0.436_332_312_998_582_4,
            -1.6,
            1.6,
            "highest deflection δ_max (default 25°)",
        ),
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(ControlSurface {
            model: model::ControlSurface {
                area: params.f64("area_m2")?,
                lift_slope: params.f64("lift_slope_per_rad")?,
                min_speed: params.f64("min_speed_mps")?,
            },
            bounds: crate::bounds(
                params.f64("input_min")?,
                params.f64("input_max")?,
                "input_min",
                "input_max",
            )?,
        })
    }
}

impl Effector for ControlSurface {
    fn force(&self, command: f64, flow: &FlowState) -> Result<f64, PluginError> {
        let (u, rho) = Self::flow(flow)?;
        Ok(self.model.force(crate::finite("command", command)?, u, rho))
    }

    fn command(&self, force: f64, flow: &FlowState) -> Result<f64, PluginError> {
        let (u, rho) = Self::flow(flow)?;
        Ok(self.model.command(crate::finite("force", force)?, u, rho))
    }

    fn input_bounds(&self) -> [f64; 2] {
        self.bounds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn flow(u: f64) -> FlowState {
        FlowState {
            speed_mps: u,
            density_kgpm3: 1025.0,
        }
    }

    #[test]
    fn eq16_lift_on_worked_numbers() {
        // A = 0.1 m², C_Lδ = 3 /rad, ρ = 1025, U = 1.1 m/s (Autosub5's cruise):
        // ½·1025·1.21·0.1·3 = 186.0375 N/rad; δ = 0.2 rad → 37.2075 N.
        let s = crate::make::<ControlSurface>(r#"{"area_m2": 0.1}"#).unwrap();
        assert_relative_eq!(s.force(0.2, &flow(1.1)).unwrap(), 37.2075, epsilon = 1e-9);
        assert_relative_eq!(
            s.command(37.2075, &flow(1.1)).unwrap(),
            0.2,
            epsilon = 1e-12
        );
        // Half the speed, a quarter of the lift: U = 0.55 → 9.301875 N at 0.2 rad.
        assert_relative_eq!(
            s.force(0.2, &flow(0.55)).unwrap(),
            9.301_875,
            epsilon = 1e-9
        );
    }

    #[test]
    fn low_speed_rule_centres_the_surface() {
        let s = crate::make::<ControlSurface>(r#"{"min_speed_mps": 0.2}"#).unwrap();
        assert_eq!(s.command(10.0, &flow(0.19)).unwrap(), 0.0);
        assert_eq!(s.command(10.0, &flow(0.0)).unwrap(), 0.0);
        // At rest the forward map is honestly zero.
        assert_eq!(s.force(0.3, &flow(0.0)).unwrap(), 0.0);
        assert!(s.force(0.3, &flow(f64::NAN)).is_err());
        let mut bad = flow(1.0);
        bad.density_kgpm3 = 0.0;
        assert!(s.command(1.0, &bad).is_err());
    }

    proptest! {
        #[test]
        fn inverse_is_exact_above_min_speed(f in -500.0f64..500.0, u in 0.1f64..3.0) {
            let s = model::ControlSurface { area: 0.05, lift_slope: 3.0, min_speed: 0.1 };
            let d = s.command(f, u, 1025.0);
            prop_assert!((s.force(d, u, 1025.0) - f).abs() <= 1e-9 * (1.0 + f.abs()));
        }
    }
}
