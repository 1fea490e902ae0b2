use super::*;
use crate::msg::{decode, encode, Message};
use approx::assert_relative_eq;
use std::f64::consts::FRAC_PI_2;

/// 2023-11-14T22:13:20Z, a wall-clock start.
const EPOCH: Epoch = Epoch {
    zero_ns: 1_700_000_000_000_000_000,
};

/// Through the wire and back, as the other side sees it.
fn wire<M: Message>(m: &M) -> M {
    let mut out = Vec::new();
    encode(m, &mut out);
    decode(&out).unwrap()
}

#[test]
fn mission_time_is_the_stamp_from_the_epoch_to_the_nanosecond() {
    // 12.3 s after the start: 12 300 000 000 ns.
    let t = EPOCH.stamp(12.3).unwrap();
    assert_eq!(
        t,
        Time {
            sec: 1_700_000_012,
            nanosec: 300_000_000
        }
    );
    assert_eq!(EPOCH.mission_time(t), 12.3);
    // Lockstep's clock starts at 0.
    let sim = Epoch { zero_ns: 0 };
    assert_eq!(
        sim.stamp(0.1).unwrap(),
        Time {
            sec: 0,
            nanosec: 100_000_000
        }
    );
    assert_eq!(EPOCH.stamp(f64::NAN), Err(Invalid::StampOutOfRange));
    // Past 2038 ROS's i32 seconds end.
    assert_eq!(
        Epoch {
            zero_ns: i64::from(i32::MAX) * 1_000_000_000
        }
        .stamp(1.0),
        Err(Invalid::StampOutOfRange)
    );
}

#[test]
fn depth_is_negative_z_and_pressure_is_rho_g_d() {
    let r = DepthReading {
        time_s: 5.0,
        depth_m: 30.0,
    };
    let m = wire(&depth_message(&r, &EPOCH).unwrap());
    assert_eq!(m.point, [0.0, 0.0, -30.0]);
    assert_eq!(depth_reading(&m, &EPOCH).unwrap(), r);

    // 10 m of sea water: 101 325 + 1025 · 9.81 · 10 = 201 877.5 Pa.
    let model = PressureModel {
        surface_pa: 101_325.0,
        density_kgpm3: 1025.0,
        gravity_mps2: 9.81,
    };
    let r = DepthReading {
        time_s: 5.0,
        depth_m: 10.0,
    };
    let p = wire(&pressure_message(&r, &model, &EPOCH).unwrap());
    assert_eq!(p.fluid_pressure, 201_877.5);
    assert_relative_eq!(
        depth_from_pressure(&p, &model, &EPOCH).unwrap().depth_m,
        10.0,
        max_relative = 1e-15
    );
}

#[test]
fn the_imu_carries_attitude_in_enu_and_rates_in_flu() {
    // Heading East, p = 0.01, q = 0.02, r = 0.03 rad/s.
    let r = AhrsReading {
        time_s: 1.0,
        euler_rad: [0.0, 0.0, FRAC_PI_2],
        rates_radps: [0.01, 0.02, 0.03],
    };
    let m = wire(&imu_message(&r, &EPOCH).unwrap());
    assert_relative_eq!(m.orientation[3], 1.0, epsilon = 1e-15);
    assert_eq!(m.angular_velocity, [0.01, -0.02, -0.03]);
    assert_eq!(m.linear_acceleration_covariance[0], -1.0);
    let back = ahrs_reading(&m, &EPOCH).unwrap();
    assert_eq!(back.rates_radps, r.rates_radps);
    assert_relative_eq!(back.euler_rad[2], FRAC_PI_2, epsilon = 1e-15);
    assert_relative_eq!(back.euler_rad[0], 0.0, epsilon = 1e-15);

    let mut bad = m.clone();
    bad.angular_velocity[1] = f64::NAN;
    assert_eq!(
        ahrs_reading(&bad, &EPOCH),
        Err(Invalid::NotFinite("angular_velocity"))
    );
    bad = m;
    bad.orientation = [0.0; 4];
    assert_eq!(ahrs_reading(&bad, &EPOCH), Err(Invalid::NotARotation));
}

