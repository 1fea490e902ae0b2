//! A link plugin (`seahelm_plugin_api::link`) as the flight's [`VehicleIo`], and the one
//! conversion between the executive's readings and the ABI's.
//!
//! The conversions are field for field and lose nothing: a reading crosses the plugin
//! boundary bit for bit (NaN payloads included), so a flight through a link plugin is the
//! flight the link itself delivers.

use crate::{LinkReport, SensorReadings, Truth, VehicleIo, VehicleIoError};
use seahelm_common::events::{EventRecord, Severity};
use seahelm_common::readings::{
    ActuatorHealth, AhrsReading, DepthReading, DvlReading, InsReading, PositionFix,
};
use seahelm_plugin_api::abi_stable::std_types::{RSlice, RStr};
use seahelm_plugin_api::link::{
    LinkAhrs, LinkDepth, LinkDvl, LinkEvent, LinkFailure, LinkFailureKind, LinkFix, LinkHealth,
    LinkIns, LinkSeverity,
};
use seahelm_plugin_api::{LinkBox, LinkReadings, LinkTruth};

/// `$from` as a `$to` whose fields are the same plain values under the same names.
macro_rules! same_fields {
    ($from:expr, $to:ident { $($f:ident),+ $(,)? }) => {
        $to { $($f: $from.$f),+ }
    };
}

/// The readings as they cross the boundary.
pub fn to_abi(r: &SensorReadings) -> LinkReadings {
    let fix = |f: &PositionFix| {
        same_fields!(
            f,
            LinkFix {
                time_s,
                lat_deg,
                lon_deg,
                depth_m
            }
        )
    };
    LinkReadings {
        time_s: r.time_s,
        depth: r
            .depth
            .map(|d| same_fields!(d, LinkDepth { time_s, depth_m }))
            .into(),
        ahrs: r
            .ahrs
            .map(|a| {
                same_fields!(
                    a,
                    LinkAhrs {
                        time_s,
                        euler_rad,
                        rates_radps
                    }
                )
            })
            .into(),
        dvl: r
            .dvl
            .map(|d| {
                same_fields!(
                    d,
                    LinkDvl {
                        time_s,
                        bottom_lock,
                        velocity_body_mps,
                        altitude_m
                    }
                )
            })
            .into(),
        ins: r
            .ins
            .map(|i| {
                same_fields!(
                    i,
                    LinkIns {
                        time_s,
                        valid,
                        lat_deg,
                        lon_deg,
                        depth_m,
                        euler_rad,
                        velocity_body_mps,
                        rates_radps
                    }
                )
            })
            .into(),
        gps: r.gps.as_ref().map(fix).into(),
        usbl: r.usbl.as_ref().map(fix).into(),
        actuator_positions: r.actuator_positions,
        actuator_health: r.actuator_health.map(|h| match h {
            ActuatorHealth::Unreported => LinkHealth::Unreported,
            ActuatorHealth::Ok => LinkHealth::Ok,
            ActuatorHealth::Failed => LinkHealth::Failed,
        }),
        leak: r.leak,
    }
}

/// The readings as the executive reads them.
pub fn from_abi(r: &LinkReadings) -> SensorReadings {
    let fix = |f: &LinkFix| {
        same_fields!(
            f,
            PositionFix {
                time_s,
                lat_deg,
                lon_deg,
                depth_m
            }
        )
    };
    SensorReadings {
        time_s: r.time_s,
        depth: r
            .depth
            .into_option()
            .map(|d| same_fields!(d, DepthReading { time_s, depth_m })),
        ahrs: r.ahrs.into_option().map(|a| {
            same_fields!(
                a,
                AhrsReading {
                    time_s,
                    euler_rad,
                    rates_radps
                }
            )
        }),
        dvl: r.dvl.into_option().map(|d| {
            same_fields!(
                d,
                DvlReading {
                    time_s,
                    bottom_lock,
                    velocity_body_mps,
                    altitude_m
                }
            )
        }),
        ins: r.ins.into_option().map(|i| {
            same_fields!(
                i,
                InsReading {
                    time_s,
                    valid,
                    lat_deg,
                    lon_deg,
                    depth_m,
                    euler_rad,
                    velocity_body_mps,
                    rates_radps
                }
            )
        }),
        gps: r.gps.as_ref().into_option().map(fix),
        usbl: r.usbl.as_ref().into_option().map(fix),
        actuator_positions: r.actuator_positions,
        actuator_health: r.actuator_health.map(|h| match h {
            LinkHealth::Unreported => ActuatorHealth::Unreported,
            LinkHealth::Ok => ActuatorHealth::Ok,
            LinkHealth::Failed => ActuatorHealth::Failed,
        }),
        leak: r.leak,
    }
}

