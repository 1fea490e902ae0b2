use super::*;
use proptest::prelude::*;

fn roundtrip<M: Message + PartialEq + std::fmt::Debug>(m: &M) -> Vec<u8> {
    let mut out = Vec::new();
    encode(m, &mut out);
    assert_eq!(&decode::<M>(&out).unwrap(), m);
    out
}

#[test]
fn bool_and_clock_on_bytes_worked_by_hand() {
    assert_eq!(roundtrip(&Bool { data: true }), [0, 1, 0, 0, 1]);
    // 1.5 s: sec 1, nanosec 500 000 000 = 0x1DCD6500
    let clock = Clock {
        clock: Time::from_nanos(1_500_000_000).unwrap(),
    };
    assert_eq!(
        clock.clock,
        Time {
            sec: 1,
            nanosec: 500_000_000
        }
    );
    assert_eq!(
        roundtrip(&clock),
        [0, 1, 0, 0, 1, 0, 0, 0, 0x00, 0x65, 0xcd, 0x1d]
    );
}

#[test]
fn imu_is_316_bytes_with_a_short_frame_id() {
    // header 4 | stamp 8 | frame_id "imu": 4 + 4 = 16 bytes, so the doubles start aligned at 16
    // | 4 + 9 + 3 + 9 + 3 + 9 = 37 doubles = 296 bytes: 4 + 16 + 296 = 316.
    let imu = Imu {
        header: Header {
            stamp: Time {
                sec: 10,
                nanosec: 1,
            },
            frame_id: "imu".into(),
        },
        orientation: [0.0, 0.0, 0.0, 1.0],
        ..Imu::default()
    };
    let bytes = roundtrip(&imu);
    assert_eq!(bytes.len(), 316);
    assert_eq!(&bytes[12..20], &[4, 0, 0, 0, b'i', b'm', b'u', 0]);
    // w = 1.0 is the 4th double of the orientation
    assert_eq!(&bytes[20 + 24..20 + 32], &1.0f64.to_le_bytes());
}

#[test]
fn navsatfix_packs_its_status_between_the_header_and_the_doubles() {
    let fix = NavSatFix {
        header: Header {
            stamp: Time::default(),
            frame_id: "".into(),
        },
        status: NavSatStatus {
            status: NavSatStatus::STATUS_NO_FIX,
            service: NavSatStatus::SERVICE_GPS,
        },
        latitude: 50.0,
        ..NavSatFix::default()
    };
    let b = roundtrip(&fix);
    // 4 header | 8 stamp | 4 len + 1 NUL (pos 13) | status i8 at 13 | pad 1 | service u16 at 14
    // | pad to 16 | latitude at 16 (payload offset 20)
    assert_eq!(b[4 + 13], 0xff);
    assert_eq!(&b[4 + 14..4 + 16], &[1, 0]);
    assert_eq!(&b[20..28], &50.0f64.to_le_bytes());
    // 3 + 9 doubles after latitude's start, then one byte
    assert_eq!(b.len(), 20 + 12 * 8 + 1);
}

#[test]
fn a_truncated_payload_names_the_field_it_stopped_in() {
    let mut out = Vec::new();
    encode(&FluidPressure::default(), &mut out);
    let e = decode::<FluidPressure>(&out[..out.len() - 3]).unwrap_err();
    assert_eq!(
        e,
        CdrError::Truncated {
            offset: out.len() - 8,
            what: "variance",
            need: 8,
            left: 5
        }
    );
}

#[test]
fn trailing_bytes_beyond_padding_are_an_error() {
    let mut out = Vec::new();
    encode(&Bool { data: false }, &mut out);
    out.extend_from_slice(&[0, 0, 0]);
    assert!(
        decode::<Bool>(&out).is_ok(),
        "3 bytes of padding are accepted"
    );
    out.push(0);
    assert_eq!(
        decode::<Bool>(&out).unwrap_err(),
        CdrError::Trailing { extra: 4 }
    );
}

#[test]
fn a_nan_crosses_the_wire_bit_for_bit() {
    // The link must see a NaN to count and drop it; CDR must not lose it on the way.
    let m = FluidPressure {
        fluid_pressure: f64::NAN,
        ..FluidPressure::default()
    };
    let mut out = Vec::new();
    encode(&m, &mut out);
    let back = decode::<FluidPressure>(&out).unwrap();
    assert_eq!(back.fluid_pressure.to_bits(), f64::NAN.to_bits());
}

