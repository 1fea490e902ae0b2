//! Thruster (propeller or tunnel thruster) model of (16):
//!
//! ```text
//! f = h(n) = k·|n|·n          for |n| ≥ n₀,   0 inside the dead-zone |n| < n₀
//! n = h⁻¹(f) = sign(f)·√(|f|/k)
//! ```
//!
//! n is the shaft speed in rad/s (positive pushes along f̄), f in N, k in N/(rad/s)². The
//! inverse is exact, h(h⁻¹(f)) = f, for |f| ≥ k·n₀²; smaller demands cannot be produced and
//! are rounded to the nearer of 0 and ±k·n₀². It is not clamped to the input bounds: the
//! allocation's clamp (21) does that.
//!
//! Parameters are named after the model's terms (`k`, `dead_zone`, `input_min`,
//! `input_max`); their units are in the schema.

use seahelm_gnc::effector as model;
use seahelm_plugin_api::*;

pub struct Thruster {
    model: model::Thruster,
    bounds: [f64; 2],
}

impl Plugin for Thruster {
    const ID: &'static str = "seahelm.effector.thruster";
    const ROLE: PluginRole = PluginRole::Effector;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Thruster f = k|n|n with an optional dead-zone and its exact inverse (16)";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::number(
            "k",
            "N/(rad/s)²",
            0.01,
            1e-12,
            1.0e3,
            "thrust coefficient k",
        ),
        ParamSpec::number(
            "dead_zone",
            "rad/s",
            0.0,
            0.0,
            1.0e4,
            "dead-zone half-width n₀: no thrust for |n| < n₀",
        ),
        ParamSpec::number(
            "input_min",
            "rad/s",
            -150.0,
            -1.0e5,
            1.0e5,
            "lowest shaft speed command u_min",
        ),
        ParamSpec::number(
            "input_max",
            "rad/s",
            150.0,
            -1.0e5,
            1.0e5,
            "highest shaft speed command u_max",
        ),
    ];

    fn new(params: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(Thruster {
            model: model::Thruster {
                k: params.f64("k")?,
                dead_zone: params.f64("dead_zone")?,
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

impl Effector for Thruster {
    fn force(&self, command: f64, _: &FlowState) -> Result<f64, PluginError> {
        Ok(self.model.force(crate::finite("command", command)?))
    }

    fn command(&self, force: f64, _: &FlowState) -> Result<f64, PluginError> {
        Ok(self.model.command(crate::finite("force", force)?))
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

    const WATER: FlowState = FlowState {
        speed_mps: 1.0,
        density_kgpm3: 1025.0,
    };

    #[test]
    fn eq16_thruster_on_worked_numbers() {
        // k = 0.02: n = 30 rad/s → 0.02·30·30 = 18 N; n = −30 → −18 N; f = 50 N → n = √2500 = 50.
        let t = crate::make::<Thruster>(r#"{"k": 0.02}"#).unwrap();
        assert_relative_eq!(t.force(30.0, &WATER).unwrap(), 18.0, epsilon = 1e-12);
        assert_relative_eq!(t.force(-30.0, &WATER).unwrap(), -18.0, epsilon = 1e-12);
        assert_relative_eq!(t.command(50.0, &WATER).unwrap(), 50.0, epsilon = 1e-12);
        assert_eq!(t.input_bounds(), [-150.0, 150.0]);
    }

    #[test]
    fn dead_zone_and_bad_parameters() {
        // n₀ = 10 rad/s, k = 0.01: smallest thrust k·n₀² = 1 N. 0.4 N → n = 0; 0.6 N → n = n₀.
        let t = crate::make::<Thruster>(r#"{"dead_zone": 10}"#).unwrap();
        assert_eq!(t.force(9.9, &WATER).unwrap(), 0.0);
        assert_eq!(t.command(0.4, &WATER).unwrap(), 0.0);
        assert_eq!(t.command(0.6, &WATER).unwrap(), 10.0);
        assert_eq!(t.command(-0.6, &WATER).unwrap(), -10.0);
        let e = crate::make::<Thruster>(r#"{"input_min": 5, "input_max": 5}"#)
            .err()
            .unwrap();
        assert!(e.message.contains("input_min"), "{}", e.message);
        assert!(t.command(f64::NAN, &WATER).is_err());
    }

    proptest! {
        #[test]
        fn inverse_is_exact_outside_the_dead_zone(f in -5000.0f64..5000.0, k in 0.001f64..1.0, n0 in 0.0f64..20.0) {
            let t = model::Thruster { k, dead_zone: n0 };
            prop_assume!(f.abs() >= k * n0 * n0);
            let n = t.command(f);
            prop_assert!((t.force(n) - f).abs() <= 1e-9 * (1.0 + f.abs()));
        }

        #[test]
        fn force_is_monotone(a in -200.0f64..200.0, b in -200.0f64..200.0) {
            let t = model::Thruster { k: 0.01, dead_zone: 3.0 };
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            prop_assert!(t.force(lo) <= t.force(hi));
        }
    }
}
