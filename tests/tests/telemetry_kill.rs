//! Nothing is lost on a crash but the MCAP chunk being written: a run killed with SIGKILL
//! mid-mission leaves a `telemetry.csv` flushed line by line and a `telemetry.mcap` whose
//! finished chunks the mcap crate reads back, in order, record for record what the CSV
//! holds. Judged on counts only: how many records each file holds, and how many fit in one
//! chunk.

mod common;

use std::collections::BTreeMap;
use std::os::unix::process::ExitStatusExt;

/// CSV rows written before the kill: a few dozen MCAP chunks' worth, well inside the mission.
const ROWS_BEFORE_KILL: usize = 5000;

/// Control tick of a telemetry time, s.
fn tick(t: f64) -> u64 {
    (t / seahelm::run::CONTROL_PERIOD_S).round() as u64
}

/// Complete rows of a CSV that may end in a half-written line: (header, rows).
fn csv_rows(text: &str) -> (csv::StringRecord, Vec<csv::StringRecord>) {
    let mut rd = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(text.as_bytes());
    let header = rd.headers().expect("a header").clone();
    let rows = rd
        .records()
        .map_while(Result::ok)
        .filter(|r| r.len() == header.len())
        .collect();
    (header, rows)
}

#[test]
fn sigkill_mid_run_loses_at_most_the_chunk_being_written() {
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
    let csv_path = out.path().join("telemetry.csv");
    // Wait for the CSV to fill (checked on the file, not against a clock).
    loop {
        if let Some(status) = child.try_wait().expect("the child can be polled") {
            panic!("the run ended ({status}) before {ROWS_BEFORE_KILL} rows were written");
        }
        let rows = std::fs::read_to_string(&csv_path)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows > ROWS_BEFORE_KILL {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SIGKILL: no destructor, no flush, no MCAP summary section.
    unsafe { libc::kill(child.id() as i32, libc::SIGKILL) };
    let status = child.wait().unwrap();
    assert_eq!(
        status.signal(),
        Some(libc::SIGKILL),
        "the run ended before it could be killed: {status:?}"
    );
    assert!(!out.path().join("summary.json").exists());

    let (header, rows) = csv_rows(&std::fs::read_to_string(&csv_path).unwrap());
    assert!(
        rows.len() >= ROWS_BEFORE_KILL,
        "only {} CSV rows",
        rows.len()
    );
    let t_col = header.iter().position(|h| h == "t").expect("a t column");
    let csv_ticks: Vec<u64> = rows
        .iter()
        .map(|r| tick(r[t_col].parse().expect("t is a number")))
        .collect();

    // Every message of the finished chunks, until the stream reaches the truncated end.
    let bytes = std::fs::read(out.path().join("telemetry.mcap")).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut nav_ticks = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let Ok(m) = m else { break };
        assert!(
            m.channel.schema.is_some(),
            "{} has no schema",
            m.channel.topic
        );
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        if m.channel.topic == "/navigation" {
            let msg: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
            nav_ticks.push(tick(msg["t"].as_f64().expect("t")));
        }
    }
    let nav = nav_ticks.len();
    assert!(nav > 0, "no record readable in telemetry.mcap: {counts:?}");
    // A record's seven messages are written together; a chunk may close between them.
    for topic in [
        "/truth",
        "/goal",
        "/guidance",
        "/wrench",
        "/actuators",
        "/helm",
    ] {
        let n = counts.get(topic).copied().unwrap_or(0);
        assert!(
            n + 1 >= nav && n <= nav,
            "{topic}: {n} messages against {nav} /navigation"
        );
    }
    // The MCAP holds the CSV's records from the first on, in order, none missing between.
    assert!(
        nav <= csv_ticks.len(),
        "MCAP {nav} records, CSV {}",
        csv_ticks.len()
    );
    assert_eq!(
        nav_ticks,
        csv_ticks[..nav],
        "the MCAP's records are not the CSV's first {nav}"
    );

    // What the MCAP lacks is at most one chunk: the records of the largest finished chunk,
    // plus the few that fit in the writer's 8 KiB buffer.
    let mut largest = 0usize;
    let mut nav_channel = None;
    for r in mcap::read::LinearReader::new(&bytes).unwrap() {
        let Ok(r) = r else { break };
        if let mcap::records::Record::Chunk { header, data } = r {
            let mut in_chunk = 0;
            for inner in mcap::read::ChunkReader::new(header, &data).unwrap() {
                match inner {
                    Ok(mcap::records::Record::Channel(c)) if c.topic == "/navigation" => {
                        nav_channel = Some(c.id)
                    }
                    Ok(mcap::records::Record::Message { header, .. })
                        if Some(header.channel_id) == nav_channel =>
                    {
                        in_chunk += 1
                    }
                    _ => {}
                }
            }
            largest = largest.max(in_chunk);
        }
    }
    assert!(largest > 0, "no finished chunk holds a record");
    let lost = csv_ticks.len() - nav;
    assert!(
        lost <= largest + 8,
        "MCAP has {nav} records, CSV {}: {lost} lost, more than a chunk ({largest} records)",
        csv_ticks.len()
    );

    // `seahelm recover` makes the file whole: the official readers' default calls (which
    // need the summary and footer) read it, with every message the finished chunks held.
    let recovered = common::seahelm_cmd(&["recover", out.path().to_str().unwrap()])
        .output()
        .expect("run seahelm recover");
    assert!(
        recovered.status.success(),
        "recover: {}",
        String::from_utf8_lossy(&recovered.stderr)
    );
    let whole = std::fs::read(out.path().join("telemetry.mcap")).unwrap();
    let summary = mcap::Summary::read(&whole)
        .expect("a readable summary")
        .expect("the recovered file has a summary");
    let read_back: usize = counts.values().sum();
    assert_eq!(
        summary.stats.map(|s| s.message_count),
        Some(read_back as u64),
        "the recovered file's statistics count every message read before"
    );
    assert_eq!(
        std::fs::read(out.path().join("telemetry.mcap.cut")).unwrap(),
        bytes,
        "the cut-off file is kept as it was"
    );
}
