//! Vehicle files (`vehicles/*.yaml`): the parsed model [`VehicleSpec`], its validation, and
//! the derived quantities the simulator, navigation and the TCM builder use.
//!
//! Body frame {b}: SNAME (x forward, y starboard, z down), origin at the CG. Internally all
//! angles are radians; the file's `_deg` keys are converted once, here.

pub mod actuator;
mod error;
pub mod limits;
mod spec;

pub use actuator::ActuatorModel;
pub use error::VehicleError;
pub use spec::*;

use seahelm_gnc::effector::{ControlSurface, Thruster};
use seahelm_plugin_api::{EffectorGeometry, MAX_EFFECTORS};
use serde_saphyr::Location;
use std::path::{Path, PathBuf};

/// Plugin id of the standard thruster model.
pub const THRUSTER_MODEL: &str = "seahelm.effector.thruster";
/// Plugin id of the standard control-surface model.
pub const CONTROL_SURFACE_MODEL: &str = "seahelm.effector.control_surface";
/// The most fixed fins a hull may carry (the plant keeps them in a fixed-size array).
pub const MAX_FIXED_FINS: usize = 8;
/// The modeline every vehicle file starts with.
pub const MODELINE: &str = "# yaml-language-server: $schema=../schemas/vehicle.schema.json";

/// The physics of one effector as the simulator sees it: f = h(u) (16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EffectorPhysics {
    /// u is shaft speed n, rad/s.
    Thruster(Thruster),
    /// u is deflection δ, rad.
    ControlSurface(ControlSurface),
}

/// One effector with SI units resolved (rad, rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Effector {
    pub name: String,
    pub model_id: String,
    pub physics: EffectorPhysics,
    /// r_i from the CG, m, {b}.
    pub position_m: [f64; 3],
    /// Unit f̄_i, {b}.
    pub direction: [f64; 3],
    /// [u_min, u_max], rad/s or rad.
    pub bounds: [f64; 2],
    /// |u̇| limit, rad/s² or rad/s.
    pub rate_limit: f64,
    /// First-order lag T, s.
    pub time_constant_s: f64,
    pub weight: f64,
}

impl Effector {
    /// Position, direction and command bounds in the plugin ABI's form.
    pub fn geometry(&self) -> EffectorGeometry {
        EffectorGeometry {
            position_m: self.position_m,
            direction: self.direction,
            input_min: self.bounds[0],
            input_max: self.bounds[1],
        }
    }

    /// Column t_i = [f̄_i; r_i × f̄_i] of the TCM (17), by [`seahelm_gnc::tcm::tcm_column`].
    pub fn tcm_column(&self) -> [f64; 6] {
        seahelm_gnc::tcm::tcm_column(&self.geometry())
    }

    pub fn is_thruster(&self) -> bool {
        matches!(self.physics, EffectorPhysics::Thruster(_))
    }
}

/// A validated vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// The file as parsed (angles still in degrees), with where each key is written.
    pub spec: Keyed<VehicleSpec>,
    /// Where it was loaded from, when it was.
    pub path: Option<PathBuf>,
    /// Effectors, in file order (index = actuator command index), ≤ MAX_EFFECTORS.
    pub effectors: Vec<Effector>,
    /// E_DOF as flags over [X, Y, Z, K, M, N].
    pub dof_selected: [bool; 6],
}

impl Vehicle {
    /// Reads (a regular file of at most [`seahelm_input::VEHICLE`]), parses and validates a
    /// vehicle file.
    pub fn load(path: impl AsRef<Path>) -> Result<Vehicle, VehicleError> {
        let path = path.as_ref();
        let text = seahelm_input::read_text(path, seahelm_input::VEHICLE).map_err(|source| {
            VehicleError::Io {
                path: path.display().to_string(),
                source,
            }
        })?;
        let mut v = Vehicle::from_yaml(&text, &path.display().to_string())?;
        v.path = Some(path.to_path_buf());
        Ok(v)
    }

    /// Parses and validates YAML text; `origin` names the source in messages.
    pub fn from_yaml(text: &str, origin: &str) -> Result<Vehicle, VehicleError> {
        let spec: Keyed<VehicleSpec> =
            serde_saphyr::from_str(text).map_err(|e| VehicleError::parse(origin, &e))?;
        Vehicle::from_spec(spec, origin)
    }

