//! Seahelm's sensor readings and actuator commands as the ROS 2 messages of `docs/LINK.md`, and
//! back: what a vehicle process publishes from a reading, and what the executive makes of a
//! message. The frames are converted here, through [`crate::frames`], once.
//!
//! Decoding a message into a reading also checks it: a field that is not finite where a number
//! is required, a quaternion that is not a rotation, a `JointState` that does not name the
//! vehicle's effectors are each an [`Invalid`] of their own kind, so the link can count and log
//! them per kind and nothing of them reaches the navigation.
//!
//! Time: a message's `header.stamp` is ROS time; mission time is measured from an [`Epoch`],
//! the ROS time of the mission's start. Stamps are whole nanoseconds, so a reading's time after
//! a round trip is its time rounded to 1 ns.

use crate::frames;
use crate::msg::{
    Bool, DiagnosticArray, DiagnosticStatus, FluidPressure, Header, Imu, JointState, KeyValue,
    NavSatFix, NavSatStatus, Odometry, PointStamped, Range, Time, TwistWithCovariance,
    TwistWithCovarianceStamped, MAX_STATUSES, MAX_TEXT,
};
use seahelm_common::readings::{
    ActuatorHealth, AhrsReading, DepthReading, DvlReading, InsReading, PositionFix, SensorReadings,
};
use seahelm_plugin_api::link::{LinkEvent, LinkSeverity};
use std::borrow::Cow;

/// Most effectors a vehicle has (the readings' and the commands' array length).
pub const MAX_EFFECTORS: usize = SensorReadings::EMPTY.actuator_positions.len();

/// Why a message was not turned into a reading.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Invalid {
    #[error("`{0}` is not a finite number")]
    NotFinite(&'static str),
    #[error("the orientation is not a unit quaternion")]
    NotARotation,
    #[error("the stamp is outside the range of ROS time this link can express")]
    StampOutOfRange,
    #[error("`{field}` has {got} entries for {names} named effectors")]
    Length {
        field: &'static str,
        got: usize,
        names: usize,
    },
    #[error("effector {index} is named `{got}`, the vehicle file names it `{expected}`")]
    EffectorName {
        index: usize,
        expected: String,
        got: String,
    },
    #[error("the range is NaN or −∞ (REP 117: an erroneous or too-close reading)")]
    Range,
    #[error("status {index} has level {level}; a diagnostic level is 0 (OK), 1 (WARN), 2 (ERROR) or 3 (STALE)")]
    Level { index: usize, level: u8 },
}

/// The ROS time of mission time 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Epoch {
    pub zero_ns: i64,
}

impl Epoch {
    /// Mission time `t_s` as a ROS stamp: the nearest nanosecond.
    pub fn stamp(&self, t_s: f64) -> Result<Time, Invalid> {
        if !t_s.is_finite() || t_s.abs() > 1.0e9 {
            return Err(Invalid::StampOutOfRange);
        }
        let ns = (t_s * 1e9).round() as i64;
        self.zero_ns
            .checked_add(ns)
            .and_then(Time::from_nanos)
            .ok_or(Invalid::StampOutOfRange)
    }

    /// A ROS stamp as mission time, s.
    pub fn mission_time(&self, stamp: Time) -> f64 {
        (stamp.to_nanos() - self.zero_ns) as f64 / 1e9
    }

    fn header(&self, t_s: f64, frame_id: &'static str) -> Result<Header, Invalid> {
        Ok(Header {
            stamp: self.stamp(t_s)?,
            frame_id: Cow::Borrowed(frame_id),
        })
    }
}

fn finite(v: f64, field: &'static str) -> Result<f64, Invalid> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Invalid::NotFinite(field))
    }
}

fn finite3(v: [f64; 3], field: &'static str) -> Result<[f64; 3], Invalid> {
    for c in v {
        finite(c, field)?;
    }
    Ok(v)
}

/// The world frame's and the body frame's ids in `header.frame_id` and `child_frame_id`
/// (REP 105's names).
pub const WORLD_FRAME: &str = "map";
pub const BODY_FRAME: &str = "base_link";

