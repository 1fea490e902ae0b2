//! Reading 3×3 gain matrices and per-DOF limits from parameters, and input checks.

use seahelm_gnc::nalgebra::{Matrix3, Vector3};
use seahelm_gnc::pid::Pid3;
use seahelm_plugin_api::{ParamSpec, ParamType, Params, PluginError, Setpoint};

/// A gain parameter: 3 numbers (the diagonal) or 9 (the full matrix, row-major).
pub const fn gain_spec(
    name: &'static str,
    unit: &'static str,
    default: f64,
    description: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        unit,
        description,
        ty: ParamType::Numbers {
            default,
            default_len: 3,
            min_len: 3,
            max_len: 9,
            min: -1.0e9,
            max: 1.0e9,
        },
    }
}

/// A per-DOF limit: exactly 3 non-negative numbers.
pub const fn limit_spec(
    name: &'static str,
    unit: &'static str,
    default: f64,
    description: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        unit,
        description,
        ty: ParamType::Numbers {
            default,
            default_len: 3,
            min_len: 3,
            max_len: 3,
            min: 0.0,
            max: 1.0e12,
        },
    }
}

/// The matrix of a gain parameter: 3 values → diag, 9 → row-major; any other count is
/// rejected naming the parameter.
pub fn matrix(p: &Params, name: &str) -> Result<Matrix3<f64>, PluginError> {
    let v = p.numbers(name);
    match v.len() {
        3 => Ok(Matrix3::from_diagonal(&Vector3::new(v[0], v[1], v[2]))),
        9 => Ok(Matrix3::from_row_slice(&v)),
        n => Err(PluginError::invalid_parameter(format!(
            "parameter `{name}`: expected 3 numbers (diagonal) or 9 (full 3×3, row-major), found {n}"
        ))),
    }
}

/// The PID of a regulator from its `kp`, `ki`, `kd` and limit parameter.
pub fn pid(p: &Params, limit_name: &str) -> Result<Pid3, PluginError> {
    let l = p.numbers(limit_name);
    if l.len() != 3 {
        return Err(PluginError::invalid_parameter(format!(
            "parameter `{limit_name}`: expected 3 numbers, found {}",
            l.len()
        )));
    }
    Ok(Pid3::new(
        matrix(p, "kp")?,
        matrix(p, "ki")?,
        matrix(p, "kd")?,
        Vector3::new(l[0], l[1], l[2]),
    ))
}

/// Active flags and values of three set-points; an active non-finite value is an input error.
pub fn setpoints(sp: &[Setpoint; 3], what: &str) -> Result<([bool; 3], Vector3<f64>), PluginError> {
    let mut active = [false; 3];
    let mut v = Vector3::zeros();
    for i in 0..3 {
        if sp[i].active {
            if !sp[i].value.is_finite() {
                return Err(PluginError::invalid_input(format!(
                    "{what} set-point {i} is {}",
                    sp[i].value
                )));
            }
            active[i] = true;
            v[i] = sp[i].value;
        }
    }
    Ok((active, v))
}

/// A measured 3-vector, rejected when not finite.
pub fn measured(x: &[f64; 3], what: &str) -> Result<Vector3<f64>, PluginError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(Vector3::from(*x))
    } else {
        Err(PluginError::invalid_input(format!("{what} is {x:?}")))
    }
}

/// Δt: finite and > 0.
pub fn step_dt(dt_s: f64) -> Result<f64, PluginError> {
    if dt_s.is_finite() && dt_s > 0.0 {
        Ok(dt_s)
    } else {
        Err(PluginError::invalid_input(format!(
            "dt_s must be finite and > 0 s, found {dt_s}"
        )))
    }
}