#[test]
fn the_dvl_is_a_flu_twist_and_a_range_infinite_without_bottom_lock() {
    let geometry = DvlGeometry {
        field_of_view_rad: 0.5,
        min_range_m: 0.5,
        max_range_m: 80.0,
    };
    let r = DvlReading {
        time_s: 2.0,
        bottom_lock: true,
        velocity_body_mps: [1.5, 0.2, 0.1],
        altitude_m: 12.25,
    };
    let (twist, range) = dvl_messages(&r, &geometry, &EPOCH).unwrap();
    let (twist, range) = (wire(&twist.unwrap()), wire(&range));
    assert_eq!(twist.twist.linear, [1.5, -0.2, -0.1]);
    assert_eq!(range.range, 12.25);
    assert_eq!(twist.header.stamp, range.header.stamp);
    assert_eq!(dvl_reading(&range, Some(&twist), &EPOCH).unwrap(), r);

    let lost = DvlReading {
        bottom_lock: false,
        velocity_body_mps: [f64::NAN; 3],
        altitude_m: f64::NAN,
        ..r
    };
    let (none, range) = dvl_messages(&lost, &geometry, &EPOCH).unwrap();
    assert!(none.is_none());
    assert_eq!(range.range, f32::INFINITY);
    let back = dvl_reading(&range, None, &EPOCH).unwrap();
    assert!(!back.bottom_lock && back.altitude_m.is_nan());

    let mut nan = range;
    nan.range = f32::NAN;
    assert_eq!(dvl_reading(&nan, Some(&twist), &EPOCH), Err(Invalid::Range));
}

#[test]
fn fixes_keep_latitude_and_longitude_bit_for_bit() {
    let r = PositionFix {
        time_s: 3.0,
        lat_deg: 50.892_345_678_9,
        lon_deg: -1.394_567_890_1,
        depth_m: 42.5,
    };
    let m = wire(&fix_message(&r, &EPOCH).unwrap());
    assert_eq!(m.altitude, -42.5);
    assert_eq!(fix_reading(&m, &EPOCH).unwrap(), Some(r));
    let mut no_fix = m;
    no_fix.status.status = NavSatStatus::STATUS_NO_FIX;
    assert_eq!(fix_reading(&no_fix, &EPOCH).unwrap(), None);
}

#[test]
fn the_ins_is_odometry_and_a_fix_of_the_same_stamp() {
    let r = InsReading {
        time_s: 4.0,
        valid: true,
        lat_deg: 50.9,
        lon_deg: -1.4,
        depth_m: 20.0,
        euler_rad: [0.05, -0.1, 2.0],
        velocity_body_mps: [1.8, -0.05, 0.02],
        rates_radps: [0.001, -0.002, 0.01],
    };
    let (odometry, fix) = ins_messages(&r, &EPOCH).unwrap();
    let (odometry, fix) = (wire(&odometry), wire(&fix));
    assert_eq!(odometry.child_frame_id, BODY_FRAME);
    assert_eq!(odometry.position[2], -20.0);
    assert_eq!(odometry.twist.linear, [1.8, 0.05, -0.02]);
    let back = ins_reading(&odometry, &fix, &EPOCH).unwrap();
    assert_eq!(back.velocity_body_mps, r.velocity_body_mps);
    assert_eq!(back.rates_radps, r.rates_radps);
    assert_eq!(
        (back.lat_deg, back.lon_deg, back.depth_m),
        (50.9, -1.4, 20.0)
    );
    for a in 0..3 {
        assert_relative_eq!(back.euler_rad[a], r.euler_rad[a], epsilon = 1e-14);
    }
    assert!(back.valid);
    let (_, invalid) = ins_messages(&InsReading { valid: false, ..r }, &EPOCH).unwrap();
    assert!(!ins_reading(&odometry, &invalid, &EPOCH).unwrap().valid);
}

