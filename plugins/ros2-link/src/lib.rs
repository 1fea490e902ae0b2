//! `seahelm.link.ros2`: the standard vehicle link, ROS 2 over Zenoh with `rmw_zenoh`'s wire
//! conventions (`docs/LINK.md`), as a link plugin (the sixth plugin kind, `docs/PLUGIN_API.md`).
//!
//! The wire is `seahelm-link`'s and the transport `seahelm-zenoh-link`'s; this file is only
//! the plugin boundary: parameters in, readings and the true state out in the ABI's form,
//! commands and the helm's reports in.

use seahelm_link::readings::{Actuation, Effector};
use seahelm_link::topics::Topic;
use seahelm_plugin_api::link::{LinkActuation, LinkEvent, LinkFailure, LinkSetup};
use seahelm_plugin_api::{
    Context, ErrorKind, Link, LinkReadings, LinkTruth, ParamSpec, ParamType, Params, PluginError,
};
use seahelm_vehicle_io::plugin::{failure_to_abi, to_abi, truth_to_abi};
use seahelm_vehicle_io::VehicleIo;
use seahelm_zenoh_link::{timeout, Clocking, Endpoint, LinkOptions, LinkedVehicle, Role};

/// The id of the standard link.
pub const ID: &str = "seahelm.link.ros2";

/// The executive's side of the ROS 2 link.
pub struct Ros2Link {
    vehicle: LinkedVehicle,
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "endpoint",
        unit: "1",
        description: "where the vehicle's Zenoh router or peer listens, tcp/HOST:PORT (`run --connect` sets it)",
        ty: ParamType::Json {
            default: "\"\"",
            schema: r#"{"type":"string"}"#,
        },
    },
    ParamSpec {
        name: "domain",
        unit: "1",
        description: "ROS domain id, as ROS_DOMAIN_ID: the first part of every key on the link",
        ty: ParamType::Integer {
            default: 0,
            min: 0,
            max: 232,
        },
    },
    ParamSpec {
        name: "prefix",
        unit: "1",
        description: "prefix of every topic but /clock, a fully qualified ROS name",
        ty: ParamType::Json {
            default: "\"/seahelm\"",
            schema: r#"{"type":"string"}"#,
        },
    },
];

impl Link for Ros2Link {
    const ID: &'static str = ID;
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const DESCRIPTION: &'static str =
        "ROS 2 over Zenoh (rmw_zenoh's keys, CDR, attachments and liveliness tokens)";
    const PARAMS: &'static [ParamSpec] = PARAMS;

    fn open(params: &Params, setup: &LinkSetup, ctx: &Context) -> Result<Self, PluginError> {
        let text = params.str("endpoint")?;
        if text.is_empty() {
            return Err(PluginError::invalid_parameter(
                "endpoint: no endpoint for the link: name one as tcp/HOST:PORT",
            ));
        }
        let endpoint = Endpoint::parse(text)
            .map_err(|e| PluginError::invalid_parameter(format!("endpoint: {e}")))?;
        let prefix = params.str("prefix")?;
        seahelm_common::link_names::check_topic(prefix)
            .map_err(|e| PluginError::invalid_parameter(format!("prefix: {e}")))?;
        let domain = u32::try_from(params.i64("domain")?)
            .map_err(|_| PluginError::invalid_parameter("domain: not a ROS domain id"))?;
        let options = LinkOptions {
            domain,
            prefix: prefix.to_string(),
            ..LinkOptions::new(endpoint, Role::Connect)
        };
        let effectors: Vec<Effector> = setup
            .effectors
            .iter()
            .map(|e| Effector {
                name: e.name.to_string(),
                actuation: match e.actuation {
                    LinkActuation::Velocity => Actuation::Velocity,
                    LinkActuation::Position => Actuation::Position,
                },
            })
            .collect();
        let r = setup.required;
        let required: Vec<Topic> = [
            (r.depth, Topic::Depth),
            (r.ahrs, Topic::Imu),
            (r.actuator_feedback, Topic::EffectorState),
            (r.dvl, Topic::DvlAltitude),
            (r.ins, Topic::InsFix),
        ]
        .into_iter()
        .filter_map(|(needed, t)| needed.then_some(t))
        .collect();
        let mut vehicle = LinkedVehicle::connect(
            &options,
            if setup.lockstep {
                Clocking::Lockstep
            } else {
                Clocking::RealTime
            },
            effectors,
            &required,
            timeout(setup.startup_timeout_s),
            timeout(setup.link_timeout_s),
        )
        .map_err(|e| PluginError::new(ErrorKind::Internal, e.to_string()))?;
        let log = ctx.log;
        vehicle.warn_with(Box::new(move |m: &str| log.warn(m)));
        Ok(Ros2Link { vehicle })
    }

    fn sense(&mut self, t_s: f64, out: &mut LinkReadings) -> Result<(), LinkFailure> {
        *out = to_abi(&self.vehicle.sense(t_s).map_err(failure_to_abi)?);
        Ok(())
    }

    fn actuate(&mut self, t_s: f64, commands: &[f64]) -> Result<(), LinkFailure> {
        self.vehicle.actuate(t_s, commands).map_err(failure_to_abi)
    }

    fn advance(&mut self, t_s: f64) -> Result<(), LinkFailure> {
        self.vehicle.advance(t_s).map_err(failure_to_abi)
    }

    fn truth(&self) -> Option<LinkTruth> {
        self.vehicle.truth().map(|t| truth_to_abi(&t))
    }

    fn silent_s(&self) -> f64 {
        self.vehicle.silent_s()
    }

    fn report(&mut self, t_s: f64, behaviour: &str, emergency: bool, events: &[LinkEvent]) {
        self.vehicle.report_helm(t_s, behaviour, emergency, events);
    }

    fn measured(&self) -> String {
        // Plain data of this crate's own making: it always serialises.
        serde_json::to_string(&self.vehicle.measured()).unwrap_or_else(|_| "{}".to_string())
    }
}

seahelm_plugin_api::export_plugins! {
    link: Ros2Link,
}