/// A pressure depth as `‹p›/depth`: `point.z` = −depth.
pub fn depth_message(r: &DepthReading, epoch: &Epoch) -> Result<PointStamped, Invalid> {
    Ok(PointStamped {
        header: epoch.header(r.time_s, WORLD_FRAME)?,
        point: [0.0, 0.0, frames::depth_to_up(r.depth_m)],
    })
}

/// `‹p›/depth` as a pressure depth.
pub fn depth_reading(m: &PointStamped, epoch: &Epoch) -> Result<DepthReading, Invalid> {
    Ok(DepthReading {
        time_s: epoch.mission_time(m.header.stamp),
        depth_m: frames::up_to_depth(finite(m.point[2], "point.z")?),
    })
}

/// How a vehicle's absolute pressure becomes a depth: depth = (p − p_surface)/(ρ g).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureModel {
    /// Pressure at the surface, Pa (one standard atmosphere is 101 325 Pa).
    pub surface_pa: f64,
    /// Water density, kg/m³ (sea water ≈ 1025).
    pub density_kgpm3: f64,
    /// Gravity, m/s².
    pub gravity_mps2: f64,
}

/// A pressure depth as `‹p›/pressure`.
pub fn pressure_message(
    r: &DepthReading,
    model: &PressureModel,
    epoch: &Epoch,
) -> Result<FluidPressure, Invalid> {
    Ok(FluidPressure {
        header: epoch.header(r.time_s, BODY_FRAME)?,
        fluid_pressure: model.surface_pa + model.density_kgpm3 * model.gravity_mps2 * r.depth_m,
        variance: 0.0,
    })
}

/// `‹p›/pressure` as a pressure depth.
pub fn depth_from_pressure(
    m: &FluidPressure,
    model: &PressureModel,
    epoch: &Epoch,
) -> Result<DepthReading, Invalid> {
    let p = finite(m.fluid_pressure, "fluid_pressure")?;
    Ok(DepthReading {
        time_s: epoch.mission_time(m.header.stamp),
        depth_m: (p - model.surface_pa) / (model.density_kgpm3 * model.gravity_mps2),
    })
}

/// Covariance whose first element −1 says "not reported" (REP 145).
const NOT_REPORTED: [f64; 9] = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];

/// An AHRS reading as `‹p›/imu` (no specific force: its covariance says "not reported").
pub fn imu_message(r: &AhrsReading, epoch: &Epoch) -> Result<Imu, Invalid> {
    Ok(Imu {
        header: epoch.header(r.time_s, BODY_FRAME)?,
        orientation: frames::orientation_to_ros(r.euler_rad),
        orientation_covariance: [0.0; 9],
        angular_velocity: frames::frd_to_flu(r.rates_radps),
        angular_velocity_covariance: [0.0; 9],
        linear_acceleration: [0.0; 3],
        linear_acceleration_covariance: NOT_REPORTED,
    })
}

/// `‹p›/imu` as an AHRS reading.
pub fn ahrs_reading(m: &Imu, epoch: &Epoch) -> Result<AhrsReading, Invalid> {
    let euler = frames::orientation_from_ros(m.orientation).ok_or(Invalid::NotARotation)?;
    Ok(AhrsReading {
        time_s: epoch.mission_time(m.header.stamp),
        euler_rad: euler,
        rates_radps: frames::flu_to_frd(finite3(m.angular_velocity, "angular_velocity")?),
    })
}

/// The DVL's cone and ranges as it reports them in `‹p›/dvl/altitude`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DvlGeometry {
    pub field_of_view_rad: f32,
    pub min_range_m: f32,
    pub max_range_m: f32,
}

