//! Standard effector models f = h(u), paper (16), with their inverses, wrapping
//! `seahelm_gnc::effector` (the simulator uses the same models, so allocation and physics see
//! the same forces).
//!
//! | id | input u | force f along f̄ |
//! |---|---|---|
//! | `seahelm.effector.thruster` | shaft speed n, rad/s | k·|n|·n, 0 inside the dead-zone |
//! | `seahelm.effector.control_surface` | deflection δ, rad | ½·ρ·U²·A·C_Lδ·δ |

pub mod control_surface;
pub mod thruster;

pub use control_surface::ControlSurface;
pub use thruster::Thruster;

use seahelm_plugin_api::PluginError;

seahelm_plugin_api::export_plugins! {
    effector: Thruster,
    effector: ControlSurface,
}

pub(crate) fn finite(name: &str, x: f64) -> Result<f64, PluginError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PluginError::invalid_input(format!("{name} is {x}")))
    }
}

/// Input bounds from two parameters; `lo < hi` or an error naming both.
pub(crate) fn bounds(
    lo: f64,
    hi: f64,
    lo_name: &str,
    hi_name: &str,
) -> Result<[f64; 2], PluginError> {
    if lo < hi {
        Ok([lo, hi])
    } else {
        Err(PluginError::invalid_parameter(format!(
            "parameter `{lo_name}` ({lo}) must be below `{hi_name}` ({hi})"
        )))
    }
}

#[cfg(test)]
pub(crate) fn make<T: seahelm_plugin_api::Plugin>(json: &str) -> Result<T, PluginError> {
    use seahelm_plugin_api::*;
    let ctx = Context {
        log: Logger::new(HostServices::SILENT, "test"),
    };
    T::new(&Params::parse(json, T::PARAMS)?, &ctx)
}
