use super::*;
use crate::readings::{as_received, Actuation};
use crate::rmw::ATTACHMENT_LEN;
use proptest::prelude::*;
use seahelm_common::readings::{
    ActuatorHealth, AhrsReading, DepthReading, DvlReading, InsReading, PositionFix,
};

const EPOCH: Epoch = Epoch { zero_ns: 0 };

fn effectors() -> Vec<Effector> {
    vec![
        Effector {
            name: "propeller".into(),
            actuation: Actuation::Velocity,
        },
        Effector {
            name: "rudder".into(),
            actuation: Actuation::Position,
        },
    ]
}

/// One publisher per topic, numbering its samples from 1.
struct Wire {
    seq: i64,
    gid: Gid,
}

impl Wire {
    fn new(tag: u8) -> Wire {
        Wire {
            seq: 0,
            gid: Gid([tag; 16]),
        }
    }
    fn attachment(&mut self) -> [u8; ATTACHMENT_LEN] {
        self.seq += 1;
        Attachment {
            sequence_number: self.seq,
            source_timestamp_ns: 0,
            gid: self.gid,
        }
        .encode()
    }
    fn send(&mut self, inbox: &mut Inbox, r: &SensorReadings, truth: Option<&Truth>, t: f64) {
        for (topic, bytes) in outbox(r, truth, &effectors(), &EPOCH) {
            let a = self.attachment();
            inbox.receive(topic, &bytes, Some(&a), t);
        }
    }
}

fn readings_at(t: f64, v: [f64; 6], lock: bool, valid: bool) -> SensorReadings {
    let mut actuator_positions = [0.0; readings::MAX_EFFECTORS];
    actuator_positions[0] = v[0] * 30.0;
    actuator_positions[1] = v[1] * 0.3;
    // Every combination of reports, none at all (a vehicle without monitors) included.
    let report = |x: f64| match (x * 4.0).floor() as i32 {
        -4 | -3 => ActuatorHealth::Unreported,
        -2 | -1 => ActuatorHealth::Ok,
        _ => ActuatorHealth::Failed,
    };
    let mut actuator_health = SensorReadings::EMPTY.actuator_health;
    actuator_health[0] = report(v[3]);
    actuator_health[1] = report(v[4]);
    SensorReadings {
        time_s: t,
        depth: Some(DepthReading {
            time_s: t - 0.05,
            depth_m: 100.0 * v[2].abs(),
        }),
        ahrs: Some(AhrsReading {
            time_s: t,
            euler_rad: [0.3 * v[0], 0.4 * v[1], 3.1 * v[2]],
            rates_radps: [v[3], v[4], v[5]],
        }),
        dvl: Some(DvlReading {
            time_s: t - 0.1,
            bottom_lock: lock,
            velocity_body_mps: if lock {
                [v[3], v[4], v[5]]
            } else {
                [f64::NAN; 3]
            },
            altitude_m: if lock { 50.0 + 10.0 * v[0] } else { f64::NAN },
        }),
        ins: Some(InsReading {
            time_s: t,
            valid,
            lat_deg: 50.0 + v[1],
            lon_deg: -1.0 + v[2],
            depth_m: 10.0 * v[3].abs(),
            euler_rad: [0.2 * v[5], -0.3 * v[4], 2.0 * v[3]],
            velocity_body_mps: [v[0], v[1], v[2]],
            rates_radps: [v[5], v[4], v[3]],
        }),
        gps: Some(PositionFix {
            time_s: t,
            lat_deg: 50.0 + v[4],
            lon_deg: v[5],
            depth_m: 0.0,
        }),
        usbl: None,
        actuator_positions,
        actuator_health,
        leak: v[0] > 0.5,
    }
}

fn same(a: &SensorReadings, b: &SensorReadings) -> bool {
    // Bitwise, NaN included: Debug prints every f64 exactly.
    format!("{a:?}") == format!("{b:?}")
}

proptest! {
    /// Through the real bytes, the executive gets exactly what `as_received` gives in-process:
    /// the property that makes a lockstep flight over the link the in-process flight.
    #[test]
    fn the_wire_gives_what_as_received_gives(
        k in 0u32..100_000,
        v in prop::array::uniform6(-1.0f64..1.0),
        lock in any::<bool>(),
        valid in any::<bool>(),
    ) {
        let t = f64::from(k) * 0.1;
        let r = readings_at(t, v, lock, valid);
        let mut inbox = Inbox::new(EPOCH, effectors());
        Wire::new(1).send(&mut inbox, &r, None, t);
        let got = inbox.take_readings(t);
        prop_assert!(same(&got, &as_received(&r, &EPOCH)), "{got:?}\n{:?}", as_received(&r, &EPOCH));
        prop_assert_eq!(inbox.dropped().map(|(_, n)| n).sum::<u64>(), 0);
    }
}