    /// Validates a parsed spec. Each error is at the key it names, as the spec keeps it
    /// ([`Keyed`]); a key left at its default is not written, and then its parent's key.
    pub fn from_spec(spec: Keyed<VehicleSpec>, origin: &str) -> Result<Vehicle, VehicleError> {
        let bad = |at: Location, field: String, message: String| VehicleError::Invalid {
            path: origin.to_string(),
            line: at.line(),
            column: at.column(),
            field,
            message,
        };
        // `field` (the key path named in the message), written at `at`, checked against
        // the limit of `def`.`key` ([`limits::ALL`]).
        let within = |at: Location, def: &str, key: &str, field: &str, x: f64| {
            limits::of(def, key)
                .check(x)
                .map_err(|m| bad(at, field.to_string(), m))
        };
        // Each item of a numeric list, at the list's key.
        let each = |at: Location, def: &str, key: &str, field: &str, xs: &[f64]| {
            for (i, x) in xs.iter().enumerate() {
                within(at, def, key, &format!("{field}[{i}]"), *x)?;
            }
            Ok::<(), VehicleError>(())
        };
        // A top-level key, and the place of each section's key.
        let top = |key: &str| spec.key_or(key, Location::UNKNOWN);
        let d = &spec.dimensions;
        for (key, x) in [
            ("length_m", d.length_m),
            ("diameter_m", d.diameter_m),
            ("displacement_m3", d.displacement_m3),
            ("depth_rating_m", d.depth_rating_m),
        ] {
            let at = d.key_or(key, top("dimensions"));
            within(at, "Dimensions", key, &format!("dimensions.{key}"), x)?;
        }
        for (key, x) in [
            ("water_density_kgpm3", spec.water_density_kgpm3),
            ("gravity_mps2", spec.gravity_mps2),
        ] {
            within(top(key), "", key, key, x)?;
        }
        let m = &spec.mass;
        let at = |key: &str| m.key_or(key, top("mass"));
        within(
            at("mass_kg"),
            "MassProperties",
            "mass_kg",
            "mass.mass_kg",
            m.mass_kg,
        )?;
        for (key, xs) in [
            ("inertia_kgm2", &m.inertia_kgm2),
            ("cg_m", &m.cg_m),
            ("cb_m", &m.cb_m),
        ] {
            each(at(key), "MassProperties", key, &format!("mass.{key}"), xs)?;
        }
        let a = &spec.added_mass;
        each(
            a.key_or("diagonal", top("added_mass")),
            "AddedMass",
            "diagonal",
            "added_mass.diagonal",
            &a.diagonal,
        )?;
        for (i, c) in a.coupling.iter().enumerate() {
            if c.row == c.col {
                return Err(bad(
                    c.at,
                    format!("added_mass.coupling[{i}]"),
                    "must be off-diagonal (row ≠ col)".into(),
                ));
            }
            within(
                c.key_or("value", c.at),
                "Coupling",
                "value",
                &format!("added_mass.coupling[{i}].value"),
                c.value,
            )?;
        }
        let dm = &spec.damping;
        for (key, xs) in [
            ("linear", &dm.linear[..]),
            ("quadratic", &dm.quadratic[..]),
            ("centre_m", &dm.centre_m[..]),
            ("linear_fade_per_mps", &dm.linear_fade_per_mps[..]),
        ] {
            let at = dm.key_or(key, top("damping"));
            each(at, "Damping", key, &format!("damping.{key}"), xs)?;
        }
        if let Some(h) = &spec.hull {
            for (key, x) in [
                ("lift_area_m2", h.lift_area_m2),
                ("lift_slope_per_rad", h.lift_slope_per_rad),
                ("cross_flow_drag_coefficient", h.cross_flow_drag_coefficient),
                ("lift_centre_x_m", h.lift_centre_x_m),
            ] {
                let at = h.key_or(key, top("hull"));
                within(at, "HullHydrodynamics", key, &format!("hull.{key}"), x)?;
            }
            if h.fixed_fins.len() > MAX_FIXED_FINS {
                return Err(bad(
                    h.key_or("fixed_fins", top("hull")),
                    "hull.fixed_fins".into(),
                    format!(
                        "at most {MAX_FIXED_FINS} fixed fins, got {}",
                        h.fixed_fins.len()
                    ),
                ));
            }
            for (i, fin) in h.fixed_fins.iter().enumerate() {
                let f = |k: &str| format!("hull.fixed_fins[{i}] ({}).{k}", fin.name);
                let at = |k: &str| fin.key_or(k, fin.at);
                let n = fin.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !n.is_finite() || (n - 1.0).abs() > 1e-3 {
                    return Err(bad(
                        at("normal"),
                        f("normal"),
                        format!("must be a unit vector, its length is {n}"),
                    ));
                }
                each(
                    at("position_m"),
                    "FixedFin",
                    "position_m",
                    &f("position_m"),
                    &fin.position_m,
                )?;
                for (key, x) in [
                    ("area_m2", fin.area_m2),
                    ("lift_slope_per_rad", fin.lift_slope_per_rad),
                ] {
                    within(at(key), "FixedFin", key, &f(key), x)?;
                }
            }
        }
        if spec.effectors.is_empty() || spec.effectors.len() > MAX_EFFECTORS {
            return Err(bad(
                top("effectors"),
                "effectors".into(),
                format!(
                    "a vehicle has 1 to {MAX_EFFECTORS} effectors, got {}",
                    spec.effectors.len()
                ),
            ));
        }
        let mut effectors = Vec::with_capacity(spec.effectors.len());
        for (i, e) in spec.effectors.iter().enumerate() {
            let f = |k: &str| format!("effectors[{i}] ({}).{k}", e.name);
            let at = |k: &str| e.key_or(k, e.at);
            if spec.effectors[..i].iter().any(|o| o.name == e.name) {
                return Err(bad(at("name"), f("name"), "duplicate effector name".into()));
            }
            let norm = e.direction.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !norm.is_finite() || (norm - 1.0).abs() > 1e-3 {
                return Err(bad(
                    at("direction"),
                    f("direction"),
                    format!("must be a unit vector, its length is {norm}"),
                ));
            }
            let eff = |key: &str, x: f64| within(at(key), "EffectorSpec", key, &f(key), x);
            each(
                at("position_m"),
                "EffectorSpec",
                "position_m",
                &f("position_m"),
                &e.position_m,
            )?;
            eff("time_constant_s", e.time_constant_s)?;
            eff("weight", e.weight)?;
            for (key, x) in [
                ("input_min_rad_s", e.input_min_rad_s),
                ("input_max_rad_s", e.input_max_rad_s),
                ("rate_limit_rad_s2", e.rate_limit_rad_s2),
                ("input_min_deg", e.input_min_deg),
                ("input_max_deg", e.input_max_deg),
                ("rate_limit_deg_s", e.rate_limit_deg_s),
            ] {
                if let Some(x) = x {
                    eff(key, x)?;
                }
            }
            // A model parameter, at its key (else at `params:`), checked against its limit
            // when it is a standard model's.
            let params_at = at("params");
            let param = |k: &str, x: f64| {
                let key = format!("params.{k}");
                within(
                    e.params.key_or(k, params_at),
                    "EffectorSpec",
                    &key,
                    &f(&key),
                    x,
                )
            };
            let number = |k: &str, default: Option<f64>| -> Result<f64, VehicleError> {
                match e.params.get(k) {
                    Some(v) => v.as_f64().ok_or_else(|| {
                        bad(
                            e.params.key_or(k, params_at),
                            f(&format!("params.{k}")),
                            format!("must be a number, got {v}"),
                        )
                    }),
                    None => default.ok_or_else(|| {
                        bad(params_at, f("params"), format!("missing parameter `{k}`"))
                    }),
                }
            };
            let rad = (e.input_min_rad_s, e.input_max_rad_s, e.rate_limit_rad_s2);
            let deg = (e.input_min_deg, e.input_max_deg, e.rate_limit_deg_s);
            let picked = |given, other, unit, rate_unit| {
                pick(given, other, unit, rate_unit).map_err(|(k, m)| bad(at(&k), f(&k), m))
            };
            let (physics, bounds, rate) = match e.model.as_str() {
                THRUSTER_MODEL => {
                    let k = number("thrust_coefficient_n_s2", None)?;
                    param("thrust_coefficient_n_s2", k)?;
                    let dz = number("dead_zone_rad_s", Some(0.0))?;
                    param("dead_zone_rad_s", dz)?;
                    let (lo, hi, rate) = picked(rad, deg, "rad_s", "rad_s2")?;
                    (
                        EffectorPhysics::Thruster(Thruster { k, dead_zone: dz }),
                        [lo, hi],
                        rate,
                    )
                }
                CONTROL_SURFACE_MODEL => {
                    let area = number("area_m2", None)?;
                    param("area_m2", area)?;
                    let slope = number("lift_slope_per_rad", None)?;
                    param("lift_slope_per_rad", slope)?;
                    let vmin = number("min_speed_m_s", Some(0.2))?;
                    param("min_speed_m_s", vmin)?;
                    let (lo, hi, rate) = picked(deg, rad, "deg", "deg_s")?;
                    (
                        EffectorPhysics::ControlSurface(ControlSurface {
                            area,
                            lift_slope: slope,
                            min_speed: vmin,
                        }),
                        [lo.to_radians(), hi.to_radians()],
                        rate.to_radians(),
                    )
                }
                other => {
                    return Err(bad(
                        at("model"),
                        f("model"),
                        format!(
                            "the built-in simulator models `{THRUSTER_MODEL}` and \
                             `{CONTROL_SURFACE_MODEL}`, not `{other}`"
                        ),
                    ))
                }
            };
            effectors.push(Effector {
                name: e.name.clone(),
                model_id: e.model.clone(),
                physics,
                position_m: e.position_m,
                direction: e.direction.map(|x| x / norm),
                bounds,
                rate_limit: rate,
                time_constant_s: e.time_constant_s,
                weight: e.weight,
            });
        }
        let s = &spec.sensors;
        let sensors_at = top("sensors");
        let under = |name: &str| s.key_or(name, sensors_at);
        // The keys of sensor `name` (the place of each by `key_of`), checked against
        // `def`'s limits.
        let sensor = |name: &str,
                      def: &str,
                      key_of: &dyn Fn(&str) -> Option<Location>,
                      keys: &[(&str, f64)],
                      lists: &[(&str, &[f64])]| {
            for (key, x) in keys {
                let at = key_of(key).unwrap_or(under(name));
                within(at, def, key, &format!("sensors.{name}.{key}"), *x)?;
            }
            for (key, xs) in lists {
                let at = key_of(key).unwrap_or(under(name));
                each(at, def, key, &format!("sensors.{name}.{key}"), xs)?;
            }
            Ok::<(), VehicleError>(())
        };
        let d = &s.depth;
        sensor(
            "depth",
            "DepthSensorSpec",
            &|k| d.key(k),
            &[
                ("rate_hz", d.rate_hz),
                ("noise_std_m", d.noise_std_m),
                ("bias_m", d.bias_m),
                ("latency_s", d.latency_s),
                ("dropout_probability", d.dropout_probability),
            ],
            &[],
        )?;
        let a = &s.ahrs;
        sensor(
            "ahrs",
            "AhrsSpec",
            &|k| a.key(k),
            &[
                ("rate_hz", a.rate_hz),
                ("attitude_noise_std_deg", a.attitude_noise_std_deg),
                ("heading_noise_std_deg", a.heading_noise_std_deg),
                ("heading_bias_deg", a.heading_bias_deg),
                ("rate_noise_std_deg_s", a.rate_noise_std_deg_s),
                ("latency_s", a.latency_s),
                ("dropout_probability", a.dropout_probability),
            ],
            &[],
        )?;
        if let Some(d) = &s.dvl {
            sensor(
                "dvl",
                "DvlSpec",
                &|k| d.key(k),
                &[
                    ("rate_hz", d.rate_hz),
                    ("max_range_m", d.max_range_m),
                    ("min_range_m", d.min_range_m),
                    ("velocity_noise_std_m_s", d.velocity_noise_std_m_s),
                    ("altitude_noise_std_m", d.altitude_noise_std_m),
                    ("latency_s", d.latency_s),
                    ("dropout_probability", d.dropout_probability),
                ],
                &[("velocity_bias_m_s", &d.velocity_bias_m_s)],
            )?;
            // The bottom-lock window must be a window: no altitude would ever lock otherwise.
            if d.min_range_m >= d.max_range_m {
                return Err(bad(
                    d.key_or("min_range_m", under("dvl")),
                    "sensors.dvl.min_range_m".into(),
                    format!(
                        "must be less than max_range_m ({} m), got {} m",
                        d.max_range_m, d.min_range_m
                    ),
                ));
            }
        }
        if let Some(d) = &s.ins {
            sensor(
                "ins",
                "InsSpec",
                &|k| d.key(k),
                &[
                    ("rate_hz", d.rate_hz),
                    ("position_noise_std_m", d.position_noise_std_m),
                    (
                        "position_random_walk_m_sqrt_s",
                        d.position_random_walk_m_sqrt_s,
                    ),
                    ("velocity_noise_std_m_s", d.velocity_noise_std_m_s),
                    ("attitude_noise_std_deg", d.attitude_noise_std_deg),
                    ("heading_noise_std_deg", d.heading_noise_std_deg),
                    ("rate_noise_std_deg_s", d.rate_noise_std_deg_s),
                    ("latency_s", d.latency_s),
                    ("dropout_probability", d.dropout_probability),
                ],
                &[("position_bias_m", &d.position_bias_m)],
            )?;
        }
        if let Some(d) = &s.gps {
            sensor(
                "gps",
                "GpsSpec",
                &|k| d.key(k),
                &[
                    ("rate_hz", d.rate_hz),
                    ("acquisition_time_s", d.acquisition_time_s),
                    ("max_depth_m", d.max_depth_m),
                    ("noise_std_m", d.noise_std_m),
                    ("latency_s", d.latency_s),
                    ("dropout_probability", d.dropout_probability),
                ],
                &[("bias_m", &d.bias_m)],
            )?;
        }
        if let Some(d) = &s.usbl {
            sensor(
                "usbl",
                "UsblSpec",
                &|k| d.key(k),
                &[
                    ("period_s", d.period_s),
                    ("noise_std_m", d.noise_std_m),
                    ("range_noise_fraction", d.range_noise_fraction),
                    ("latency_s", d.latency_s),
                    ("dropout_probability", d.dropout_probability),
                ],
                &[("bias_m", &d.bias_m)],
            )?;
        }
        let fb = &s.actuator_feedback;
        sensor(
            "actuator_feedback",
            "ActuatorFeedbackSpec",
            &|k| fb.key(k),
            &[
                ("surface_noise_std_deg", fb.surface_noise_std_deg),
                ("thruster_noise_std_rad_s", fb.thruster_noise_std_rad_s),
            ],
            &[],
        )?;
        if let Some(h) = &s.actuator_health {
            sensor(
                "actuator_health",
                "ActuatorHealthSpec",
                &|k| h.key(k),
                &[("delay_s", h.delay_s)],
                &[],
            )?;
        }
        let fd = &spec.fault_detection;
        for (key, x) in [
            ("threshold_fraction", fd.threshold_fraction),
            ("debounce_s", fd.debounce_s),
        ] {
            let at = fd.key_or(key, top("fault_detection"));
            within(
                at,
                "FaultDetectionSpec",
                key,
                &format!("fault_detection.{key}"),
                x,
            )?;
        }
        let nav = &spec.navigation;
        for (key, x) in [
            ("complementary_gain", nav.complementary_gain),
            ("sensor_timeout_s", nav.sensor_timeout_s),
            ("drift_rate_dvl_m_s", nav.drift_rate_dvl_m_s),
            ("drift_rate_model_m_s", nav.drift_rate_model_m_s),
        ] {
            let at = nav.key_or(key, top("navigation"));
            within(at, "NavigationSpec", key, &format!("navigation.{key}"), x)?;
        }
        let mut dof_selected = [false; 6];
        for (i, d) in spec.e_dof.iter().enumerate() {
            let (at, d) = (d.referenced, d.value);
            if dof_selected[d.index()] {
                return Err(bad(
                    at,
                    format!("e_dof[{i}]"),
                    format!("{d:?} is listed twice"),
                ));
            }
            dof_selected[d.index()] = true;
        }
        if spec.e_dof.is_empty() {
            return Err(bad(
                top("e_dof"),
                "e_dof".into(),
                "select at least one DOF".into(),
            ));
        }
        for (i, c) in spec.emergency.actuators.iter().enumerate() {
            let f = format!("emergency.actuators[{i}]");
            let Some(e) = effectors.iter().find(|e| e.name == c.effector) else {
                let hint = seahelm_common::suggest::did_you_mean(
                    &c.effector,
                    effectors.iter().map(|e| e.name.as_str()),
                );
                return Err(bad(
                    c.at,
                    f,
                    format!("no effector named `{}`{hint}", c.effector),
                ));
            };
            let value =
                match (e.physics, c.command_rad_s, c.command_deg) {
                    (EffectorPhysics::Thruster(_), Some(v), None) => v,
                    (EffectorPhysics::ControlSurface(_), None, Some(v)) => v.to_radians(),
                    _ => {
                        return Err(bad(
                            c.at,
                            f,
                            format!(
                            "give `command_rad_s` for a thruster or `command_deg` for a control \
                             surface (`{}` is a {})",
                            e.name,
                            if e.is_thruster() { "thruster" } else { "control surface" }
                        ),
                        ))
                    }
                };
            if !(e.bounds[0]..=e.bounds[1]).contains(&value) {
                return Err(bad(
                    c.at,
                    f,
                    format!("command is outside the bounds of `{}`", e.name),
                ));
            }
        }
        for (id, pin) in spec.plugin_pins.iter() {
            if pin.len() != 64 || !pin.bytes().all(|b| b.is_ascii_hexdigit()) {
                return Err(bad(
                    spec.plugin_pins.key_or(id, top("plugin_pins")),
                    format!("plugin_pins.{id}"),
                    "must be 64 hexadecimal digits (SHA-256)".into(),
                ));
            }
        }
        let link = &spec.link;
        let at = |key: &str| link.key_or(key, top("link"));
        if link.isolation == Some(seahelm_common::plugin_slot::Isolation::Process) {
            return Err(bad(
                at("isolation"),
                "link.isolation".into(),
                "a link owns the vehicle's I/O and runs in the executive's process: expected `in_process`, or no isolation"
                    .into(),
            ));
        }
        // The standard link's settings are checked here, by the link's own rules, so that an
        // error points at its line; another link's are its schema's and its own to check.
        if link.plugin == spec::STANDARD_LINK {
            if let Some(e) = &link.endpoint {
                seahelm_common::link_names::check_endpoint(e)
                    .map_err(|e| bad(at("endpoint"), "link.endpoint".into(), e.to_string()))?;
            }
            if link.domain() > spec::MAX_ROS_DOMAIN {
                return Err(bad(
                    at("domain"),
                    "link.domain".into(),
                    format!(
                        "{} is not a ROS domain id: expected 0–{}",
                        link.domain(),
                        spec::MAX_ROS_DOMAIN
                    ),
                ));
            }
            seahelm_common::link_names::check_topic(link.prefix())
                .map_err(|e| bad(at("prefix"), "link.prefix".into(), e.to_string()))?;
        }
        Ok(Vehicle {
            spec,
            path: None,
            effectors,
            dof_selected,
        })
    }