/// A DVL reading as `‹p›/dvl/twist` (only with bottom lock) and `‹p›/dvl/altitude`
/// (+∞ without bottom lock). The altitude travels as `f32`, ROS's type for a range.
pub fn dvl_messages(
    r: &DvlReading,
    geometry: &DvlGeometry,
    epoch: &Epoch,
) -> Result<(Option<TwistWithCovarianceStamped>, Range), Invalid> {
    let header = epoch.header(r.time_s, BODY_FRAME)?;
    let twist = r.bottom_lock.then(|| TwistWithCovarianceStamped {
        header: header.clone(),
        twist: TwistWithCovariance {
            linear: frames::frd_to_flu(r.velocity_body_mps),
            ..TwistWithCovariance::default()
        },
    });
    let range = Range {
        header,
        radiation_type: Range::ULTRASOUND,
        field_of_view: geometry.field_of_view_rad,
        min_range: geometry.min_range_m,
        max_range: geometry.max_range_m,
        range: if r.bottom_lock {
            r.altitude_m as f32
        } else {
            f32::INFINITY
        },
        variance: 0.0,
    };
    Ok((twist, range))
}

/// `‹p›/dvl/altitude`, with the twist of the same stamp if one came, as a DVL reading: bottom
/// lock needs a finite range and the twist; +∞ (no return) is a reading without bottom lock.
pub fn dvl_reading(
    range: &Range,
    twist: Option<&TwistWithCovarianceStamped>,
    epoch: &Epoch,
) -> Result<DvlReading, Invalid> {
    let time_s = epoch.mission_time(range.header.stamp);
    let no_lock = DvlReading {
        time_s,
        bottom_lock: false,
        velocity_body_mps: [f64::NAN; 3],
        altitude_m: f64::NAN,
    };
    if range.range == f32::INFINITY {
        return Ok(no_lock);
    }
    if !range.range.is_finite() {
        return Err(Invalid::Range);
    }
    let Some(twist) = twist else {
        return Ok(no_lock);
    };
    Ok(DvlReading {
        time_s,
        bottom_lock: true,
        velocity_body_mps: frames::flu_to_frd(finite3(twist.twist.linear, "twist.linear")?),
        altitude_m: f64::from(range.range),
    })
}

/// A GPS or USBL fix as `‹p›/gps/fix` or `‹p›/usbl/fix` (altitude = −depth).
pub fn fix_message(r: &PositionFix, epoch: &Epoch) -> Result<NavSatFix, Invalid> {
    Ok(NavSatFix {
        header: epoch.header(r.time_s, BODY_FRAME)?,
        status: NavSatStatus {
            status: NavSatStatus::STATUS_FIX,
            service: NavSatStatus::SERVICE_GPS,
        },
        latitude: r.lat_deg,
        longitude: r.lon_deg,
        altitude: frames::depth_to_up(r.depth_m),
        position_covariance: [0.0; 9],
        position_covariance_type: 0,
    })
}

/// `‹p›/gps/fix` or `‹p›/usbl/fix` as a fix; a message that says "no fix" is no reading.
pub fn fix_reading(m: &NavSatFix, epoch: &Epoch) -> Result<Option<PositionFix>, Invalid> {
    if m.status.status == NavSatStatus::STATUS_NO_FIX {
        return Ok(None);
    }
    Ok(Some(PositionFix {
        time_s: epoch.mission_time(m.header.stamp),
        lat_deg: finite(m.latitude, "latitude")?,
        lon_deg: finite(m.longitude, "longitude")?,
        depth_m: frames::up_to_depth(finite(m.altitude, "altitude")?),
    }))
}

