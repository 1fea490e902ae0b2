//! A real run's `telemetry.mcap`, read with the `mcap` crate and checked against the
//! simulator and the run's other outputs: `tests/scenarios/alr-dive-500.yaml`, flown by
//! `seahelm run` and, with the same seed, in process by [`Flight`]. The ALR navigates by
//! dead reckoning on its propeller model the whole way (no INS, no bottom lock under 500 m of
//! water), so its estimate drifts tens of metres from the truth: a channel or a column that
//! carried the estimate where the truth belongs (or the other way round) cannot pass.

mod common;

use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::{Step, CONTROL_PERIOD_S};
use seahelm::vehicle::Vehicle;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

const SCENARIO: &str = "tests/scenarios/alr-dive-500.yaml";
const SEED: u64 = 1;
/// Telemetry period of the CLI run, s: one record every ten control ticks.
const PERIOD_S: f64 = 1.0;

/// The per-tick topics (every record writes one message on each) and the events topic.
const TICK_TOPICS: [&str; 7] = [
    "/navigation",
    "/truth",
    "/goal",
    "/guidance",
    "/wrench",
    "/actuators",
    "/helm",
];

/// Control tick index of a mission time, s.
fn tick_of(t: f64) -> u64 {
    (t / CONTROL_PERIOD_S).round() as u64
}

/// What the simulator and the navigation held at the end of one control tick.
#[derive(Clone, Copy)]
struct TickState {
    /// [north, east, depth] m and altitude m, from the plant.
    truth: [f64; 4],
    /// [north, east, depth] m and heading deg, the estimate the chain used.
    nav: [f64; 4],
}

/// Flies the scenario in process with the CLI's seed and keeps every tick.
fn simulator_truth(mission_path: &Path) -> HashMap<u64, TickState> {
    let mission = Mission::load(mission_path).unwrap_or_else(|e| panic!("{}", e.render()));
    let vehicle = Vehicle::load(mission.vehicle_path(&[]).expect("the vehicle")).expect("vehicle");
    let exe = common::seahelm_bin();
    let registry =
        Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).expect("standard plugins");
    let mut flight = seahelm::run::simulated(&mission, &vehicle, &registry, SEED).expect("flight");
    let mut ticks = HashMap::new();
    while let Step::Flying(r) = flight.step(&mut |_| {}, &mut |_| {}) {
        let p = r.truth.position_ned_m;
        let n = r.nav.position_ned_m;
        ticks.insert(
            tick_of(r.t),
            TickState {
                truth: [p[0], p[1], p[2], r.truth.altitude_m],
                nav: [n[0], n[1], n[2], r.nav.euler_rad[2].to_degrees()],
            },
        );
    }
    ticks
}

/// `telemetry.csv`: header, and each row by control tick.
struct Csv {
    col: HashMap<String, usize>,
    rows: BTreeMap<u64, csv::StringRecord>,
}

impl Csv {
    fn read(path: &Path) -> (Csv, usize) {
        let mut rd = csv::Reader::from_path(path).expect("telemetry.csv");
        let col = rd
            .headers()
            .expect("a header")
            .iter()
            .enumerate()
            .map(|(i, h)| (h.to_string(), i))
            .collect::<HashMap<_, _>>();
        let t = col["t"];
        let mut rows = BTreeMap::new();
        let mut n = 0;
        for r in rd.records() {
            let r = r.expect("a complete row");
            let at = tick_of(r[t].parse().expect("t is a number"));
            assert!(rows.insert(at, r).is_none(), "two rows at tick {at}");
            n += 1;
        }
        (Csv { col, rows }, n)
    }

    fn value(&self, tick: u64, column: &str) -> f64 {
        let i = *self
            .col
            .get(column)
            .unwrap_or_else(|| panic!("telemetry.csv has no column {column}"));
        let row = self
            .rows
            .get(&tick)
            .unwrap_or_else(|| panic!("telemetry.csv has no row at tick {tick}"));
        row[i].parse().unwrap_or(f64::NAN)
    }
}