fn as5_like() -> Vec<Effector> {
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

#[test]
fn commands_name_each_effector_propellers_in_velocity_surfaces_in_position() {
    let effectors = as5_like();
    let m = wire(&joint_state(&effectors, &[100.0, 0.1], 0.5, &EPOCH).unwrap());
    assert_eq!(m.name, ["propeller", "rudder"]);
    assert_eq!(m.velocity[0], 100.0);
    assert!(m.velocity[1].is_nan());
    assert!(m.position[0].is_nan());
    assert_eq!(m.position[1], 0.1);
    assert!(m.effort.is_empty());
    let v = effector_values(&m, &effectors).unwrap();
    assert_eq!(&v[..3], &[100.0, 0.1, 0.0]);
}

#[test]
fn a_joint_state_that_does_not_name_the_vehicles_effectors_is_refused() {
    let effectors = as5_like();
    let good = joint_state(&effectors, &[100.0, 0.1], 0.5, &EPOCH).unwrap();

    let mut renamed = good.clone();
    renamed.name[1] = "elevator".into();
    assert_eq!(
        effector_values(&renamed, &effectors),
        Err(Invalid::EffectorName {
            index: 1,
            expected: "rudder".into(),
            got: "elevator".into()
        })
    );

    let mut short = good.clone();
    short.velocity.pop();
    assert_eq!(
        effector_values(&short, &effectors),
        Err(Invalid::Length {
            field: "velocity",
            got: 1,
            names: 2
        })
    );

    let mut nan = good;
    nan.velocity[0] = f64::NAN;
    assert_eq!(
        effector_values(&nan, &effectors),
        Err(Invalid::NotFinite("velocity"))
    );
}

#[test]
fn health_reports_are_diagnostic_statuses_per_effector_and_bad_ones_are_refused() {
    use ActuatorHealth::{Failed, Ok as Working, Unreported};
    let effectors = as5_like();
    // No monitors: nothing to publish.
    assert_eq!(
        health_message(&effectors, &[Unreported; 2], 0.5, &EPOCH),
        Ok(None)
    );
    let m = health_message(&effectors, &[Working, Failed], 0.5, &EPOCH)
        .unwrap()
        .unwrap();
    let levels: Vec<(u8, &str, &str)> = m
        .status
        .iter()
        .map(|s| (s.level, s.name.as_str(), s.message.as_str()))
        .collect();
    assert_eq!(
        levels,
        [(0, "propeller", "working"), (2, "rudder", "failed")]
    );
    let back = effector_health(&wire(&m), &effectors).unwrap();
    assert_eq!(back[..2], [Working, Failed]);
    assert!(back[2..].iter().all(|h| *h == Unreported));

    // A warning is not a failure; stale is no report.
    let mut other = m.clone();
    other.status[0].level = DiagnosticStatus::WARN;
    other.status[1].level = DiagnosticStatus::STALE;
    assert_eq!(
        effector_health(&other, &effectors).unwrap()[..2],
        [Working, Unreported]
    );
    let mut bad = m.clone();
    bad.status[1].level = 7;
    assert_eq!(
        effector_health(&bad, &effectors),
        Err(Invalid::Level { index: 1, level: 7 })
    );
    let mut renamed = m.clone();
    renamed.status[0].name = "thruster".into();
    assert!(matches!(
        effector_health(&renamed, &effectors),
        Err(Invalid::EffectorName { index: 0, .. })
    ));
    let mut short = m;
    short.status.pop();
    assert!(matches!(
        effector_health(&short, &effectors),
        Err(Invalid::Length {
            field: "status",
            got: 1,
            names: 2
        })
    ));
}

#[test]
fn the_leak_detector_is_a_bool() {
    assert_eq!(wire(&leak_message(true)), Bool { data: true });
}

#[test]
fn the_helm_state_and_events_are_diagnostic_arrays_on_worked_values() {
    let m = wire(&helm_state_message("tree/survey/leg 2", false, 12.3, &EPOCH).unwrap());
    assert_eq!(m.header.stamp, EPOCH.stamp(12.3).unwrap());
    assert_eq!(m.status.len(), 1);
    let s = &m.status[0];
    assert_eq!(
        (s.level, s.name.as_str(), s.message.as_str()),
        (DiagnosticStatus::OK, HELM_STATUS, "tree/survey/leg 2")
    );
    let values: Vec<(&str, &str)> = s
        .values
        .iter()
        .map(|kv| (kv.key.as_str(), kv.value.as_str()))
        .collect();
    assert_eq!(
        values,
        [
            ("behaviour", "tree/survey/leg 2"),
            ("emergency", "false"),
            ("mission_time_s", "12.3")
        ]
    );
    let idle = wire(&helm_state_message("", true, 0.0, &EPOCH).unwrap());
    assert_eq!(
        (idle.status[0].level, idle.status[0].message.as_str()),
        (DiagnosticStatus::ERROR, "idle")
    );

    let record = |t_s: f64, kind: &str, severity, detail: &str| LinkEvent {
        t_s,
        kind: kind.into(),
        severity,
        detail: detail.into(),
    };
    let events = [
        record(40.0, "behaviour_started", LinkSeverity::Info, "tree/a"),
        record(
            40.1,
            "health_tripped",
            LinkSeverity::Warning,
            "depth: tripped",
        ),
        record(40.1, "emergency", LinkSeverity::Error, ""),
    ];
    let m = wire(&events_message(&events, &EPOCH).unwrap());
    assert_eq!(m.header.stamp, EPOCH.stamp(40.1).unwrap());
    let got: Vec<(u8, &str, &str, &str)> = m
        .status
        .iter()
        .map(|s| {
            (
                s.level,
                s.name.as_str(),
                s.message.as_str(),
                s.values[0].value.as_str(),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            (0, "seahelm/events/behaviour_started", "tree/a", "40.0"),
            (1, "seahelm/events/health_tripped", "depth: tripped", "40.1"),
            (2, "seahelm/events/emergency", "", "40.1"),
        ]
    );
    // A detail longer than a receiver accepts is cut at a character boundary.
    let long = "é".repeat(MAX_TEXT);
    let m = wire(&events_message(&[record(1.0, "x", LinkSeverity::Info, &long)], &EPOCH).unwrap());
    assert!(m.status[0].message.len() <= MAX_TEXT);
    assert!(long.starts_with(&m.status[0].message));
}
