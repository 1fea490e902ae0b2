//! The telemetry writer: a bounded queue from the tick path to a writer thread that owns the
//! files.
//!
//! - The tick never waits: [`Telemetry::record`] uses `try_send`; a full queue drops the
//!   record and counts it, and the count is reported in the run summary.
//! - Nothing older than about a second is lost on a crash: the CSV is flushed after every
//!   line, and the MCAP chunk is closed and flushed at least every `FLUSH_PERIOD` of wall time,
//!   so a reader finds every finished chunk even if the process is killed before the summary
//!   section is written.

use super::record::{event_schema, messages, schema_of, TelemetryMeta, TickRecord, TOPICS};
use seahelm_common::events::Event;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Wall-time period of MCAP chunk flushes.
const FLUSH_PERIOD: Duration = Duration::from_millis(500);
/// Queue length, records. At 10 Hz telemetry this is ~400 s of slack for a stalled disk.
const QUEUE: usize = 4096;

enum Msg {
    Tick(Box<TickRecord>),
    Event(Event),
}

/// What the writer did, for the run summary.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct TelemetryStats {
    pub records: u64,
    pub events: u64,
    /// Records dropped because the queue was full (never silently).
    pub dropped: u64,
}

#[derive(Debug, thiserror::Error)]
pub enum TelemetryError {
    #[error("cannot write telemetry to {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot write MCAP to {path}: {source}")]
    Mcap {
        path: PathBuf,
        source: mcap::McapError,
    },
    #[error("the telemetry writer thread stopped unexpectedly")]
    Thread,
}

/// Handle held by the run loop.
pub struct Telemetry {
    tx: Option<SyncSender<Msg>>,
    /// Reused boxes, so the tick path does not allocate a record per send.
    pool: Receiver<Box<TickRecord>>,
    handle: Option<JoinHandle<Result<TelemetryStats, TelemetryError>>>,
    dropped: u64,
}

