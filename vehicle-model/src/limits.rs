//! The range of every numeric key of a vehicle file, declared once: the validator checks
//! values against these declarations ([`Limit::check`]), the JSON Schema's `minimum`,
//! `exclusiveMinimum` and `maximum` are written from them ([`annotate`]), and
//! `seahelm reference` prints them (docs/REFERENCE.md, "Vehicle file ranges").
//!
//! The ranges are physically sensible rather than tight: they admit any real AUV, from a
//! 30 kg REMUS 100 to a ship-launched 100-tonne vehicle, and refuse values that only a typo
//! can give. They also bound what the simulator sizes from the file (a sensor's latency sets
//! the length of its history buffer), so no vehicle file that passes them can make a run
//! allocate more than a few megabytes.

use serde_json::{json, Value};

/// One numeric key: the schema definition and property it is (`def` empty: the file's top
/// level; a `params.` key is an effector model's parameter, not a schema property), its
/// unit and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    pub def: &'static str,
    pub key: &'static str,
    /// The unit as messages show it; empty for plain numbers.
    pub unit: &'static str,
    pub min: f64,
    /// `true`: the minimum itself is excluded (`(min, max]`).
    pub above_min: bool,
    pub max: f64,
}

const fn closed(
    def: &'static str,
    key: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
) -> Limit {
    Limit {
        def,
        key,
        unit,
        min,
        above_min: false,
        max,
    }
}

const fn above(
    def: &'static str,
    key: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
) -> Limit {
    Limit {
        def,
        key,
        unit,
        min,
        above_min: true,
        max,
    }
}

impl Limit {
    /// The range as written in messages and the reference: `(0, 10] s`, `[0, 1]`.
    pub fn range(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "{}{}, {}]{unit}",
            if self.above_min { "(" } else { "[" },
            self.min,
            self.max
        )
    }

    /// The key as written in a vehicle file: `sensors.depth.latency_s`, `effectors[].weight`.
    pub fn path(&self) -> String {
        let section = match self.def {
            "" => "",
            "Dimensions" => "dimensions.",
            "MassProperties" => "mass.",
            "AddedMass" => "added_mass.",
            "Coupling" => "added_mass.coupling[].",
            "Damping" => "damping.",
            "HullHydrodynamics" => "hull.",
            "FixedFin" => "hull.fixed_fins[].",
            "EffectorSpec" => "effectors[].",
            "DepthSensorSpec" => "sensors.depth.",
            "AhrsSpec" => "sensors.ahrs.",
            "DvlSpec" => "sensors.dvl.",
            "InsSpec" => "sensors.ins.",
            "GpsSpec" => "sensors.gps.",
            "UsblSpec" => "sensors.usbl.",
            "ActuatorFeedbackSpec" => "sensors.actuator_feedback.",
            "ActuatorHealthSpec" => "sensors.actuator_health.",
            "FaultDetectionSpec" => "fault_detection.",
            "NavigationSpec" => "navigation.",
            _ => "?.",
        };
        format!("{section}{}", self.key)
    }

    /// Whether `x` is finite and in range.
    pub fn admits(&self, x: f64) -> bool {
        x.is_finite()
            && x <= self.max
            && if self.above_min {
                x > self.min
            } else {
                x >= self.min
            }
    }

    /// `Ok` when `x` is in range, else "must be in RANGE, got x" for the key at `field`.
    pub(crate) fn check(&self, x: f64) -> Result<(), String> {
        if self.admits(x) {
            Ok(())
        } else {
            Err(format!("must be in {}, got {x}", self.range()))
        }
    }
}

/// The limit of `def`.`key`. Every key the validator checks is declared in [`ALL`]; a
/// missing one is a programming error that the table's test catches.
pub(crate) fn of(def: &str, key: &str) -> &'static Limit {
    ALL.iter()
        .find(|l| l.def == def && l.key == key)
        .unwrap_or(&UNDECLARED)
}