/// Equal but for the last bits: serde_json's number parser (without its `float_roundtrip`
/// feature) may land one ulp off the value that was written, which `str::parse` (the CSV)
/// does not. A swapped or stale value is metres off, not 1e-12 relative.
fn same(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

fn same4(a: [f64; 4], b: [f64; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| same(*x, y))
}

fn field(msg: &Value, name: &str) -> f64 {
    msg[name]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{name}` in {msg}"))
}

#[test]
fn mcap_messages_validate_agree_with_the_csv_and_summary_and_carry_the_simulators_truth() {
    let out = tempfile::tempdir().expect("temp dir");
    let mission: PathBuf = common::root().join(SCENARIO);
    let seed = SEED.to_string();
    let period = PERIOD_S.to_string();
    let o = common::seahelm(&[
        "run",
        mission.to_str().expect("a UTF-8 path"),
        "--out",
        out.path().to_str().expect("a UTF-8 path"),
        "--seed",
        &seed,
        "--telemetry-period",
        &period,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    common::assert_no_timeouts(&summary, SCENARIO);

    // Nothing dropped, and the summary says so in both places it could.
    let stats = &summary["telemetry"];
    assert_eq!(stats["dropped"], 0, "{stats}");
    let events = summary["events"].as_array().expect("events");
    assert!(
        !events.iter().any(|e| e["kind"] == "telemetry_dropped"),
        "{events:?}"
    );
    let records = stats["records"].as_u64().expect("telemetry.records");
    let event_count = stats["events"].as_u64().expect("telemetry.events");
    assert_eq!(event_count, events.len() as u64, "{stats}");
    // One record per telemetry period of the mission time.
    let sim_time = summary["sim_time_s"].as_f64().expect("sim_time_s");
    assert_eq!(records, (sim_time / PERIOD_S).ceil() as u64, "{stats}");

    let (csv, csv_rows) = Csv::read(&out.path().join("telemetry.csv"));
    assert_eq!(csv_rows as u64, records, "CSV rows against summary.json");

    let bytes = std::fs::read(out.path().join("telemetry.mcap")).expect("telemetry.mcap");
    let sim = simulator_truth(&mission);
    let mut validators: HashMap<u16, jsonschema::Validator> = HashMap::new();
    let mut declared: HashMap<u16, BTreeSet<String>> = HashMap::new();
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut invalid: Vec<String> = Vec::new();
    // Ticks whose estimate is more than 10 m from the truth, horizontally.
    let mut drifted = 0usize;
    let mut last_truth = None;
    // Foxglove's messages and /navigation's, by log time.
    let mut foxglove: BTreeMap<String, BTreeMap<u64, Value>> = BTreeMap::new();
    let mut navigation: BTreeMap<u64, Value> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let m = m.expect("a readable message");
        let ch = &m.channel;
        let schema = ch
            .schema
            .as_ref()
            .unwrap_or_else(|| panic!("{} has no schema", ch.topic));
        assert_eq!(schema.encoding, "jsonschema", "{}", ch.topic);
        assert_eq!(ch.message_encoding, "json", "{}", ch.topic);
        let validator = validators.entry(ch.id).or_insert_with(|| {
            let s: Value = serde_json::from_slice(&schema.data).expect("the schema is JSON");
            jsonschema::validator_for(&s)
                .unwrap_or_else(|e| panic!("{}: the schema does not compile: {e}", ch.topic))
        });
        let msg: Value = serde_json::from_slice(&m.data).expect("a JSON message");
        if ch.topic.starts_with("/foxglove/") {
            // Foxglove's published schemas: optional fields stay out, and time is the
            // message's `timestamp`; the numbers are checked against /navigation below.
            if invalid.len() < 5 {
                invalid.extend(
                    validator
                        .iter_errors(&msg)
                        .map(|e| format!("{}: {e} at {} in {msg}", ch.topic, e.instance_path)),
                );
            }
            *counts.entry(ch.topic.clone()).or_default() += 1;
            foxglove
                .entry(ch.topic.clone())
                .or_default()
                .insert(m.log_time, msg);
            continue;
        }
        // The schema declares exactly the message's fields (Foxglove and PlotJuggler offer
        // what the schema lists).
        let declared = declared.entry(ch.id).or_insert_with(|| {
            let s: Value = serde_json::from_slice(&schema.data).expect("the schema is JSON");
            let props = s["properties"].as_object().expect("schema properties");
            props.keys().cloned().collect::<BTreeSet<_>>()
        });
        let fields: BTreeSet<String> = msg
            .as_object()
            .expect("an object")
            .keys()
            .cloned()
            .collect();
        assert_eq!(&fields, declared, "{}: fields against its schema", ch.topic);
        if invalid.len() < 5 {
            invalid.extend(
                validator
                    .iter_errors(&msg)
                    .map(|e| format!("{}: {e} at {} in {msg}", ch.topic, e.instance_path)),
            );
        }
        *counts.entry(ch.topic.clone()).or_default() += 1;
        let t = field(&msg, "t");
        assert!(
            (m.log_time as f64 - t * 1e9).abs() <= 1.0,
            "{}: log time {} ns for t = {t} s",
            ch.topic,
            m.log_time
        );
        let tick = tick_of(t);
        match ch.topic.as_str() {
            "/truth" => {
                let s = sim
                    .get(&tick)
                    .unwrap_or_else(|| panic!("the simulator never ran tick {tick}"));
                let got = ["north_m", "east_m", "depth_m", "altitude_m"].map(|k| field(&msg, k));
                assert!(
                    same4(got, s.truth),
                    "/truth at {t} s is {got:?}, the simulator's truth {:?}",
                    s.truth
                );
                for (k, v) in ["north_m", "east_m", "depth_m", "altitude_m"]
                    .iter()
                    .zip(got)
                {
                    let c = csv.value(tick, &format!("truth.{k}"));
                    assert!(same(c, v), "truth.{k} at {t} s: CSV {c}, MCAP {v}");
                }
                if (s.truth[0] - s.nav[0]).hypot(s.truth[1] - s.nav[1]) > 10.0 {
                    drifted += 1;
                    // Here the two differ: each file's truth column is the truth, not the
                    // estimate.
                    assert!(
                        !same(csv.value(tick, "truth.north_m"), s.nav[0]),
                        "at {t} s"
                    );
                    assert!(
                        !same(csv.value(tick, "navigation.north_m"), s.truth[0]),
                        "at {t} s"
                    );
                }
                last_truth = Some((t, got));
            }
            "/navigation" => {
                navigation.insert(m.log_time, msg.clone());
                let s = sim
                    .get(&tick)
                    .unwrap_or_else(|| panic!("the simulator never ran tick {tick}"));
                let got = ["north_m", "east_m", "depth_m", "heading_deg"].map(|k| field(&msg, k));
                assert!(
                    same4(got, s.nav),
                    "/navigation at {t} s is {got:?}, the estimate {:?}",
                    s.nav
                );
                for (k, v) in ["north_m", "east_m", "depth_m", "heading_deg"]
                    .iter()
                    .zip(got)
                {
                    let c = csv.value(tick, &format!("navigation.{k}"));
                    assert!(same(c, v), "navigation.{k} at {t} s: CSV {c}, MCAP {v}");
                }
                assert_eq!(
                    msg["source"], "dead_reckoning_model",
                    "the scenario dead-reckons throughout"
                );
            }
            _ => {}
        }
    }
    assert!(
        invalid.is_empty(),
        "messages failing their schema:\n{}",
        invalid.join("\n")
    );
    for topic in TICK_TOPICS {
        assert_eq!(
            counts.get(topic).copied(),
            Some(records),
            "{topic}: messages against summary.json's records"
        );
    }
    assert_eq!(
        counts.get("/events").copied().unwrap_or(0),
        event_count,
        "/events: messages against summary.json's events"
    );
    for topic in [
        "/foxglove/fix",
        "/foxglove/truth_fix",
        "/foxglove/tf",
        "/foxglove/pose",
    ] {
        assert_eq!(
            counts.get(topic).copied(),
            Some(records),
            "{topic}: messages against summary.json's records"
        );
    }
    for (topic, want) in [
        ("/foxglove/plan", 1),
        ("/foxglove/scene", 1),
        ("/foxglove/log", event_count),
    ] {
        assert_eq!(counts.get(topic).copied(), Some(want), "{topic}");
    }
    // The Map's estimated fix is the navigation's latitude and longitude, exactly, and the 3D
    // panel's transform puts base_link at (east, north, −depth) of the estimate.
    for (t, nav) in &navigation {
        let fix = &foxglove["/foxglove/fix"][t];
        assert_eq!(fix["latitude"], nav["lat_deg"], "at {t} ns");
        assert_eq!(fix["longitude"], nav["lon_deg"], "at {t} ns");
        let tr = &foxglove["/foxglove/tf"][t]["translation"];
        for (axis, key, sign) in [
            ("x", "east_m", 1.0),
            ("y", "north_m", 1.0),
            ("z", "depth_m", -1.0),
        ] {
            assert!(
                same(field(tr, axis), sign * field(nav, key)),
                "tf.{axis} at {t} ns: {tr} for {nav}"
            );
        }
    }
    // The model's dead reckoning drifts: by the end the estimate is well off the truth (the
    // drift measured ≈ 40 m after 5 km), so the checks above really told truth from estimate.
    assert!(
        drifted > records as usize / 2,
        "{drifted} of {records} records drifted > 10 m"
    );
    // The last record is the simulator's state at the end of the run, which summary.json
    // reports (within the ≤ 1 s since that record, at ≤ 1.1 m/s).
    let (t_last, last) = last_truth.expect("a /truth message");
    let end: Vec<f64> = summary["final_position_ned_m"]
        .as_array()
        .expect("final_position_ned_m")
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect();
    assert!(
        sim_time - t_last <= PERIOD_S + 1e-9,
        "last record at {t_last} s"
    );
    let gap = (end[0] - last[0])
        .hypot(end[1] - last[1])
        .hypot(end[2] - last[2]);
    assert!(
        gap <= 1.5 * PERIOD_S,
        "the summary's end is {gap:.2} m from the last record"
    );

    // The MCAP summary section agrees with what was streamed.
    let summary_section = mcap::Summary::read(&bytes)
        .expect("a readable summary section")
        .expect("a summary section");
    let st = summary_section.stats.expect("statistics");
    let by_topic: BTreeMap<String, u64> = st
        .channel_message_counts
        .iter()
        .map(|(id, n)| (summary_section.channels[id].topic.clone(), *n))
        .collect();
    assert_eq!(
        by_topic, counts,
        "MCAP statistics against the messages read"
    );
}
