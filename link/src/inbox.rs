//! Both ends of the link without the transport: what a vehicle publishes for one tick
//! ([`outbox`]), and how the executive turns what arrives into the readings of its next tick
//! ([`Inbox`]), checking every message on the way.
//!
//! The inbox keeps, per sensor, the newest reading that arrived since the last tick, in
//! arrival order. The DVL and the INS are each two messages paired by `header.stamp`: the
//! twist before the range, the odometry before the fix; the second completes the reading. A
//! message that cannot become a reading is dropped and counted by [`Refusal`] kind: it never
//! reaches the navigation.

use crate::msg::{self, Clock, Float64MultiArray, NavSatFix, Odometry, TwistWithCovarianceStamped};
use crate::readings::{self, Effector, Epoch, DVL_GEOMETRY};
use crate::rmw::{Attachment, Gid};
use crate::topics::Topic;
use crate::truth;
use seahelm_common::readings::SensorReadings;
use seahelm_vehicle_io::Truth;

/// Why a message was dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Refusal {
    /// Not a valid CDR payload of the topic's type (truncated, malformed, wrong type).
    Malformed,
    /// No `rmw_zenoh` attachment, or one of the wrong size.
    Attachment,
    /// A valid message whose content cannot be a reading (NaN, not a rotation, wrong effector
    /// names, a range of NaN).
    Invalid,
    /// Stamped more than [`FUTURE_S`] after the tick it arrived for.
    Future,
    /// Stamped more than [`PAST_S`] before the tick it arrived for.
    Past,
    /// From a second publisher on a topic that already has one.
    SecondPublisher,
    /// A sequence number that does not increase (a repeat or a reordering).
    OutOfOrder,
}

impl Refusal {
    pub const ALL: [Refusal; 7] = [
        Refusal::Malformed,
        Refusal::Attachment,
        Refusal::Invalid,
        Refusal::Future,
        Refusal::Past,
        Refusal::SecondPublisher,
        Refusal::OutOfOrder,
    ];

    /// Stable snake_case name, as in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Refusal::Malformed => "malformed",
            Refusal::Attachment => "bad_attachment",
            Refusal::Invalid => "invalid",
            Refusal::Future => "stamp_in_future",
            Refusal::Past => "stamp_too_old",
            Refusal::SecondPublisher => "second_publisher",
            Refusal::OutOfOrder => "out_of_order",
        }
    }
}

/// A reading stamped later than this after its tick is refused, s (a vehicle clock ahead of the
/// executive's, or a forged stamp).
pub const FUTURE_S: f64 = 1.0;
/// A reading stamped earlier than this before its tick is refused, s (older than any sensor
/// latency a vehicle file may declare).
pub const PAST_S: f64 = 60.0;

const TOPICS: usize = Topic::FROM_VEHICLE.len();

fn index(t: Topic) -> usize {
    Topic::FROM_VEHICLE
        .iter()
        .position(|&x| x == t)
        .unwrap_or(TOPICS - 1)
}

/// What the executive has received since its last tick, and what it refused.
#[derive(Debug)]
pub struct Inbox {
    epoch: Epoch,
    effectors: Vec<Effector>,
    readings: SensorReadings,
    dvl_twist: Option<TwistWithCovarianceStamped>,
    ins_odometry: Option<Odometry>,
    truth: Option<Truth>,
    clock_s: Option<f64>,
    publishers: [Option<(Gid, i64)>; TOPICS],
    received: u64,
    dropped: [u64; Refusal::ALL.len()],
    /// Drops not yet reported by [`Inbox::new_drops`].
    unreported: u8,
}

impl Inbox {
    /// An inbox for a vehicle with `effectors`, whose mission time 0 is `epoch`.
    pub fn new(epoch: Epoch, effectors: Vec<Effector>) -> Inbox {
        Inbox {
            epoch,
            effectors,
            readings: SensorReadings::EMPTY,
            dvl_twist: None,
            ins_odometry: None,
            truth: None,
            clock_s: None,
            publishers: [None; TOPICS],
            received: 0,
            dropped: [0; Refusal::ALL.len()],
            unreported: 0,
        }
    }

    /// Takes one sample of `topic` that arrived for the tick at mission time `t_s`.
    pub fn receive(&mut self, topic: Topic, payload: &[u8], attachment: Option<&[u8]>, t_s: f64) {
        self.received += 1;
        if let Err(d) = self.take(topic, payload, attachment, t_s) {
            let i = Refusal::ALL.iter().position(|&x| x == d).unwrap_or(0);
            if self.dropped[i] == 0 {
                self.unreported |= 1 << i;
            }
            self.dropped[i] += 1;
        }
    }