    /// The thrust configuration matrix T of (17)–(18) as fixed-size columns t_i = [f̄_i; r_i ×
    /// f̄_i], one per effector in file order; columns beyond the vehicle's effectors are zero.
    /// Availability is not applied here: the allocation leaves unavailable columns out.
    pub fn tcm_columns(&self) -> [[f64; 6]; MAX_EFFECTORS] {
        let mut out = [[0.0; 6]; MAX_EFFECTORS];
        for (o, e) in out.iter_mut().zip(&self.effectors) {
            *o = e.tcm_column();
        }
        out
    }

    /// The `params` of effector i as the JSON text its model plugin is constructed with
    /// (`None` beyond the vehicle's effectors).
    pub fn effector_params_json(&self, i: usize) -> Option<String> {
        self.spec
            .effectors
            .get(i)
            .map(|e| serde_json::Value::Object((*e.params).clone()).to_string())
    }

    /// Weight W = m·g, N.
    pub fn weight_n(&self) -> f64 {
        self.spec.mass.mass_kg * self.spec.gravity_mps2
    }

    /// Buoyancy B = ρ·g·V, N.
    pub fn buoyancy_n(&self) -> f64 {
        self.spec.water_density_kgpm3
            * self.spec.gravity_mps2
            * self.spec.dimensions.displacement_m3
    }