/// An INS solution as `‹p›/ins/odometry` and `‹p›/ins/fix`.
pub fn ins_messages(r: &InsReading, epoch: &Epoch) -> Result<(Odometry, NavSatFix), Invalid> {
    let header = epoch.header(r.time_s, WORLD_FRAME)?;
    let odometry = Odometry {
        header: header.clone(),
        child_frame_id: Cow::Borrowed(BODY_FRAME),
        position: [0.0, 0.0, frames::depth_to_up(r.depth_m)],
        orientation: frames::orientation_to_ros(r.euler_rad),
        pose_covariance: [0.0; 36],
        twist: TwistWithCovariance {
            linear: frames::frd_to_flu(r.velocity_body_mps),
            angular: frames::frd_to_flu(r.rates_radps),
            covariance: [0.0; 36],
        },
    };
    let fix = NavSatFix {
        header,
        status: NavSatStatus {
            status: if r.valid {
                NavSatStatus::STATUS_FIX
            } else {
                NavSatStatus::STATUS_NO_FIX
            },
            service: NavSatStatus::SERVICE_GPS,
        },
        latitude: r.lat_deg,
        longitude: r.lon_deg,
        altitude: frames::depth_to_up(r.depth_m),
        position_covariance: [0.0; 9],
        position_covariance_type: 0,
    };
    Ok((odometry, fix))
}

/// `‹p›/ins/odometry` and the `‹p›/ins/fix` of the same stamp as an INS solution; the fix's
/// "no fix" status is the INS's own "invalid".
pub fn ins_reading(
    odometry: &Odometry,
    fix: &NavSatFix,
    epoch: &Epoch,
) -> Result<InsReading, Invalid> {
    let valid = fix.status.status != NavSatStatus::STATUS_NO_FIX;
    let euler = frames::orientation_from_ros(odometry.orientation).ok_or(Invalid::NotARotation)?;
    Ok(InsReading {
        time_s: epoch.mission_time(odometry.header.stamp),
        valid,
        lat_deg: finite(fix.latitude, "latitude")?,
        lon_deg: finite(fix.longitude, "longitude")?,
        depth_m: frames::up_to_depth(finite(odometry.position[2], "pose.position.z")?),
        euler_rad: euler,
        velocity_body_mps: frames::flu_to_frd(finite3(odometry.twist.linear, "twist.linear")?),
        rates_radps: frames::flu_to_frd(finite3(odometry.twist.angular, "twist.angular")?),
    })
}

/// How an effector's command and measured position travel in a `JointState`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Actuation {
    /// A propeller: shaft speed in `velocity`, rad/s.
    Velocity,
    /// A control surface: deflection in `position`, rad.
    Position,
}

/// One effector of the vehicle file, as the link names it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Effector {
    pub name: String,
    pub actuation: Actuation,
}

/// One value per effector as a `JointState` (`‹p›/effectors/command` or
/// `‹p›/effectors/state`): each effector's value in its own array, NaN in the other.
pub fn joint_state(
    effectors: &[Effector],
    values: &[f64],
    t_s: f64,
    epoch: &Epoch,
) -> Result<JointState, Invalid> {
    let mut m = JointState {
        header: epoch.header(t_s, BODY_FRAME)?,
        ..JointState::default()
    };
    for (e, &v) in effectors.iter().zip(values) {
        m.name.push(e.name.clone());
        let (p, w) = match e.actuation {
            Actuation::Position => (v, f64::NAN),
            Actuation::Velocity => (f64::NAN, v),
        };
        m.position.push(p);
        m.velocity.push(w);
    }
    Ok(m)
}

/// A `JointState` as one value per effector, in the vehicle file's order: the names must be
/// the vehicle's, in its order, and each effector's value finite.
pub fn effector_values(
    m: &JointState,
    effectors: &[Effector],
) -> Result<[f64; MAX_EFFECTORS], Invalid> {
    let names = effectors.len().min(MAX_EFFECTORS);
    for (field, got) in [
        ("name", m.name.len()),
        ("position", m.position.len()),
        ("velocity", m.velocity.len()),
    ] {
        if got != names {
            return Err(Invalid::Length { field, got, names });
        }
    }
    let mut out = [0.0; MAX_EFFECTORS];
    for (i, e) in effectors.iter().take(names).enumerate() {
        if m.name[i] != e.name {
            return Err(Invalid::EffectorName {
                index: i,
                expected: e.name.clone(),
                got: m.name[i].clone(),
            });
        }
        out[i] = match e.actuation {
            Actuation::Position => finite(m.position[i], "position")?,
            Actuation::Velocity => finite(m.velocity[i], "velocity")?,
        };
    }
    Ok(out)
}