    fn take(
        &mut self,
        topic: Topic,
        payload: &[u8],
        attachment: Option<&[u8]>,
        t_s: f64,
    ) -> Result<(), Refusal> {
        let a = Attachment::decode(attachment.ok_or(Refusal::Attachment)?)
            .map_err(|_| Refusal::Attachment)?;
        let slot = &mut self.publishers[index(topic)];
        match slot {
            Some((gid, _)) if *gid != a.gid => return Err(Refusal::SecondPublisher),
            Some((_, seq)) if a.sequence_number <= *seq => return Err(Refusal::OutOfOrder),
            _ => {}
        }
        let e = self.epoch;
        let stamp_ok = |time_s: f64| {
            if time_s > t_s + FUTURE_S {
                Err(Refusal::Future)
            } else if time_s < t_s - PAST_S {
                Err(Refusal::Past)
            } else {
                Ok(())
            }
        };
        let bad = |_| Refusal::Invalid;
        fn decode<M: msg::Message>(p: &[u8]) -> Result<M, Refusal> {
            msg::decode(p).map_err(|_| Refusal::Malformed)
        }
        match topic {
            Topic::Depth => {
                let r = readings::depth_reading(&decode(payload)?, &e).map_err(bad)?;
                stamp_ok(r.time_s)?;
                self.readings.depth = Some(r);
            }
            Topic::Imu => {
                let r = readings::ahrs_reading(&decode(payload)?, &e).map_err(bad)?;
                stamp_ok(r.time_s)?;
                self.readings.ahrs = Some(r);
            }
            Topic::DvlTwist => {
                let m: TwistWithCovarianceStamped = decode(payload)?;
                stamp_ok(e.mission_time(m.header.stamp))?;
                self.dvl_twist = Some(m);
            }
            Topic::DvlAltitude => {
                let range: msg::Range = decode(payload)?;
                let twist = self
                    .dvl_twist
                    .take()
                    .filter(|t| t.header.stamp == range.header.stamp);
                let r = readings::dvl_reading(&range, twist.as_ref(), &e).map_err(bad)?;
                stamp_ok(r.time_s)?;
                self.readings.dvl = Some(r);
            }
            Topic::InsOdometry => {
                let m: Odometry = decode(payload)?;
                stamp_ok(e.mission_time(m.header.stamp))?;
                self.ins_odometry = Some(m);
            }
            Topic::InsFix => {
                let fix: NavSatFix = decode(payload)?;
                let Some(odometry) = self
                    .ins_odometry
                    .take()
                    .filter(|o| o.header.stamp == fix.header.stamp)
                else {
                    // A fix without its odometry is half a solution.
                    return Err(Refusal::Invalid);
                };
                let r = readings::ins_reading(&odometry, &fix, &e).map_err(bad)?;
                stamp_ok(r.time_s)?;
                self.readings.ins = Some(r);
            }
            Topic::GpsFix | Topic::UsblFix => {
                let fix = readings::fix_reading(&decode(payload)?, &e).map_err(bad)?;
                if let Some(f) = fix {
                    stamp_ok(f.time_s)?;
                }
                if topic == Topic::GpsFix {
                    self.readings.gps = fix;
                } else {
                    self.readings.usbl = fix;
                }
            }
            Topic::EffectorState => {
                let m: msg::JointState = decode(payload)?;
                stamp_ok(e.mission_time(m.header.stamp))?;
                self.readings.actuator_positions =
                    readings::effector_values(&m, &self.effectors).map_err(bad)?;
            }
            Topic::EffectorHealth => {
                let m: msg::DiagnosticArray = decode(payload)?;
                stamp_ok(e.mission_time(m.header.stamp))?;
                self.readings.actuator_health =
                    readings::effector_health(&m, &self.effectors).map_err(bad)?;
            }
            Topic::Leak => {
                let m: msg::Bool = decode(payload)?;
                self.readings.leak = m.data;
            }
            Topic::Clock => {
                let m: Clock = decode(payload)?;
                self.clock_s = Some(e.mission_time(m.clock));
            }
            Topic::Truth => {
                let m: Float64MultiArray = decode(payload)?;
                self.truth = Some(truth::truth_from(&m).map_err(|_| Refusal::Invalid)?);
            }
            Topic::EffectorCommand | Topic::HelmState | Topic::HelmEvents => {
                return Err(Refusal::Malformed)
            }
        }
        *slot = Some((a.gid, a.sequence_number));
        Ok(())
    }

    /// The readings of the tick at `t_s`: each sensor's newest reading since the previous
    /// tick, `None` for a sensor that said nothing; the actuator positions, their health
    /// reports and the leak detector as last reported.
    pub fn take_readings(&mut self, t_s: f64) -> SensorReadings {
        let r = SensorReadings {
            time_s: t_s,
            ..self.readings
        };
        self.readings = SensorReadings {
            actuator_positions: r.actuator_positions,
            actuator_health: r.actuator_health,
            leak: r.leak,
            ..SensorReadings::EMPTY
        };
        r
    }