/// What [`of`] answers for a key not in [`ALL`]: nothing passes it, so the omission shows
/// on the first vehicle file rather than letting a value through unchecked.
const UNDECLARED: Limit = closed("", "", "", f64::INFINITY, f64::NEG_INFINITY);

/// The longest latency of any sensor, s. A fix two round trips of a long USBL baseline old
/// is still well under it.
pub const MAX_LATENCY_S: f64 = 10.0;

/// Every numeric key of a vehicle file, in file order.
pub const ALL: &[Limit] = &[
    closed("Dimensions", "length_m", "m", 0.1, 50.0),
    closed("Dimensions", "diameter_m", "m", 0.01, 10.0),
    closed("Dimensions", "displacement_m3", "m³", 1.0e-4, 1000.0),
    closed("Dimensions", "depth_rating_m", "m", 1.0, 11_000.0),
    closed("", "water_density_kgpm3", "kg/m³", 950.0, 1100.0),
    closed("", "gravity_mps2", "m/s²", 9.7, 9.9),
    closed("MassProperties", "mass_kg", "kg", 0.1, 1.0e5),
    closed("MassProperties", "inertia_kgm2", "kg·m²", 1.0e-6, 1.0e7),
    closed("MassProperties", "cg_m", "m", -50.0, 50.0),
    closed("MassProperties", "cb_m", "m", -50.0, 50.0),
    closed("AddedMass", "diagonal", "kg or kg·m²", 0.0, 1.0e7),
    closed("Coupling", "value", "kg, kg·m or kg·m²", -1.0e7, 1.0e7),
    closed("Damping", "linear", "N·s/m or N·m·s/rad", 0.0, 1.0e7),
    closed("Damping", "quadratic", "N·s²/m² or N·m·s²/rad²", 0.0, 1.0e7),
    closed("Damping", "centre_m", "m", -50.0, 50.0),
    closed("Damping", "linear_fade_per_mps", "1/(m/s)", 0.0, 20.0),
    closed("HullHydrodynamics", "lift_area_m2", "m²", 0.0, 1000.0),
    closed(
        "HullHydrodynamics",
        "lift_slope_per_rad",
        "1/rad",
        0.0,
        10.0,
    ),
    closed(
        "HullHydrodynamics",
        "cross_flow_drag_coefficient",
        "",
        0.0,
        5.0,
    ),
    closed("HullHydrodynamics", "lift_centre_x_m", "m", -50.0, 50.0),
    closed("FixedFin", "position_m", "m", -50.0, 50.0),
    closed("FixedFin", "area_m2", "m²", 0.0, 100.0),
    closed("FixedFin", "lift_slope_per_rad", "1/rad", 0.0, 10.0),
    closed("EffectorSpec", "position_m", "m", -50.0, 50.0),
    closed("EffectorSpec", "input_min_rad_s", "rad/s", -1.0e4, 1.0e4),
    closed("EffectorSpec", "input_max_rad_s", "rad/s", -1.0e4, 1.0e4),
    above("EffectorSpec", "rate_limit_rad_s2", "rad/s²", 0.0, 1.0e6),
    closed("EffectorSpec", "input_min_deg", "deg", -90.0, 90.0),
    closed("EffectorSpec", "input_max_deg", "deg", -90.0, 90.0),
    above("EffectorSpec", "rate_limit_deg_s", "deg/s", 0.0, 1000.0),
    closed("EffectorSpec", "time_constant_s", "s", 0.0, 60.0),
    above("EffectorSpec", "weight", "", 0.0, 1.0e6),
    above(
        "EffectorSpec",
        "params.thrust_coefficient_n_s2",
        "N·s²/rad²",
        0.0,
        1000.0,
    ),
    closed(
        "EffectorSpec",
        "params.dead_zone_rad_s",
        "rad/s",
        0.0,
        1.0e4,
    ),
    above("EffectorSpec", "params.area_m2", "m²", 0.0, 100.0),
    above(
        "EffectorSpec",
        "params.lift_slope_per_rad",
        "1/rad",
        0.0,
        10.0,
    ),
    above("EffectorSpec", "params.min_speed_m_s", "m/s", 0.0, 10.0),
    closed("DepthSensorSpec", "rate_hz", "Hz", 0.001, 1000.0),
    closed("DepthSensorSpec", "noise_std_m", "m", 0.0, 100.0),
    closed("DepthSensorSpec", "bias_m", "m", -100.0, 100.0),
    closed("DepthSensorSpec", "latency_s", "s", 0.0, MAX_LATENCY_S),
    closed("DepthSensorSpec", "dropout_probability", "", 0.0, 1.0),
    closed("AhrsSpec", "rate_hz", "Hz", 0.001, 1000.0),
    closed("AhrsSpec", "attitude_noise_std_deg", "deg", 0.0, 90.0),
    closed("AhrsSpec", "heading_noise_std_deg", "deg", 0.0, 180.0),
    closed("AhrsSpec", "heading_bias_deg", "deg", -180.0, 180.0),
    closed("AhrsSpec", "rate_noise_std_deg_s", "deg/s", 0.0, 100.0),
    closed("AhrsSpec", "latency_s", "s", 0.0, MAX_LATENCY_S),
    closed("AhrsSpec", "dropout_probability", "", 0.0, 1.0),
    closed("DvlSpec", "rate_hz", "Hz", 0.001, 1000.0),
    closed("DvlSpec", "max_range_m", "m", 0.1, 1000.0),
    closed("DvlSpec", "min_range_m", "m", 0.0, 1000.0),
    closed("DvlSpec", "velocity_noise_std_m_s", "m/s", 0.0, 10.0),
    closed("DvlSpec", "velocity_bias_m_s", "m/s", -10.0, 10.0),
    closed("DvlSpec", "altitude_noise_std_m", "m", 0.0, 100.0),
    closed("DvlSpec", "latency_s", "s", 0.0, MAX_LATENCY_S),
    closed("DvlSpec", "dropout_probability", "", 0.0, 1.0),
    closed("InsSpec", "rate_hz", "Hz", 0.001, 1000.0),
    closed("InsSpec", "position_noise_std_m", "m", 0.0, 1000.0),
    closed(
        "InsSpec",
        "position_random_walk_m_sqrt_s",
        "m/√s",
        0.0,
        10.0,
    ),
    closed("InsSpec", "position_bias_m", "m", -1000.0, 1000.0),
    closed("InsSpec", "velocity_noise_std_m_s", "m/s", 0.0, 10.0),
    closed("InsSpec", "attitude_noise_std_deg", "deg", 0.0, 90.0),
    closed("InsSpec", "heading_noise_std_deg", "deg", 0.0, 180.0),
    closed("InsSpec", "rate_noise_std_deg_s", "deg/s", 0.0, 100.0),
    closed("InsSpec", "latency_s", "s", 0.0, MAX_LATENCY_S),
    closed("InsSpec", "dropout_probability", "", 0.0, 1.0),
    closed("GpsSpec", "rate_hz", "Hz", 0.001, 1000.0),
    closed("GpsSpec", "acquisition_time_s", "s", 0.0, 3600.0),
    closed("GpsSpec", "max_depth_m", "m", 0.0, 10.0),
    closed("GpsSpec", "noise_std_m", "m", 0.0, 1000.0),
    closed("GpsSpec", "bias_m", "m", -1000.0, 1000.0),
    closed("GpsSpec", "latency_s", "s", 0.0, MAX_LATENCY_S),
    closed("GpsSpec", "dropout_probability", "", 0.0, 1.0),
    closed("UsblSpec", "period_s", "s", 0.1, 3600.0),
    closed("UsblSpec", "noise_std_m", "m", 0.0, 1000.0),
    closed("UsblSpec", "range_noise_fraction", "", 0.0, 1.0),
    closed("UsblSpec", "bias_m", "m", -1000.0, 1000.0),
    closed("UsblSpec", "latency_s", "s", 0.0, MAX_LATENCY_S),
    closed("UsblSpec", "dropout_probability", "", 0.0, 1.0),
    closed(
        "ActuatorFeedbackSpec",
        "surface_noise_std_deg",
        "deg",
        0.0,
        90.0,
    ),
    closed(
        "ActuatorFeedbackSpec",
        "thruster_noise_std_rad_s",
        "rad/s",
        0.0,
        1.0e4,
    ),
    closed("ActuatorHealthSpec", "delay_s", "s", 0.0, 600.0),
    above("FaultDetectionSpec", "threshold_fraction", "", 0.0, 1.0),
    above("FaultDetectionSpec", "debounce_s", "s", 0.0, 3600.0),
    closed("NavigationSpec", "complementary_gain", "", 0.0, 1.0),
    above("NavigationSpec", "sensor_timeout_s", "s", 0.0, 600.0),
    closed("NavigationSpec", "drift_rate_dvl_m_s", "m/s", 0.0, 10.0),
    closed("NavigationSpec", "drift_rate_model_m_s", "m/s", 0.0, 10.0),
];