    /// r_b = CB − CG, m, {b}: the buoyancy's lever arm about the body origin.
    pub fn cb_from_cg_m(&self) -> [f64; 3] {
        let (g, b) = (self.spec.mass.cg_m, self.spec.mass.cb_m);
        [b[0] - g[0], b[1] - g[1], b[2] - g[2]]
    }

    /// Emergency actuator commands, SI (rad/s, rad), by effector index; `None` where the file
    /// gives none (the caller keeps its neutral value).
    pub fn emergency_commands(&self) -> [Option<f64>; MAX_EFFECTORS] {
        let mut out = [None; MAX_EFFECTORS];
        for c in &self.spec.emergency.actuators {
            if let Some(i) = self.effectors.iter().position(|e| e.name == c.effector) {
                out[i] = c.command_rad_s.or(c.command_deg.map(f64::to_radians));
            }
        }
        out
    }

    /// Time constant of the surge speed about `u_mps`, s: the surge equation
    /// (m + X_u̇)·u̇ = X − d_l·u − d_q·|u|·u linearised, τ_u = (m + X_u̇)/(d_l + 2·d_q·|u|)
    /// (mass, added mass and damping of the vehicle file; X_u̇ taken as the positive diagonal
    /// entry as written). 0 when there is no damping to define it.
    pub fn surge_time_constant_s(&self, u_mps: f64) -> f64 {
        let inertia = self.spec.mass.mass_kg + self.spec.added_mass.diagonal[0];
        // d/du of d_l·e^(−c·u)·u + d_q·u²
        let c = self.spec.damping.linear_fade_per_mps[0];
        let u = u_mps.abs();
        let damping = self.spec.damping.linear[0] * (-c * u).exp() * (1.0 - c * u)
            + 2.0 * self.spec.damping.quadratic[0] * u;
        if damping > 0.0 && inertia > 0.0 {
            inertia / damping
        } else {
            0.0
        }
    }