    /// The ROS time of mission time 0.
    pub fn epoch(&self) -> Epoch {
        self.epoch
    }

    /// Mission time 0 is now `epoch` (a real-time flight fixes it at its first tick).
    pub fn set_epoch(&mut self, epoch: Epoch) {
        self.epoch = epoch;
    }

    /// Whether `topic` has delivered a valid sample.
    pub fn has_reported(&self, topic: Topic) -> bool {
        self.publishers[index(topic)].is_some()
    }

    /// The newest `/clock` time, s of mission time.
    pub fn clock_s(&self) -> Option<f64> {
        self.clock_s
    }

    /// The newest true state a simulator sent.
    pub fn truth(&self) -> Option<Truth> {
        self.truth
    }

    /// Samples received, valid or not.
    pub fn received(&self) -> u64 {
        self.received
    }

    /// Samples dropped, by kind.
    pub fn dropped(&self) -> impl Iterator<Item = (Refusal, u64)> + '_ {
        Refusal::ALL
            .iter()
            .copied()
            .zip(self.dropped.iter().copied())
    }

    /// The kinds of drop seen for the first time since the last call (to log each kind once).
    pub fn new_drops(&mut self) -> impl Iterator<Item = Refusal> {
        let bits = std::mem::take(&mut self.unreported);
        Refusal::ALL
            .into_iter()
            .enumerate()
            .filter(move |(i, _)| bits & (1 << i) != 0)
            .map(|(_, d)| d)
    }
}

/// The messages a vehicle publishes for one tick, in publication order, each as its topic and
/// CDR payload: every reading in `r` (the DVL's twist before its range, the INS's odometry
/// before its fix), the measured actuator positions, their health reports (when the vehicle
/// has monitors), the leak detector, then the truth if
/// given; the clock is the caller's, last.
pub fn outbox(
    r: &SensorReadings,
    truth: Option<&Truth>,
    effectors: &[Effector],
    epoch: &Epoch,
) -> Vec<(Topic, Vec<u8>)> {
    let mut out = Vec::new();
    let mut put = |topic: Topic, write: &dyn Fn(&mut Vec<u8>)| {
        let mut bytes = Vec::new();
        write(&mut bytes);
        out.push((topic, bytes));
    };
    if let Some(m) = r
        .depth
        .and_then(|d| readings::depth_message(&d, epoch).ok())
    {
        put(Topic::Depth, &|b| msg::encode(&m, b));
    }
    if let Some(m) = r.ahrs.and_then(|a| readings::imu_message(&a, epoch).ok()) {
        put(Topic::Imu, &|b| msg::encode(&m, b));
    }
    if let Some((twist, range)) = r
        .dvl
        .and_then(|d| readings::dvl_messages(&d, &DVL_GEOMETRY, epoch).ok())
    {
        if let Some(t) = twist {
            put(Topic::DvlTwist, &|b| msg::encode(&t, b));
        }
        put(Topic::DvlAltitude, &|b| msg::encode(&range, b));
    }
    if let Some((odometry, fix)) = r.ins.and_then(|i| readings::ins_messages(&i, epoch).ok()) {
        put(Topic::InsOdometry, &|b| msg::encode(&odometry, b));
        put(Topic::InsFix, &|b| msg::encode(&fix, b));
    }
    for (topic, f) in [(Topic::GpsFix, &r.gps), (Topic::UsblFix, &r.usbl)] {
        if let Some(m) = f
            .as_ref()
            .and_then(|f| readings::fix_message(f, epoch).ok())
        {
            put(topic, &|b| msg::encode(&m, b));
        }
    }
    if let Ok(m) = readings::joint_state(effectors, &r.actuator_positions, r.time_s, epoch) {
        put(Topic::EffectorState, &|b| msg::encode(&m, b));
    }
    if let Ok(Some(m)) = readings::health_message(effectors, &r.actuator_health, r.time_s, epoch) {
        put(Topic::EffectorHealth, &|b| msg::encode(&m, b));
    }
    put(Topic::Leak, &|b| {
        msg::encode(&readings::leak_message(r.leak), b)
    });
    if let Some(t) = truth {
        let m = truth::truth_message(t);
        put(Topic::Truth, &|b| msg::encode(&m, b));
    }
    out
}

/// `/clock` at mission time `t_s`.
pub fn clock_message(t_s: f64, epoch: &Epoch) -> Result<Clock, readings::Invalid> {
    Ok(Clock {
        clock: epoch.stamp(t_s)?,
    })
}

#[cfg(test)]
#[path = "inbox_tests.rs"]
mod tests;