/// A true state as it crosses the boundary.
pub fn truth_to_abi(t: &Truth) -> LinkTruth {
    same_fields!(
        t,
        LinkTruth {
            time_s,
            position_ned_m,
            euler_rad,
            velocity_body_mps,
            velocity_water_body_mps,
            angular_velocity_body_radps,
            lat_deg,
            lon_deg,
            seabed_depth_m,
            altitude_m,
            actuator_positions,
            effector_forces_n,
            effector_wrench,
            kinetic_energy_j
        }
    )
}

/// A true state as the executive reads it.
pub fn truth_from_abi(t: &LinkTruth) -> Truth {
    same_fields!(
        t,
        Truth {
            time_s,
            position_ned_m,
            euler_rad,
            velocity_body_mps,
            velocity_water_body_mps,
            angular_velocity_body_radps,
            lat_deg,
            lon_deg,
            seabed_depth_m,
            altitude_m,
            actuator_positions,
            effector_forces_n,
            effector_wrench,
            kinetic_energy_j
        }
    )
}

/// An event as it crosses the boundary.
pub fn event_to_abi(e: &EventRecord) -> LinkEvent {
    LinkEvent {
        t_s: e.t,
        kind: e.kind.into(),
        severity: match e.severity {
            Severity::Info => LinkSeverity::Info,
            Severity::Warning => LinkSeverity::Warning,
            Severity::Error => LinkSeverity::Error,
        },
        detail: e.detail.as_str().into(),
    }
}

/// A link call's failure as the flight reports it.
pub fn failure_from_abi(f: LinkFailure) -> VehicleIoError {
    match f.kind {
        LinkFailureKind::Refused => VehicleIoError::Refused(f.message.into_string()),
        LinkFailureKind::Lost => VehicleIoError::Lost(f.message.into_string()),
    }
}

/// The flight's failure as a link returns it.
pub fn failure_to_abi(e: VehicleIoError) -> LinkFailure {
    match e {
        VehicleIoError::Refused(m) => LinkFailure::refused(m),
        VehicleIoError::Lost(m) => LinkFailure::lost(m),
    }
}

/// A vehicle reached through a link plugin.
pub struct PluginVehicle {
    link: LinkBox,
    /// The last readings that crossed, reused on every tick.
    readings: LinkReadings,
    /// The events of the last tick that had any, in the ABI's form.
    events: Vec<LinkEvent>,
}

impl PluginVehicle {
    /// The vehicle behind an opened link.
    pub fn new(link: LinkBox) -> PluginVehicle {
        PluginVehicle {
            link,
            readings: LinkReadings::EMPTY,
            events: Vec::new(),
        }
    }
}

impl VehicleIo for PluginVehicle {
    fn sense(&mut self, t_s: f64) -> Result<SensorReadings, VehicleIoError> {
        self.readings = LinkReadings::EMPTY;
        self.link
            .sense(t_s, &mut self.readings)
            .into_result()
            .map_err(failure_from_abi)?;
        Ok(from_abi(&self.readings))
    }

    fn actuate(&mut self, t_s: f64, commands: &[f64]) -> Result<(), VehicleIoError> {
        self.link
            .actuate(t_s, RSlice::from_slice(commands))
            .into_result()
            .map_err(failure_from_abi)
    }

    fn advance(&mut self, t_s: f64) -> Result<(), VehicleIoError> {
        self.link
            .advance(t_s)
            .into_result()
            .map_err(failure_from_abi)
    }

