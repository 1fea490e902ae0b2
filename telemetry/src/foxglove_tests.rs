//! The Foxglove channels of a written file, read back with the `mcap` crate: every message
//! validates against Foxglove's published schema, and carries the numbers of its record.

use super::*;
use crate::record::{sample, Waypoint, Zone};
use crate::{OnFull, Telemetry};
use approx::assert_relative_eq;
use seahelm_common::geodesy::GeoPoint;
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

const ORIGIN: GeoPoint = GeoPoint {
    lat_deg: 50.0,
    lon_deg: -4.0,
};

fn meta(origin: Option<GeoPoint>) -> TelemetryMeta {
    TelemetryMeta {
        mission: "m".into(),
        vehicle: "v".into(),
        effectors: vec!["propeller".into()],
        behaviours: vec!["tree/leg 1".into()],
        origin,
        plan: PlannedPath {
            waypoints: vec![
                Waypoint {
                    name: "tree/leg 1".into(),
                    ned_m: [0.0, 0.0, 5.0],
                },
                Waypoint {
                    name: "tree/leg 2".into(),
                    ned_m: [1000.0, 0.0, 30.0],
                },
                Waypoint {
                    name: "tree/leg 3".into(),
                    ned_m: [1000.0, 500.0, 30.0],
                },
            ],
            no_go_zones: vec![Zone {
                name: "wreck".into(),
                polygon_ne_m: vec![[400.0, -50.0], [600.0, -50.0], [600.0, 50.0]],
            }],
        },
        vehicle_length_m: 3.6,
    }
}

/// Record `i`: the sample at t = i/2 s, with the navigation's latitude and longitude those of
/// its {n} position, the truth 5 m north of the estimate and attitude (φ, θ, ψ) = (0, 0, i·10°).
fn record(i: u32, plane: &TangentPlane) -> TickRecord {
    let mut r = sample(f64::from(i) * 0.5);
    let (lat, lon, _) = plane.to_geodetic(r.nav.position_ned_m);
    r.nav.lat_deg = lat;
    r.nav.lon_deg = lon;
    r.nav.euler_rad = [0.0, 0.0, f64::from(i * 10).to_radians()];
    r.truth_ned_m[0] += 5.0;
    r
}

struct Read {
    /// Messages per topic, in order, with their log times.
    by_topic: BTreeMap<String, Vec<(u64, Value)>>,
}

/// Writes `records` and `events` and reads every message back, checking each Foxglove one
/// against its channel's schema, which must be Foxglove's published one, byte for byte.
fn write_and_read(meta: TelemetryMeta, records: &[TickRecord], events: &[EventRecord]) -> Read {
    let dir = tempfile::tempdir().unwrap();
    let mut tel = Telemetry::start(dir.path(), meta, OnFull::Wait).unwrap();
    for r in records {
        tel.record(r);
    }
    for e in events {
        tel.event(e);
    }
    tel.finish().unwrap();
    let bytes = std::fs::read(dir.path().join("telemetry.mcap")).unwrap();
    let mut by_topic: BTreeMap<String, Vec<(u64, Value)>> = BTreeMap::new();
    let mut validators: BTreeMap<String, jsonschema::Validator> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.clone();
        let body: Value = serde_json::from_slice(&m.data).unwrap();
        if let Some(fox) = FOXGLOVE_TOPICS.iter().find(|t| t.name == topic) {
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(schema.name, fox.schema_name);
            assert_eq!(schema.encoding, "jsonschema");
            assert_eq!(m.channel.message_encoding, "json");
            assert_eq!(
                &schema.data[..],
                fox.schema.as_bytes(),
                "{topic}: the published schema"
            );
            let v = validators.entry(topic.clone()).or_insert_with(|| {
                let s: Value = serde_json::from_slice(&schema.data).unwrap();
                assert_eq!(s["title"], fox.schema_name);
                jsonschema::validator_for(&s).unwrap()
            });
            let errors: Vec<String> = v
                .iter_errors(&body)
                .map(|e| format!("{e} at {}", e.instance_path))
                .collect();
            assert!(errors.is_empty(), "{topic}: {errors:?} in {body}");
            // The message's own timestamp is its log time.
            let ts = body
                .get("timestamp")
                .or_else(|| body["entities"].get(0).and_then(|e| e.get("timestamp")));
            if let Some(ts) = ts {
                let ns = ts["sec"].as_u64().unwrap() * 1_000_000_000 + ts["nsec"].as_u64().unwrap();
                assert_eq!(ns, m.log_time, "{topic}");
            }
        }
        by_topic.entry(topic).or_default().push((m.log_time, body));
    }
    Read { by_topic }
}

