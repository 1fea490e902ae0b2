//! Telemetry of every run: `telemetry.mcap` (JSON channels with JSON Schemas, read by
//! Foxglove and PlotJuggler) and `telemetry.csv` (the same values as one flat table), and
//! the same channels live over Foxglove's WebSocket protocol ([`live`]).

pub mod foxglove;
pub mod live;
pub mod record;
pub mod recover;
pub mod writer;

pub use foxglove::FOXGLOVE_TOPICS;
pub use live::Live;
pub use record::{PlannedPath, TelemetryMeta, TickRecord, Waypoint, Zone, TOPICS};
pub use recover::{recover, RecoverError, Recovered};
pub use writer::{
    OnFull, Telemetry, TelemetryError, TelemetryStats, CHUNK_RECORDS, REAL_TIME_CHUNK_S,
};

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_common::events::EventRecord;

    #[test]
    fn mcap_and_csv_read_back_with_every_topic_and_schema() {
        let dir = std::env::temp_dir().join(format!("seahelm-telemetry-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let meta = TelemetryMeta {
            mission: "m".into(),
            vehicle: "v".into(),
            effectors: vec!["propeller".into(), "rudder".into()],
            behaviours: vec!["track 1".into()],
            ..Default::default()
        };
        let mut tel = Telemetry::start(&dir, meta, OnFull::Wait).unwrap();
        for i in 0..50 {
            tel.record(&record::sample(i as f64 * 0.5));
        }
        tel.event(&EventRecord {
            t: 3.0,
            kind: "test",
            severity: Default::default(),
            detail: "a, \"quoted\" detail".into(),
        });
        let stats = tel.finish().unwrap();
        assert_eq!((stats.records, stats.events, stats.dropped), (50, 1, 0));

        let bytes = std::fs::read(dir.join("telemetry.mcap")).unwrap();
        let mut counts = std::collections::BTreeMap::<String, usize>::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            let schema = m
                .channel
                .schema
                .as_ref()
                .expect("every channel has a schema");
            assert_eq!(schema.encoding, "jsonschema");
            let _: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
            let body: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            if m.channel.topic == "/navigation" {
                assert_eq!(
                    body["north_m"].as_f64().unwrap() * 2.0,
                    body["east_m"].as_f64().unwrap()
                );
            }
            *counts.entry(m.channel.topic.clone()).or_default() += 1;
        }
        for t in TOPICS.iter() {
            let want = if t.name == "/events" { 1 } else { 50 };
            assert_eq!(counts.get(t.name).copied(), Some(want), "{}", t.name);
        }

        let mut rd = csv::Reader::from_path(dir.join("telemetry.csv")).unwrap();
        let headers = rd.headers().unwrap().clone();
        let east = headers
            .iter()
            .position(|h| h == "navigation.east_m")
            .unwrap();
        assert!(headers.iter().any(|h| h == "actuators.rudder_command"));
        let rows: Vec<_> = rd.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), 50);
        assert_eq!(rows[10][east].parse::<f64>().unwrap(), 10.0);
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A full disk: `/dev/full` refuses every write with ENOSPC. The writer stops, the tick
    /// side learns it without blocking (even when it waits for queue space), and the error
    /// names ENOSPC.
    #[test]
    fn a_full_disk_stops_the_writer_and_names_enospc() {
        let dir =
            std::env::temp_dir().join(format!("seahelm-telemetry-full-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let csv = dir.join("telemetry.csv");
        let _ = std::fs::remove_file(&csv);
        std::os::unix::fs::symlink("/dev/full", &csv).unwrap();
        let mut tel = Telemetry::start(&dir, TelemetryMeta::default(), OnFull::Wait).unwrap();
        let mut sent = 0;
        while !tel.stopped() && sent < 100_000 {
            tel.record(&record::sample(sent as f64 * 0.1));
            sent += 1;
        }
        assert!(tel.stopped(), "the writer never stopped on /dev/full");
        let (stats, error) = tel.close();
        let msg = error.expect("a write error").to_string();
        assert!(msg.contains("ENOSPC"), "{msg}");
        assert!(msg.contains("telemetry.csv"), "{msg}");
        assert_eq!(stats.records, 0, "no line reached /dev/full");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