fn name() -> impl Strategy<Value = String> {
    "[a-z_/]{0,20}"
}
fn time() -> impl Strategy<Value = Time> {
    (any::<i32>(), 0u32..1_000_000_000).prop_map(|(sec, nanosec)| Time { sec, nanosec })
}
fn header() -> impl Strategy<Value = Header> {
    (time(), name()).prop_map(|(stamp, frame_id)| Header {
        stamp,
        frame_id: frame_id.into(),
    })
}
fn f() -> impl Strategy<Value = f64> {
    -1e9f64..1e9
}
fn v3() -> impl Strategy<Value = Vector3> {
    [f(), f(), f()]
}
fn a9() -> impl Strategy<Value = [f64; 9]> {
    [f(), f(), f(), f(), f(), f(), f(), f(), f()]
}
fn a36() -> impl Strategy<Value = [f64; 36]> {
    proptest::collection::vec(f(), 36).prop_map(|v| {
        let mut a = [0.0; 36];
        a.copy_from_slice(&v);
        a
    })
}
fn twist() -> impl Strategy<Value = TwistWithCovariance> {
    (v3(), v3(), a36()).prop_map(|(linear, angular, covariance)| TwistWithCovariance {
        linear,
        angular,
        covariance,
    })
}

proptest! {
    #[test]
    fn imu_roundtrips(h in header(), q in [f(), f(), f(), f()], c in a9(), w in v3(), a in v3()) {
        roundtrip(&Imu { header: h, orientation: q, orientation_covariance: c,
            angular_velocity: w, angular_velocity_covariance: c, linear_acceleration: a,
            linear_acceleration_covariance: c });
    }

    #[test]
    fn navsatfix_roundtrips(h in header(), s in any::<i8>(), sv in any::<u16>(),
                            lat in f(), lon in f(), alt in f(), c in a9(), t in any::<u8>()) {
        roundtrip(&NavSatFix { header: h, status: NavSatStatus { status: s, service: sv },
            latitude: lat, longitude: lon, altitude: alt, position_covariance: c,
            position_covariance_type: t });
    }

    #[test]
    fn pressure_point_and_twist_roundtrip(h in header(), p in f(), v in f(), pt in v3(),
                                          tw in twist()) {
        roundtrip(&FluidPressure { header: h.clone(), fluid_pressure: p, variance: v });
        roundtrip(&PointStamped { header: h.clone(), point: pt });
        roundtrip(&TwistWithCovarianceStamped { header: h, twist: tw });
    }

    #[test]
    fn range_roundtrips(h in header(), t in any::<u8>(), fov in -10f32..10.0,
                        lo in -10f32..10.0, hi in -10f32..10.0, r in -10f32..10.0,
                        var in 0f32..10.0) {
        roundtrip(&Range { header: h, radiation_type: t, field_of_view: fov, min_range: lo,
            max_range: hi, range: r, variance: var });
    }

    #[test]
    fn odometry_roundtrips(h in header(), child in name(), p in v3(),
                           q in [f(), f(), f(), f()], c in a36(), tw in twist()) {
        roundtrip(&Odometry { header: h, child_frame_id: child.into(), position: p, orientation: q,
            pose_covariance: c, twist: tw });
    }

    #[test]
    fn joint_state_roundtrips(h in header(),
                              names in proptest::collection::vec(name(), 0..8),
                              p in proptest::collection::vec(f(), 0..8),
                              v in proptest::collection::vec(f(), 0..8),
                              e in proptest::collection::vec(f(), 0..8)) {
        roundtrip(&JointState { header: h, name: names, position: p, velocity: v, effort: e });
    }

    #[test]
    fn clock_and_bool_roundtrip(t in time(), b in any::<bool>()) {
        roundtrip(&Clock { clock: t });
        roundtrip(&Bool { data: b });
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = decode::<Imu>(&bytes);
        let _ = decode::<NavSatFix>(&bytes);
        let _ = decode::<FluidPressure>(&bytes);
        let _ = decode::<PointStamped>(&bytes);
        let _ = decode::<TwistWithCovarianceStamped>(&bytes);
        let _ = decode::<Range>(&bytes);
        let _ = decode::<Odometry>(&bytes);
        let _ = decode::<JointState>(&bytes);
        let _ = decode::<Clock>(&bytes);
        let _ = decode::<Bool>(&bytes);
    }

    #[test]
    fn random_bytes_after_a_valid_header_never_panic(
        bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let mut payload = crate::cdr::HEADER_LE.to_vec();
        payload.extend_from_slice(&bytes);
        let _ = decode::<Imu>(&payload);
        let _ = decode::<NavSatFix>(&payload);
        let _ = decode::<Odometry>(&payload);
        let _ = decode::<JointState>(&payload);
        let _ = decode::<Range>(&payload);
    }

    #[test]
    fn every_prefix_of_a_valid_payload_is_an_error_not_a_panic(
        names in proptest::collection::vec(name(), 1..4), p in f()) {
        let js = JointState { header: Header::default(), velocity: vec![p; names.len()],
            name: names, ..JointState::default() };
        let mut out = Vec::new();
        encode(&js, &mut out);
        for cut in 0..out.len() {
            prop_assert!(decode::<JointState>(&out[..cut]).is_err());
        }
    }
}
