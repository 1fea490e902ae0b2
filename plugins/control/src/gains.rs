//! Reading 3×3 gain matrices and per-DOF limits from parameters, and input checks.

use seahelm_gnc::nalgebra::{Matrix3, Vector3};
use seahelm_gnc::pid::{AntiWindup, Pid3};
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
/// rejected naming the parameter. A negative diagonal entry is rejected too: on the error
/// convention of (13)/(14) (e = demand − estimate) it is positive feedback on that DOF.
/// Off-diagonal entries (cross-coupling) may have either sign.
pub fn matrix(p: &Params, name: &str) -> Result<Matrix3<f64>, PluginError> {
    let v = p.numbers(name)?;
    let m = match v.len() {
        3 => Matrix3::from_diagonal(&Vector3::new(v[0], v[1], v[2])),
        9 => Matrix3::from_row_slice(&v),
        n => {
            return Err(PluginError::invalid_parameter(format!(
                "parameter `{name}`: expected 3 numbers (diagonal) or 9 (full 3×3, row-major), found {n}"
            )))
        }
    };
    for i in 0..3 {
        if m[(i, i)] < 0.0 {
            return Err(PluginError::invalid_parameter(format!(
                "parameter `{name}`: diagonal entry {i} is {}, expected ≥ 0 (a negative gain on \
                 the error demand − estimate is positive feedback)",
                m[(i, i)]
            )));
        }
    }
    Ok(m)
}

/// "No saturation" for an output limit: the default of the `output_limit_*` parameters.
pub const NO_OUTPUT_LIMIT: f64 = 1.0e12;

/// The anti-windup modes, as the `anti_windup` parameter spells them.
pub const ANTI_WINDUP_MODES: &[&str] = &["clamp", "conditional", "back_calculation"];

/// `anti_windup`: how the integral is protected while the output is saturated.
pub const ANTI_WINDUP: ParamSpec = ParamSpec {
    name: "anti_windup",
    unit: "1",
    description: "clamp: integral clamp only, the paper's default (Sec. 4.4); conditional: \
        hold the integral of a saturated DOF whose error would drive it further; \
        back_calculation: bleed the integral term back to the limit with time `tracking_time_s`",
    ty: ParamType::Choice {
        default: "clamp",
        choices: ANTI_WINDUP_MODES,
    },
};

/// `tracking_time_s`: T_t of back-calculation.
pub const TRACKING_TIME: ParamSpec = ParamSpec::number(
    "tracking_time_s",
    "s",
    10.0,
    1.0e-3,
    1.0e6,
    "back-calculation tracking time T_t (anti_windup: back_calculation only)",
);

/// The PID of a regulator from its `kp`, `ki`, `kd`, integral-limit, `output_limit_name`,
/// `anti_windup` and `tracking_time_s` parameters.
pub fn pid(p: &Params, limit_name: &str, output_limit_name: &str) -> Result<Pid3, PluginError> {
    let three = |name: &str| -> Result<Vector3<f64>, PluginError> {
        let l = p.numbers(name)?;
        if l.len() != 3 {
            return Err(PluginError::invalid_parameter(format!(
                "parameter `{name}`: expected 3 numbers, found {}",
                l.len()
            )));
        }
        Ok(Vector3::new(l[0], l[1], l[2]))
    };
    let anti_windup = match p.str("anti_windup")? {
        "clamp" => AntiWindup::Clamp,
        "conditional" => AntiWindup::Conditional,
        "back_calculation" => AntiWindup::BackCalculation {
            tracking_time_s: p.f64("tracking_time_s")?,
        },
        other => {
            return Err(PluginError::invalid_parameter(format!(
                "parameter `anti_windup`: `{other}` is not one of {ANTI_WINDUP_MODES:?}"
            )))
        }
    };
    // The limit at its default means no saturation at all: +∞, so that a vehicle file
    // without it flies exactly the paper's PID.
    let out = three(output_limit_name)?.map(|l| {
        if l >= NO_OUTPUT_LIMIT {
            f64::INFINITY
        } else {
            l
        }
    });
    Ok(Pid3::new(
        matrix(p, "kp")?,
        matrix(p, "ki")?,
        matrix(p, "kd")?,
        three(limit_name)?,
    )
    .with_saturation(out, anti_windup))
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