fn count(r: &Read, topic: &str) -> usize {
    r.by_topic.get(topic).map_or(0, Vec::len)
}

fn xyz(v: &Value) -> [f64; 3] {
    ["x", "y", "z"].map(|k| v[k].as_f64().unwrap())
}

fn xyzw(v: &Value) -> [f64; 4] {
    ["x", "y", "z", "w"].map(|k| v[k].as_f64().unwrap())
}

#[test]
fn every_foxglove_message_validates_and_carries_its_records_numbers() {
    let plane = TangentPlane::new(ORIGIN);
    let records: Vec<TickRecord> = (0..40).map(|i| record(i, &plane)).collect();
    let events = [
        EventRecord {
            t: 1.0,
            kind: "behaviour_started",
            severity: Severity::Info,
            detail: "tree/leg 1".into(),
        },
        EventRecord {
            t: 3.0,
            kind: "health_tripped",
            severity: Severity::Warning,
            detail: "low altitude: abort".into(),
        },
        EventRecord {
            t: 4.0,
            kind: "emergency",
            severity: Severity::Error,
            detail: String::new(),
        },
    ];
    let read = write_and_read(meta(Some(ORIGIN)), &records, &events);
    for t in [
        "/foxglove/fix",
        "/foxglove/truth_fix",
        "/foxglove/tf",
        "/foxglove/pose",
    ] {
        assert_eq!(count(&read, t), records.len(), "{t}");
    }
    assert_eq!(count(&read, "/foxglove/plan"), 1);
    assert_eq!(count(&read, "/foxglove/scene"), 1);
    assert_eq!(count(&read, "/foxglove/log"), events.len());
    // Seahelm's own channels are all still there, one message per record.
    assert_eq!(count(&read, "/navigation"), records.len());
    assert_eq!(count(&read, "/events"), events.len());

    // The estimated fix is the navigation's latitude and longitude, exactly; its altitude is
    // −depth and its heading ψ in [0, 2π).
    for ((_, fix), (_, nav)) in read.by_topic["/foxglove/fix"]
        .iter()
        .zip(&read.by_topic["/navigation"])
    {
        assert_eq!(fix["latitude"], nav["lat_deg"]);
        assert_eq!(fix["longitude"], nav["lon_deg"]);
        assert_eq!(fix["altitude"].as_f64(), Some(-10.0));
        let heading = fix["heading"].as_f64().unwrap();
        let want = nav["heading_deg"]
            .as_f64()
            .unwrap()
            .to_radians()
            .rem_euclid(TAU);
        assert_relative_eq!(heading, want, epsilon = 1e-12);
    }
    // The true fix maps back to the true {n} position (5 m north of the estimate).
    for ((_, fix), r) in read.by_topic["/foxglove/truth_fix"].iter().zip(&records) {
        let ned = plane.to_ned(
            fix["latitude"].as_f64().unwrap(),
            fix["longitude"].as_f64().unwrap(),
            -fix["altitude"].as_f64().unwrap(),
        );
        for k in 0..3 {
            assert!((ned[k] - r.truth_ned_m[k]).abs() < 1e-3, "{ned:?} {r:?}");
        }
    }
    // The transform: world → base_link, at (east, north, −depth) = (2t, t, −10).
    for ((_, tf), r) in read.by_topic["/foxglove/tf"].iter().zip(&records) {
        assert_eq!(tf["parent_frame_id"], WORLD_FRAME);
        assert_eq!(tf["child_frame_id"], BODY_FRAME);
        let t = r.nav.time_s;
        assert_eq!(xyz(&tf["translation"]), [2.0 * t, t, -10.0]);
    }
    // Record 9 heads 090° (East): ENU yaw 0, the identity. Record 0 heads North: ENU yaw +90°
    // about z, q = (0, 0, sin 45°, cos 45°). Record 18 heads South: yaw −90°.
    let q = |i: usize| xyzw(&read.by_topic["/foxglove/tf"][i].1["rotation"]);
    let s = FRAC_PI_4.sin();
    for (i, want) in [
        (9, [0.0, 0.0, 0.0, 1.0]),
        (0, [0.0, 0.0, s, s]),
        (18, [0.0, 0.0, -s, s]),
    ] {
        let got = q(i);
        for k in 0..4 {
            assert_relative_eq!(got[k], want[k], epsilon = 1e-12);
        }
    }
    // The pose carries the same numbers as the transform.
    for ((_, pose), (_, tf)) in read.by_topic["/foxglove/pose"]
        .iter()
        .zip(&read.by_topic["/foxglove/tf"])
    {
        assert_eq!(pose["frame_id"], WORLD_FRAME);
        assert_eq!(pose["pose"]["position"], tf["translation"]);
        assert_eq!(pose["pose"]["orientation"], tf["rotation"]);
    }

    // The plan: a LineString through the waypoints, a Point each, the zone's closed ring.
    let (plan_t, plan) = &read.by_topic["/foxglove/plan"][0];
    assert_eq!(*plan_t, 0, "written with the first record");
    let gj: Value = serde_json::from_str(plan["geojson"].as_str().unwrap()).unwrap();
    assert_eq!(gj["type"], "FeatureCollection");
    let features = gj["features"].as_array().unwrap();
    assert_eq!(features.len(), 1 + 3 + 1);
    let back = |c: &Value| {
        let (lon, lat) = (c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
        plane.to_ned(lat, lon, 0.0)
    };
    assert_eq!(features[0]["geometry"]["type"], "LineString");
    let line = features[0]["geometry"]["coordinates"].as_array().unwrap();
    let want = [[0.0, 0.0], [1000.0, 0.0], [1000.0, 500.0]];
    assert_eq!(line.len(), 3);
    for (c, w) in line.iter().zip(want) {
        let p = back(c);
        assert!(
            (p[0] - w[0]).abs() < 1e-3 && (p[1] - w[1]).abs() < 1e-3,
            "{p:?}"
        );
    }
    // 1 km north of 50° N is about 0.009° of latitude, at the same longitude.
    assert_relative_eq!(line[1][0].as_f64().unwrap(), -4.0, epsilon = 1e-9);
    assert!((line[1][1].as_f64().unwrap() - 50.009).abs() < 2e-4);
    assert_eq!(features[2]["geometry"]["type"], "Point");
    assert_eq!(features[2]["properties"]["name"], "tree/leg 2");
    let zone = &features[4];
    assert_eq!(zone["geometry"]["type"], "Polygon");
    assert_eq!(zone["properties"]["name"], "wreck");
    // (0.84, 0.15, 0.16) · 255 = (214.2, 38.25, 40.8), rounded: d6 26 29.
    assert_eq!(zone["properties"]["style"]["color"], "#d62629");
    let ring = zone["geometry"]["coordinates"][0].as_array().unwrap();
    assert_eq!(ring.len(), 4, "three vertices, closed");
    assert_eq!(ring[0], ring[3]);
    let p = back(&ring[1]);
    assert!((p[0] - 600.0).abs() < 1e-3 && (p[1] + 50.0).abs() < 1e-3);

    // The scene: the track at its planned depths in ENU, the zone on the surface, the vehicle
    // locked to base_link.
    let scene = &read.by_topic["/foxglove/scene"][0].1;
    let entities = scene["entities"].as_array().unwrap();
    let by_id = |id: &str| {
        entities
            .iter()
            .find(|e| e["id"] == id)
            .unwrap_or_else(|| panic!("no entity {id}"))
    };
    let track = by_id("planned_track");
    let pts: Vec<[f64; 3]> = track["lines"][0]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(xyz)
        .collect();
    assert_eq!(
        pts,
        [
            [0.0, 0.0, -5.0],
            [0.0, 1000.0, -30.0],
            [500.0, 1000.0, -30.0]
        ]
    );
    assert_eq!(track["lines"][0]["type"], 0, "LINE_STRIP");
    assert_eq!(track["spheres"].as_array().unwrap().len(), 3);
    let zone = by_id("no_go_zone/wreck");
    assert_eq!(zone["lines"][0]["type"], 1, "LINE_LOOP");
    assert_eq!(xyz(&zone["lines"][0]["points"][0]), [-50.0, 400.0, 0.0]);
    let vehicle = by_id("vehicle");
    assert_eq!(vehicle["frame_id"], BODY_FRAME);
    assert_eq!(vehicle["frame_locked"], true);

    // The log: level by kind, the detail as message, the kind as name.
    let log = &read.by_topic["/foxglove/log"];
    let levels: Vec<u64> = log
        .iter()
        .map(|(_, m)| m["level"].as_u64().unwrap())
        .collect();
    assert_eq!(levels, [2, 3, 4], "INFO, WARNING, ERROR");
    assert_eq!(log[1].1["message"], "low altitude: abort");
    assert_eq!(log[1].1["name"], "health_tripped");
    assert_eq!(log[1].0, 3_000_000_000);
    assert_eq!(
        log[2].1["message"], "emergency",
        "the kind, for an empty detail"
    );
}

/// Without an origin nothing is known in latitude and longitude but the navigation's own: the
/// true fix and the plan are not written; a record whose truth is unknown has no true fix.
#[test]
fn without_origin_or_truth_the_map_channels_that_need_them_are_not_written() {
    let plane = TangentPlane::new(ORIGIN);
    let mut records: Vec<TickRecord> = (0..5).map(|i| record(i, &plane)).collect();
    let read = write_and_read(meta(None), &records, &[]);
    assert_eq!(count(&read, "/foxglove/fix"), 5);
    assert_eq!(count(&read, "/foxglove/truth_fix"), 0);
    assert_eq!(count(&read, "/foxglove/plan"), 0);
    assert_eq!(count(&read, "/foxglove/scene"), 1);

    records[2].truth_ned_m = [f64::NAN; 3];
    let read = write_and_read(meta(Some(ORIGIN)), &records, &[]);
    assert_eq!(count(&read, "/foxglove/truth_fix"), 4);
    assert_eq!(count(&read, "/foxglove/plan"), 1);
}

/// The attitude conversion on worked numbers (ENU world, FLU body; roll φ, pitch −θ,
/// yaw π/2 − ψ): heading 090° is the identity; 10° nose up while heading East is a rotation
/// of −10° about ENU's y (North) axis, q = (0, −sin 5°, 0, cos 5°); 20° starboard roll while
/// heading East is +20° about x (East), q = (sin 10°, 0, 0, cos 10°).
#[test]
fn the_body_pose_is_flu_in_enu_on_worked_numbers() {
    let check = |euler: [f64; 3], want: [f64; 4]| {
        let (_, q) = body_pose([0.0; 3], euler);
        for k in 0..4 {
            assert_relative_eq!(q[k], want[k], epsilon = 1e-12);
        }
    };
    check([0.0, 0.0, FRAC_PI_2], [0.0, 0.0, 0.0, 1.0]);
    let (s5, c5) = 5f64.to_radians().sin_cos();
    check([0.0, 10f64.to_radians(), FRAC_PI_2], [0.0, -s5, 0.0, c5]);
    let (s10, c10) = 10f64.to_radians().sin_cos();
    check([20f64.to_radians(), 0.0, FRAC_PI_2], [s10, 0.0, 0.0, c10]);
    // Position: 100 m north, 20 m east, 30 m deep is (20, 100, −30).
    let (p, _) = body_pose([100.0, 20.0, 30.0], [0.0; 3]);
    assert_eq!(p, [20.0, 100.0, -30.0]);
}

#[test]
fn log_levels_are_foxgloves_numbers_for_the_severities() {
    assert_eq!(log_level(Severity::Info), 2);
    assert_eq!(log_level(Severity::Warning), 3);
    assert_eq!(log_level(Severity::Error), 4);
}

#[test]
fn a_timestamp_is_the_log_times_nanosecond() {
    assert_eq!(stamp(12.25), json!({"sec": 12, "nsec": 250_000_000}));
    assert_eq!(stamp(-1.0), json!({"sec": 0, "nsec": 0}));
}