    fn truth(&self) -> Option<Truth> {
        self.link.truth().into_option().map(|t| truth_from_abi(&t))
    }

    fn silent_s(&self) -> f64 {
        self.link.silent_s()
    }

    /// The link's figures, read from the JSON object it returns; a link that returns none
    /// that parses has nothing for the summary (and says so in the log).
    fn link_report(&self) -> Option<LinkReport> {
        let text = self.link.measured().into_string();
        match serde_json::from_str::<LinkReport>(&text) {
            Ok(r) => Some(r),
            Err(e) => {
                tracing::warn!("the link plugin's figures are not a link report ({e}): {text}");
                None
            }
        }
    }

    fn report(&mut self, t_s: f64, behaviour: &str, emergency: bool, events: &[EventRecord]) {
        self.events.clear();
        self.events.extend(events.iter().map(event_to_abi));
        self.link.report(
            t_s,
            RStr::from_str(behaviour),
            emergency,
            RSlice::from_slice(&self.events),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_plugin_api::MAX_EFFECTORS;

    fn full() -> SensorReadings {
        let mut health = [ActuatorHealth::Unreported; MAX_EFFECTORS];
        health[1] = ActuatorHealth::Ok;
        health[2] = ActuatorHealth::Failed;
        let mut positions = [0.0; MAX_EFFECTORS];
        for (i, p) in positions.iter_mut().enumerate() {
            *p = 0.1 * i as f64 - 0.35;
        }
        SensorReadings {
            time_s: 12.3,
            depth: Some(DepthReading {
                time_s: 12.25,
                depth_m: 41.5,
            }),
            ahrs: Some(AhrsReading {
                time_s: 12.3,
                euler_rad: [0.01, -0.02, 3.1],
                rates_radps: [0.001, 0.002, -0.003],
            }),
            dvl: Some(DvlReading {
                time_s: 12.2,
                bottom_lock: false,
                velocity_body_mps: [f64::NAN; 3],
                altitude_m: f64::NAN,
            }),
            ins: Some(InsReading {
                time_s: 12.1,
                valid: true,
                lat_deg: 57.1,
                lon_deg: -7.2,
                depth_m: 41.4,
                euler_rad: [0.0, 0.1, -0.2],
                velocity_body_mps: [1.5, 0.01, -0.02],
                rates_radps: [0.0, 0.0, 0.01],
            }),
            gps: Some(PositionFix {
                time_s: 11.0,
                lat_deg: 57.0,
                lon_deg: -7.0,
                depth_m: 0.0,
            }),
            usbl: None,
            actuator_positions: positions,
            actuator_health: health,
            leak: true,
        }
    }

    /// Bit patterns, so that NaN compares with NaN.
    fn bits(r: &SensorReadings) -> String {
        format!("{r:?}")
    }

    #[test]
    fn readings_cross_the_boundary_and_back_unchanged() {
        let r = full();
        let back = from_abi(&to_abi(&r));
        assert_eq!(bits(&back), bits(&r));
        // NaN stays NaN, bit for bit.
        let nan_bits = back.dvl.unwrap().altitude_m.to_bits();
        assert_eq!(nan_bits, f64::NAN.to_bits());
        assert_eq!(
            from_abi(&to_abi(&SensorReadings::EMPTY)),
            SensorReadings::EMPTY
        );
        assert_eq!(from_abi(&LinkReadings::EMPTY), SensorReadings::EMPTY);
    }

    #[test]
    fn a_true_state_crosses_the_boundary_and_back_unchanged() {
        let mut t = Truth::UNKNOWN;
        t.time_s = 3.0;
        t.position_ned_m = [10.0, -20.0, 5.5];
        t.effector_wrench = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let back = truth_from_abi(&truth_to_abi(&t));
        assert_eq!(format!("{back:?}"), format!("{t:?}"));
    }

    #[test]
    fn failures_keep_their_kind_and_words() {
        for e in [
            VehicleIoError::Refused("fin 2 jammed".into()),
            VehicleIoError::Lost("no /clock for 2.0 s".into()),
        ] {
            assert_eq!(failure_from_abi(failure_to_abi(e.clone())), e);
        }
    }
}