impl Telemetry {
    /// Creates `dir/telemetry.mcap` and `dir/telemetry.csv` and starts the writer thread.
    pub fn start(dir: &Path, meta: TelemetryMeta) -> Result<Telemetry, TelemetryError> {
        let mcap_path = dir.join("telemetry.mcap");
        let csv_path = dir.join("telemetry.csv");
        let io = |path: &Path, source| TelemetryError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mcap_file = File::create(&mcap_path).map_err(|e| io(&mcap_path, e))?;
        let csv_file = File::create(&csv_path).map_err(|e| io(&csv_path, e))?;
        let (tx, rx) = sync_channel::<Msg>(QUEUE);
        // Boxes go back to the tick thread through this channel once written.
        let (pool_tx, pool) = sync_channel::<Box<TickRecord>>(QUEUE + 1);
        let handle = std::thread::Builder::new()
            .name("telemetry".into())
            .spawn(move || write_loop(rx, pool_tx, meta, mcap_file, mcap_path, csv_file, csv_path))
            .map_err(|source| TelemetryError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        Ok(Telemetry {
            tx: Some(tx),
            pool,
            handle: Some(handle),
            dropped: 0,
        })
    }

    /// Queues one record; never blocks. A full queue drops it and counts the drop.
    pub fn record(&mut self, r: &TickRecord) {
        let Some(tx) = &self.tx else { return };
        let boxed = match self.pool.try_recv() {
            Ok(mut b) => {
                *b = *r;
                b
            }
            Err(_) => Box::new(*r),
        };
        match tx.try_send(Msg::Tick(boxed)) {
            Ok(()) => {}
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => self.dropped += 1,
        }
    }

    /// Queues an event. Events are rare; a full queue drops and counts it like a record.
    pub fn event(&mut self, e: &Event) {
        let Some(tx) = &self.tx else { return };
        if tx.try_send(Msg::Event(e.clone())).is_err() {
            self.dropped += 1;
        }
    }

    /// Closes the queue, waits for the writer to finish both files, and reports.
    pub fn finish(mut self) -> Result<TelemetryStats, TelemetryError> {
        self.tx = None;
        let handle = self.handle.take().ok_or(TelemetryError::Thread)?;
        let mut stats = handle.join().map_err(|_| TelemetryError::Thread)??;
        stats.dropped += self.dropped;
        Ok(stats)
    }
}

fn write_loop(
    rx: Receiver<Msg>,
    pool: SyncSender<Box<TickRecord>>,
    meta: TelemetryMeta,
    mcap_file: File,
    mcap_path: PathBuf,
    csv_file: File,
    csv_path: PathBuf,
) -> Result<TelemetryStats, TelemetryError> {
    let mcap_err = |source| TelemetryError::Mcap {
        path: mcap_path.clone(),
        source,
    };
    let csv_err = |source| TelemetryError::Io {
        path: csv_path.clone(),
        source,
    };
    let options = mcap::WriteOptions::new()
        .compression(None)
        .profile("")
        .library(concat!("seahelm ", env!("CARGO_PKG_VERSION")));
    let mut mcap = options
        .create(BufWriter::new(mcap_file))
        .map_err(mcap_err)?;
    let mut csv = BufWriter::new(csv_file);
    let mut channels: Option<Vec<u16>> = None;
    let mut csv_header: Vec<String> = Vec::new();
    let mut stats = TelemetryStats::default();
    let mut last_flush = Instant::now();
    let mut dirty = false;
    let mut seq = 0u32;
    let no_meta = BTreeMap::new();
    // Events logged before the first record (the first tick's) wait for the channels.
    let mut early: Vec<Event> = Vec::new();

    // Channels are declared with the first record, whose fields define the schemas.
    let ensure_channels = |mcap: &mut mcap::Writer<BufWriter<File>>,
                           first: &[serde_json::Value; 7]|
     -> Result<Vec<u16>, mcap::McapError> {
        let mut ids = Vec::with_capacity(TOPICS.len());
        for (i, topic) in TOPICS.iter().enumerate() {
            let schema = if i < first.len() {
                schema_of(topic.schema_name, &first[i])
            } else {
                event_schema()
            };
            let sid = mcap.add_schema(
                topic.schema_name,
                "jsonschema",
                schema.to_string().as_bytes(),
            )?;
            ids.push(mcap.add_channel(sid, topic.name, "json", &no_meta)?);
        }
        Ok(ids)
    };

    loop {
        let msg = match rx.recv_timeout(FLUSH_PERIOD) {
            Ok(m) => Some(m),
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => break,
        };
        match msg {
            Some(Msg::Tick(r)) => {
                let msgs = messages(&r, &meta);
                if channels.is_none() {
                    let ids = ensure_channels(&mut mcap, &msgs).map_err(mcap_err)?;
                    for e in early.drain(..) {
                        write_event(&mut mcap, ids[TOPICS.len() - 1], &mut seq, &e)
                            .map_err(mcap_err)?;
                    }
                    channels = Some(ids);
                    csv_header = flat_header(&msgs);
                    writeln!(csv, "{}", csv_header.join(",")).map_err(csv_err)?;
                }
                let ids = channels.as_deref().unwrap_or(&[]);
                let time_ns = (r.nav.time_s.max(0.0) * 1e9) as u64;
                for (m, &id) in msgs.iter().zip(ids) {
                    seq = seq.wrapping_add(1);
                    let header = mcap::records::MessageHeader {
                        channel_id: id,
                        sequence: seq,
                        log_time: time_ns,
                        publish_time: time_ns,
                    };
                    mcap.write_to_known_channel(&header, m.to_string().as_bytes())
                        .map_err(mcap_err)?;
                }
                writeln!(csv, "{}", flat_row(&csv_header, &msgs)).map_err(csv_err)?;
                csv.flush().map_err(csv_err)?;
                stats.records += 1;
                dirty = true;
                let _ = pool.try_send(r);
            }
            Some(Msg::Event(e)) => {
                match channels.as_deref() {
                    Some(ids) => {
                        write_event(&mut mcap, ids[TOPICS.len() - 1], &mut seq, &e)
                            .map_err(mcap_err)?;
                        dirty = true;
                    }
                    None => early.push(e),
                }
                stats.events += 1;
            }
            None => {}
        }
        if dirty && last_flush.elapsed() >= FLUSH_PERIOD {
            mcap.flush().map_err(mcap_err)?;
            last_flush = Instant::now();
            dirty = false;
        }
    }
    mcap.finish().map_err(mcap_err)?;
    Ok(stats)
}

fn write_event(
    mcap: &mut mcap::Writer<BufWriter<File>>,
    channel_id: u16,
    seq: &mut u32,
    e: &Event,
) -> Result<(), mcap::McapError> {
    let time_ns = (e.t.max(0.0) * 1e9) as u64;
    *seq = seq.wrapping_add(1);
    let header = mcap::records::MessageHeader {
        channel_id,
        sequence: *seq,
        log_time: time_ns,
        publish_time: time_ns,
    };
    let body = serde_json::json!({ "t": e.t, "kind": e.kind, "detail": e.detail });
    mcap.write_to_known_channel(&header, body.to_string().as_bytes())
}

/// CSV columns: `topic.field` for every field of every per-tick topic, `t` once.
fn flat_header(msgs: &[serde_json::Value; 7]) -> Vec<String> {
    let mut cols = vec!["t".to_string()];
    for (topic, m) in TOPICS.iter().zip(msgs) {
        if let serde_json::Value::Object(o) = m {
            for k in o.keys().filter(|k| *k != "t") {
                cols.push(format!("{}.{k}", topic.name.trim_start_matches('/')));
            }
        }
    }
    cols
}

fn flat_row(header: &[String], msgs: &[serde_json::Value; 7]) -> String {
    let mut out = String::with_capacity(header.len() * 10);
    for (i, col) in header.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let v = if col == "t" {
            msgs[0].get("t")
        } else {
            col.split_once('.').and_then(|(topic, field)| {
                TOPICS
                    .iter()
                    .position(|t| t.name.trim_start_matches('/') == topic)
                    .and_then(|ti| msgs.get(ti))
                    .and_then(|m| m.get(field))
            })
        };
        match v {
            None | Some(serde_json::Value::Null) => {}
            Some(serde_json::Value::String(s)) => {
                if s.contains([',', '"', '\n']) {
                    out.push('"');
                    out.push_str(&s.replace('"', "\"\""));
                    out.push('"');
                } else {
                    out.push_str(s);
                }
            }
            Some(other) => out.push_str(&other.to_string()),
        }
    }
    out
}