/// The health monitors' reports as `‹p›/effectors/health`, one status per effector named as
/// in the vehicle file (`name`, and `hardware_id` the same): level OK (working), ERROR
/// (failed) or STALE (no report). `None` when no effector has a report: a vehicle without
/// monitors publishes nothing.
pub fn health_message(
    effectors: &[Effector],
    health: &[ActuatorHealth],
    t_s: f64,
    epoch: &Epoch,
) -> Result<Option<DiagnosticArray>, Invalid> {
    if health.iter().all(|h| *h == ActuatorHealth::Unreported) {
        return Ok(None);
    }
    let mut m = DiagnosticArray {
        header: epoch.header(t_s, BODY_FRAME)?,
        status: Vec::with_capacity(effectors.len()),
    };
    for (e, h) in effectors.iter().zip(health) {
        let (level, message) = match h {
            ActuatorHealth::Ok => (DiagnosticStatus::OK, "working"),
            ActuatorHealth::Failed => (DiagnosticStatus::ERROR, "failed"),
            ActuatorHealth::Unreported => (DiagnosticStatus::STALE, "no report"),
        };
        m.status.push(DiagnosticStatus {
            level,
            name: e.name.clone(),
            message: message.into(),
            hardware_id: e.name.clone(),
            values: Vec::new(),
        });
    }
    Ok(Some(m))
}

/// The status name of the helm's state on `‹p›/helm/state`.
pub const HELM_STATUS: &str = "seahelm/helm";

/// The helm's state as `‹p›/helm/state`: one status named [`HELM_STATUS`], level OK (ERROR
/// once the emergency is on), message the active behaviour's node path (`idle` when none
/// runs), and the values `behaviour`, `emergency` (`true`/`false`) and `mission_time_s`.
pub fn helm_state_message(
    behaviour: &str,
    emergency: bool,
    t_s: f64,
    epoch: &Epoch,
) -> Result<DiagnosticArray, Invalid> {
    let kv = |key: &str, value: String| KeyValue {
        key: key.into(),
        value,
    };
    Ok(DiagnosticArray {
        header: epoch.header(t_s, BODY_FRAME)?,
        status: vec![DiagnosticStatus {
            level: if emergency {
                DiagnosticStatus::ERROR
            } else {
                DiagnosticStatus::OK
            },
            name: HELM_STATUS.into(),
            message: if behaviour.is_empty() {
                "idle".into()
            } else {
                clipped(behaviour)
            },
            hardware_id: String::new(),
            values: vec![
                kv("behaviour", clipped(behaviour)),
                kv("emergency", emergency.to_string()),
                kv("mission_time_s", format!("{t_s:.1}")),
            ],
        }],
    })
}

/// Events as `‹p›/helm/events`: one status per event, named `seahelm/events/KIND`, its
/// level from the event's severity (info OK, warning WARN, error ERROR), its message the
/// event's detail and the value `mission_time_s`; stamped at the last event's time.
pub fn events_message(events: &[LinkEvent], epoch: &Epoch) -> Result<DiagnosticArray, Invalid> {
    let t_s = events.last().map_or(0.0, |e| e.t_s);
    Ok(DiagnosticArray {
        header: epoch.header(t_s, BODY_FRAME)?,
        status: events
            .iter()
            .take(MAX_STATUSES)
            .map(|e| DiagnosticStatus {
                level: match e.severity {
                    LinkSeverity::Info => DiagnosticStatus::OK,
                    LinkSeverity::Warning => DiagnosticStatus::WARN,
                    LinkSeverity::Error => DiagnosticStatus::ERROR,
                },
                name: format!("seahelm/events/{}", e.kind),
                message: clipped(&e.detail),
                hardware_id: String::new(),
                values: vec![KeyValue {
                    key: "mission_time_s".into(),
                    value: format!("{:.1}", e.t_s),
                }],
            })
            .collect(),
    })
}

