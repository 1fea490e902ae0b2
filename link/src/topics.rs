//! The link's topics: each one's name under the vehicle's topic prefix, its ROS 2 type and
//! its direction (`docs/LINK.md` is the user's table of the same).

use crate::msg::{
    Bool, Clock, DiagnosticArray, Float64MultiArray, Imu, JointState, Message, NavSatFix, Odometry,
    PointStamped, Range, TwistWithCovarianceStamped,
};

/// One topic of the link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Topic {
    Depth,
    Imu,
    DvlTwist,
    DvlAltitude,
    InsOdometry,
    InsFix,
    GpsFix,
    UsblFix,
    EffectorState,
    /// The effectors' health monitors (`sensors.actuator_health`): only vehicles with them
    /// publish it.
    EffectorHealth,
    Leak,
    /// Lockstep only: the simulated time, `/clock` (not under the prefix, as in ROS).
    Clock,
    /// Simulators only: the true state ([`crate::truth`]).
    Truth,
    /// The executive's actuator commands.
    EffectorCommand,
    /// The executive's helm: the active behaviour and the emergency flag.
    HelmState,
    /// The executive's events, as they happen.
    HelmEvents,
}

impl Topic {
    /// What a vehicle publishes and the executive subscribes to.
    pub const FROM_VEHICLE: [Topic; 13] = [
        Topic::Depth,
        Topic::Imu,
        Topic::DvlTwist,
        Topic::DvlAltitude,
        Topic::InsOdometry,
        Topic::InsFix,
        Topic::GpsFix,
        Topic::UsblFix,
        Topic::EffectorState,
        Topic::EffectorHealth,
        Topic::Leak,
        Topic::Clock,
        Topic::Truth,
    ];

    /// The name below the prefix (or, for `/clock`, the absolute name).
    pub fn suffix(self) -> &'static str {
        match self {
            Topic::Depth => "depth",
            Topic::Imu => "imu",
            Topic::DvlTwist => "dvl/twist",
            Topic::DvlAltitude => "dvl/altitude",
            Topic::InsOdometry => "ins/odometry",
            Topic::InsFix => "ins/fix",
            Topic::GpsFix => "gps/fix",
            Topic::UsblFix => "usbl/fix",
            Topic::EffectorState => "effectors/state",
            Topic::EffectorHealth => "effectors/health",
            Topic::Leak => "leak",
            Topic::Clock => "/clock",
            Topic::Truth => "sim/truth",
            Topic::EffectorCommand => "effectors/command",
            Topic::HelmState => "helm/state",
            Topic::HelmEvents => "helm/events",
        }
    }

    /// The full ROS 2 topic name under `prefix` (e.g. `/seahelm`).
    pub fn name(self, prefix: &str) -> String {
        match self {
            Topic::Clock => "/clock".to_string(),
            t => format!("{}/{}", prefix.trim_end_matches('/'), t.suffix()),
        }
    }

    /// The ROS 2 type, `package/msg/Name`.
    pub fn type_name(self) -> &'static str {
        match self {
            Topic::Depth => PointStamped::TYPE_NAME,
            Topic::Imu => Imu::TYPE_NAME,
            Topic::DvlTwist => TwistWithCovarianceStamped::TYPE_NAME,
            Topic::DvlAltitude => Range::TYPE_NAME,
            Topic::InsOdometry => Odometry::TYPE_NAME,
            Topic::InsFix | Topic::GpsFix | Topic::UsblFix => NavSatFix::TYPE_NAME,
            Topic::EffectorState | Topic::EffectorCommand => JointState::TYPE_NAME,
            Topic::EffectorHealth | Topic::HelmState | Topic::HelmEvents => {
                DiagnosticArray::TYPE_NAME
            }
            Topic::Leak => Bool::TYPE_NAME,
            Topic::Clock => Clock::TYPE_NAME,
            Topic::Truth => Float64MultiArray::TYPE_NAME,
        }
    }

    /// A short name for counters and log lines, e.g. `dvl/altitude`.
    pub fn label(self) -> &'static str {
        self.suffix().trim_start_matches('/')
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rmw;

    #[test]
    fn names_and_keys_follow_rmw_zenoh() {
        assert_eq!(Topic::DvlAltitude.name("/seahelm"), "/seahelm/dvl/altitude");
        assert_eq!(Topic::Clock.name("/auv1"), "/clock");
        assert_eq!(Topic::Imu.name("/auv1/"), "/auv1/imu");
        let hash = crate::type_hash::of(Topic::Imu.type_name()).unwrap();
        assert_eq!(
            rmw::data_key(
                0,
                &Topic::Imu.name("/seahelm"),
                Topic::Imu.type_name(),
                &hash
            )
            .unwrap(),
            format!("0/seahelm/imu/sensor_msgs::msg::dds_::Imu_/{hash}")
        );
        for t in Topic::FROM_VEHICLE.into_iter().chain([
            Topic::EffectorCommand,
            Topic::HelmState,
            Topic::HelmEvents,
        ]) {
            rmw::check_topic(&t.name("/seahelm")).unwrap();
            assert!(crate::type_hash::of(t.type_name()).is_ok(), "{t:?}");
        }
    }
}