/// Writes `minimum` (or `exclusiveMinimum`) and `maximum` on every declared property of the
/// vehicle schema; on an array property they go on its items.
pub fn annotate(schema: &mut Value) {
    for l in ALL {
        let props = if l.def.is_empty() {
            schema.get_mut("properties")
        } else {
            schema
                .get_mut("definitions")
                .and_then(|d| d.get_mut(l.def))
                .and_then(|d| d.get_mut("properties"))
        };
        let Some(p) = props.and_then(|p| p.get_mut(l.key)) else {
            continue;
        };
        let target = if p.get("items").is_some() {
            &mut p["items"]
        } else {
            p
        };
        let Some(o) = target.as_object_mut() else {
            continue;
        };
        if l.above_min {
            o.insert("exclusiveMinimum".into(), json!(l.min));
        } else {
            o.insert("minimum".into(), json!(l.min));
        }
        o.insert("maximum".into(), json!(l.max));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_declared_key_is_a_property_of_the_schema_or_a_model_parameter() {
        let s = crate::schema();
        for l in ALL {
            if l.key.starts_with("params.") {
                continue;
            }
            let props = if l.def.is_empty() {
                &s["properties"]
            } else {
                &s["definitions"][l.def]["properties"]
            };
            assert!(
                props.get(l.key).is_some(),
                "{}.{} is not in the vehicle schema",
                l.def,
                l.key
            );
        }
    }

    #[test]
    fn ranges_reach_the_schema_with_open_and_closed_minima() {
        let s = crate::schema();
        let latency = &s["definitions"]["DepthSensorSpec"]["properties"]["latency_s"];
        assert_eq!(latency["minimum"], json!(0.0));
        assert_eq!(latency["maximum"], json!(MAX_LATENCY_S));
        let weight = &s["definitions"]["EffectorSpec"]["properties"]["weight"];
        assert_eq!(weight["exclusiveMinimum"], json!(0.0));
        assert!(weight.get("minimum").is_none());
        let inertia = &s["definitions"]["MassProperties"]["properties"]["inertia_kgm2"];
        assert_eq!(inertia["items"]["maximum"], json!(1.0e7));
    }

    #[test]
    fn bounds_are_inclusive_unless_open_and_never_admit_nan() {
        let l = of("DepthSensorSpec", "latency_s");
        assert!(l.admits(0.0) && l.admits(10.0));
        assert!(!l.admits(10.000001) && !l.admits(-1e-9) && !l.admits(f64::NAN));
        let w = of("EffectorSpec", "weight");
        assert!(!w.admits(0.0) && w.admits(1e-9));
        assert_eq!(w.range(), "(0, 1000000]");
        assert_eq!(l.range(), "[0, 10] s");
        assert!(!of("Nowhere", "nothing").admits(0.0));
        assert_eq!(l.path(), "sensors.depth.latency_s");
        assert!(ALL.iter().all(|l| !l.path().starts_with('?')));
    }
}