/// `text` cut to [`MAX_TEXT`] bytes at a character boundary, as a receiver accepts it.
fn clipped(text: &str) -> String {
    let mut n = text.len().min(MAX_TEXT);
    while !text.is_char_boundary(n) {
        n -= 1;
    }
    text[..n].to_string()
}

/// A `DiagnosticArray` as one report per effector, in the vehicle file's order: one status
/// per effector, named as the vehicle names it, in its order. OK and WARN are working (a
/// warning is not a failure), ERROR failed, STALE no report; any other level is refused.
pub fn effector_health(
    m: &DiagnosticArray,
    effectors: &[Effector],
) -> Result<[ActuatorHealth; MAX_EFFECTORS], Invalid> {
    let names = effectors.len().min(MAX_EFFECTORS);
    if m.status.len() != names {
        return Err(Invalid::Length {
            field: "status",
            got: m.status.len(),
            names,
        });
    }
    let mut out = [ActuatorHealth::Unreported; MAX_EFFECTORS];
    for (i, (e, s)) in effectors.iter().zip(&m.status).enumerate() {
        if s.name != e.name {
            return Err(Invalid::EffectorName {
                index: i,
                expected: e.name.clone(),
                got: s.name.clone(),
            });
        }
        out[i] = match s.level {
            DiagnosticStatus::OK | DiagnosticStatus::WARN => ActuatorHealth::Ok,
            DiagnosticStatus::ERROR => ActuatorHealth::Failed,
            DiagnosticStatus::STALE => ActuatorHealth::Unreported,
            level => return Err(Invalid::Level { index: i, level }),
        };
    }
    Ok(out)
}

/// The leak detector as `‹p›/leak`.
pub fn leak_message(water: bool) -> Bool {
    Bool { data: water }
}

/// The DVL geometry a reading is published with when the vehicle states none; it travels in
/// `‹p›/dvl/altitude` but never changes the reading.
pub const DVL_GEOMETRY: DvlGeometry = DvlGeometry {
    field_of_view_rad: 0.0,
    min_range_m: 0.0,
    max_range_m: f32::INFINITY,
};

/// What the executive makes of `r` once it has crossed the link: every reading through its
/// message(s) and back, with every check the link applies, so that a reading the link would
/// drop is `None` here. Stamps are rounded to the nanosecond, the attitude goes through a
/// quaternion, the DVL altitude through `f32`.
///
/// The built-in simulator's readings pass through this in-process as well, so a flight over the
/// link in lockstep and a flight in-process are the same flight, bit for bit. It allocates
/// nothing.
pub fn as_received(r: &SensorReadings, epoch: &Epoch) -> SensorReadings {
    let fix = |f: &PositionFix| {
        fix_message(f, epoch)
            .and_then(|m| fix_reading(&m, epoch))
            .ok()
            .flatten()
    };
    SensorReadings {
        time_s: r.time_s,
        depth: r.depth.and_then(|d| {
            depth_message(&d, epoch)
                .and_then(|m| depth_reading(&m, epoch))
                .ok()
        }),
        ahrs: r.ahrs.and_then(|a| {
            imu_message(&a, epoch)
                .and_then(|m| ahrs_reading(&m, epoch))
                .ok()
        }),
        dvl: r.dvl.and_then(|d| {
            dvl_messages(&d, &DVL_GEOMETRY, epoch)
                .and_then(|(twist, range)| dvl_reading(&range, twist.as_ref(), epoch))
                .ok()
        }),
        ins: r.ins.and_then(|i| {
            ins_messages(&i, epoch)
                .and_then(|(odometry, fix)| ins_reading(&odometry, &fix, epoch))
                .ok()
        }),
        gps: r.gps.as_ref().and_then(fix),
        usbl: r.usbl.as_ref().and_then(fix),
        actuator_positions: r.actuator_positions,
        actuator_health: r.actuator_health,
        leak: r.leak,
    }
}

#[cfg(test)]
#[path = "readings_tests.rs"]
mod tests;
