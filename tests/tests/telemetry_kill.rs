//! Nothing is lost on a crash: a run killed with SIGKILL mid-mission leaves a
//! `telemetry.mcap` whose finished chunks the mcap crate reads back, and a `telemetry.csv`
//! flushed line by line. Records older than about a second of wall time before the kill are
//! all in the MCAP file.

mod common;

use std::time::{Duration, Instant};

#[test]
fn sigkill_mid_run_loses_at_most_the_last_second() {
    let out = tempfile::tempdir().unwrap();
    let mission = common::root().join("missions/alr4m130.yaml");
    let mut child = common::seahelm_cmd(&[
        "run",
        mission.to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
        "--telemetry-period",
        "0.1",
    ])
    .stderr(std::process::Stdio::null())
    .spawn()
    .expect("start seahelm run");
    let started = Instant::now();
    let csv_path = out.path().join("telemetry.csv");
    // Let it write for a while: until the CSV has a few thousand rows (or 3 s pass).
    while started.elapsed() < Duration::from_secs(3) {
        std::thread::sleep(Duration::from_millis(100));
        let rows = std::fs::read_to_string(&csv_path)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows > 5000 {
            break;
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    // SIGKILL: no destructor, no flush, no MCAP summary section.
    unsafe { libc::kill(child.id() as i32, libc::SIGKILL) };
    let status = child.wait().unwrap();
    assert!(
        status.code().is_none(),
        "the run ended before it could be killed: {status:?}"
    );
    assert!(!out.path().join("summary.json").exists());

    let csv_text = std::fs::read_to_string(&csv_path).unwrap();
    let mut rd = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(csv_text.as_bytes());
    let header = rd.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rd
        .records()
        .filter_map(Result::ok)
        .filter(|r| r.len() == header.len())
        .collect();
    assert!(rows.len() > 10, "only {} CSV rows", rows.len());

    let bytes = std::fs::read(out.path().join("telemetry.mcap")).unwrap();
    let mut nav = 0usize;
    let mut topics = std::collections::BTreeSet::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        // The stream ends in the chunk being written when the process died.
        let Ok(m) = m else { break };
        assert!(
            m.channel.schema.is_some(),
            "{} has no schema",
            m.channel.topic
        );
        topics.insert(m.channel.topic.clone());
        if m.channel.topic == "/navigation" {
            nav += 1;
        }
    }
    assert!(
        topics.contains("/navigation") && topics.contains("/actuators"),
        "{topics:?}"
    );
    // The writer produced rows.len() records in `elapsed` seconds; the MCAP may miss at most
    // what it wrote in the last ~second (chunks are closed and flushed every 0.5 s).
    let per_second = rows.len() as f64 / elapsed.max(0.1);
    let allowed = (1.5 * per_second).ceil() as usize;
    assert!(
        nav + allowed >= rows.len(),
        "MCAP has {nav} records, CSV {}, more than ~1 s ({allowed} records) lost",
        rows.len()
    );
}