    /// Steady surge speed through the water at which the summed thruster force along +x
    /// balances the surge damping: X_u·e^(−c·u)·u + X_uu·u² = Σ h(n_i)·f̄_i,x (c the linear
    /// fade). This is the navigation's steady-state model (Sec. 4.1) and the physics' own
    /// balance (no hull lift at α = 0). Negative thrust gives the negative root.
    pub fn steady_surge_speed(&self, commands: &[f64]) -> f64 {
        let mut thrust = 0.0;
        for (e, &u) in self.effectors.iter().zip(commands) {
            if let EffectorPhysics::Thruster(t) = e.physics {
                thrust += t.force(u) * e.direction[0];
            }
        }
        let (a, b) = (self.spec.damping.quadratic[0], self.spec.damping.linear[0]);
        let t = thrust.abs();
        let c = self.spec.damping.linear_fade_per_mps[0];
        let u = if a > 0.0 && c > 0.0 {
            // The drag a·u² + b·e^(−c·u)·u grows without bound; bisect between the speed the
            // quadratic term alone would give (an upper bound) and 0.
            let drag = |u: f64| a * u * u + b * (-c * u).exp() * u;
            let (mut lo, mut hi) = (0.0, (t / a).sqrt());
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if drag(mid) < t {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        } else if a > 0.0 {
            (-b + (b * b + 4.0 * a * t).sqrt()) / (2.0 * a)
        } else if b > 0.0 {
            t / b
        } else {
            0.0
        };
        u * thrust.signum()
    }
}

/// Picks one effector's bounds and rate limit from the optional keys of its unit family;
/// an error is (the effector's key it is about, message).
fn pick(
    given: (Option<f64>, Option<f64>, Option<f64>),
    other: (Option<f64>, Option<f64>, Option<f64>),
    unit: &str,
    rate_unit: &str,
) -> Result<(f64, f64, f64), (String, String)> {
    if other.0.is_some() || other.1.is_some() || other.2.is_some() {
        return Err((
            "input_min".into(),
            format!("this effector model takes bounds in `_{unit}` keys, not the other unit's"),
        ));
    }
    let need = |v: Option<f64>, k: String| v.ok_or((k, "missing for this effector model".into()));
    let lo = need(given.0, format!("input_min_{unit}"))?;
    let hi = need(given.1, format!("input_max_{unit}"))?;
    let rate = need(given.2, format!("rate_limit_{rate_unit}"))?;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err((
            format!("input_min_{unit}"),
            format!("need input_min < input_max, got [{lo}, {hi}]"),
        ));
    }
    if !(rate.is_finite() && rate > 0.0) {
        return Err((
            format!("rate_limit_{rate_unit}"),
            format!("must be > 0, got {rate}"),
        ));
    }
    Ok((lo, hi, rate))
}

#[cfg(test)]
mod tests;

/// The JSON Schema (draft-07) of vehicle files, `schemas/vehicle.schema.json`.
pub fn schema() -> serde_json::Value {
    use seahelm_common::schema::{on_value, NoNullDefaults};
    let generator = schemars::generate::SchemaSettings::draft07()
        .with_transform(NoNullDefaults)
        .with_transform(on_value(limits::annotate))
        .into_generator();
    generator.into_root_schema_for::<VehicleSpec>().to_value()
}