#[test]
fn a_sensor_that_said_nothing_is_none_at_the_next_tick() {
    let mut inbox = Inbox::new(EPOCH, effectors());
    let mut w = Wire::new(1);
    let r = readings_at(1.0, [0.1; 6], true, true);
    w.send(&mut inbox, &r, None, 1.0);
    assert!(inbox.take_readings(1.0).depth.is_some());
    let next = inbox.take_readings(1.1);
    assert!(next.depth.is_none() && next.ahrs.is_none() && next.dvl.is_none());
    // The actuator positions, their health and the leak detector hold their last report.
    assert_eq!(next.actuator_positions[0], 3.0);
    assert_eq!(next.actuator_health[..2], r.actuator_health[..2]);
    assert_ne!(r.actuator_health[0], ActuatorHealth::Unreported);
}

#[test]
fn garbage_is_counted_by_kind_and_never_becomes_a_reading() {
    let mut inbox = Inbox::new(EPOCH, effectors());
    let mut w = Wire::new(1);
    let r = readings_at(5.0, [0.2; 6], true, true);
    let good = outbox(&r, None, &effectors(), &EPOCH);
    let (_, depth) = good.iter().find(|(t, _)| *t == Topic::Depth).unwrap();
    // Truncated, empty, and an Imu payload on the depth topic.
    inbox.receive(
        Topic::Depth,
        &depth[..depth.len() - 3],
        Some(&w.attachment()),
        5.0,
    );
    inbox.receive(Topic::Depth, &[], Some(&w.attachment()), 5.0);
    let (_, imu) = good.iter().find(|(t, _)| *t == Topic::Imu).unwrap();
    inbox.receive(Topic::Depth, imu, Some(&w.attachment()), 5.0);
    // No attachment.
    inbox.receive(Topic::Depth, depth, None, 5.0);
    // A NaN depth.
    let nan = SensorReadings {
        depth: Some(DepthReading {
            time_s: 5.0,
            depth_m: f64::NAN,
        }),
        ..r
    };
    let (_, nan_depth) = outbox(&nan, None, &effectors(), &EPOCH)
        .into_iter()
        .find(|(t, _)| *t == Topic::Depth)
        .unwrap();
    inbox.receive(Topic::Depth, &nan_depth, Some(&w.attachment()), 5.0);
    // From the far future and the far past.
    for t_reading in [5.0 + FUTURE_S + 0.5, 5.0 - PAST_S - 1.0] {
        let r2 = SensorReadings {
            depth: Some(DepthReading {
                time_s: t_reading,
                depth_m: 3.0,
            }),
            ..r
        };
        let (_, d) = outbox(&r2, None, &effectors(), &EPOCH)
            .into_iter()
            .find(|(t, _)| *t == Topic::Depth)
            .unwrap();
        inbox.receive(Topic::Depth, &d, Some(&w.attachment()), 5.0);
    }
    assert!(inbox.take_readings(5.0).depth.is_none());
    // The first good sample fixes the topic's publisher; another GID is a second publisher,
    // and a repeated sequence number is out of order.
    let a = w.attachment();
    inbox.receive(Topic::Depth, depth, Some(&a), 5.0);
    inbox.receive(Topic::Depth, depth, Some(&a), 5.0);
    inbox.receive(Topic::Depth, depth, Some(&Wire::new(9).attachment()), 5.0);
    assert!(inbox.take_readings(5.0).depth.is_some());
    let counts: Vec<(&str, u64)> = inbox.dropped().map(|(d, n)| (d.name(), n)).collect();
    assert_eq!(
        counts,
        [
            ("malformed", 3),
            ("bad_attachment", 1),
            ("invalid", 1),
            ("stamp_in_future", 1),
            ("stamp_too_old", 1),
            ("second_publisher", 1),
            ("out_of_order", 1),
        ]
    );
    assert_eq!(inbox.received(), 10);
    // Each kind is reported once.
    assert_eq!(inbox.new_drops().count(), 7);
    inbox.receive(Topic::Depth, &[], Some(&w.attachment()), 5.0);
    assert_eq!(inbox.new_drops().count(), 0);
}

#[test]
fn the_clock_and_the_truth_arrive_as_sent() {
    let mut inbox = Inbox::new(EPOCH, effectors());
    let mut w = Wire::new(1);
    let mut truth = Truth::UNKNOWN;
    truth.time_s = 0.3;
    truth.position_ned_m = [1.0, 2.0, 3.0];
    let r = readings_at(0.3, [0.0; 6], false, false);
    w.send(&mut inbox, &r, Some(&truth), 0.3);
    let mut c = Vec::new();
    msg::encode(&clock_message(0.3, &EPOCH).unwrap(), &mut c);
    inbox.receive(Topic::Clock, &c, Some(&Wire::new(2).attachment()), 0.3);
    assert_eq!(inbox.clock_s(), Some(0.3));
    assert_eq!(inbox.truth().unwrap().position_ned_m, [1.0, 2.0, 3.0]);
}
