//! The telemetry writer: a bounded queue from the tick path to a writer thread that owns the
//! files.
//!
//! - What a full queue does is the caller's choice ([`OnFull`]): a simulated flight waits for
//!   space ([`OnFull::Wait`]), so its telemetry holds every record and the same run gives the
//!   same bytes; a real-time flight never waits ([`OnFull::Drop`]): the record is dropped and
//!   counted, and the count is reported in the run summary.
//! - Nothing but the MCAP chunk being written is lost on a crash: the CSV is flushed after
//!   every line, and the MCAP chunk (zstd-compressed) is closed and flushed every
//!   [`CHUNK_RECORDS`] records, so a reader finds every finished chunk even if the process is
//!   killed before the summary section is written; [`recover`](crate::recover) then makes the
//!   file whole. A real-time flight also closes its chunk once it spans
//!   [`REAL_TIME_CHUNK_S`] of mission time, which is wall-clock time there, so a kill loses
//!   at most about a second. Chunks close on record counts and record times, never on a
//!   clock: the file is a pure function of the records.
//! - A write error (a full disk, ENOSPC) stops the writer: later records are refused, and
//!   [`Telemetry::stopped`] tells the caller, who decides whether the flight goes on.

use super::foxglove::{self, FOXGLOVE_TOPICS};
use super::live::{self, Live};
use super::record::{event_schema, messages, schema_of, TelemetryMeta, TickRecord, TOPICS};
use seahelm_common::events::EventRecord;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::thread::JoinHandle;

/// Records per MCAP chunk: the chunk is closed and flushed after this many records.
pub const CHUNK_RECORDS: u64 = 64;
/// A real-time flight's chunk closes once its records span this much mission time, s.
pub const REAL_TIME_CHUNK_S: f64 = 1.0;
/// Queue length, records. At 10 Hz telemetry this is ~400 s of slack for a stalled disk.
const QUEUE: usize = 4096;

/// What [`Telemetry::record`] does when the queue is full.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OnFull {
    /// Wait for the writer (simulation: the record is the product, and time is not real).
    Wait,
    /// Drop the record and count it (real-time flight: the tick never waits for a disk).
    Drop,
}

enum Msg {
    Tick(Box<TickRecord>),
    Event(EventRecord),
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
    #[error("cannot write telemetry to {path}: {}", io_reason(.source))]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot write MCAP to {path}: {}", mcap_reason(.source))]
    Mcap {
        path: PathBuf,
        source: mcap::McapError,
    },
    #[error("the telemetry writer thread stopped unexpectedly")]
    Thread,
}

/// An I/O error's text, naming ENOSPC when the disk is full.
fn io_reason(e: &std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::StorageFull {
        format!("the disk is full (ENOSPC: {e})")
    } else {
        e.to_string()
    }
}

fn mcap_reason(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(e) => io_reason(e),
        e => e.to_string(),
    }
}

/// Handle held by the run loop.
pub struct Telemetry {
    tx: Option<SyncSender<Msg>>,
    /// Reused boxes, so the tick path does not allocate a record per send.
    pool: Receiver<Box<TickRecord>>,
    handle: Option<JoinHandle<(TelemetryStats, Option<TelemetryError>)>>,
    on_full: OnFull,
    dropped: u64,
    /// The writer has stopped (a write error): nothing more is recorded.
    stopped: bool,
}

impl Telemetry {
    /// Creates `dir/telemetry.mcap` and `dir/telemetry.csv` and starts the writer thread.
    pub fn start(
        dir: &Path,
        meta: TelemetryMeta,
        on_full: OnFull,
    ) -> Result<Telemetry, TelemetryError> {
        Telemetry::start_live(dir, meta, on_full, None)
    }

    /// [`Telemetry::start`], also serving every message written to the MCAP file to the
    /// clients of `live` ([`crate::live`]).
    pub fn start_live(
        dir: &Path,
        meta: TelemetryMeta,
        on_full: OnFull,
        live: Option<Live>,
    ) -> Result<Telemetry, TelemetryError> {
        let mcap_path = dir.join("telemetry.mcap");
        let csv_path = dir.join("telemetry.csv");
        let io = |path: &Path, source| TelemetryError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mcap_file = File::create(&mcap_path).map_err(|e| io(&mcap_path, e))?;
        let csv_file = File::create(&csv_path).map_err(|e| io(&csv_path, e))?;
        let (tx, rx) = sync_channel::<Msg>(QUEUE);
        let chunk_span_s = (on_full == OnFull::Drop).then_some(REAL_TIME_CHUNK_S);
        // Boxes go back to the tick thread through this channel once written.
        let (pool_tx, pool) = sync_channel::<Box<TickRecord>>(QUEUE + 1);
        let handle = std::thread::Builder::new()
            .name("telemetry".into())
            .spawn(move || {
                let files = Files {
                    mcap: mcap_file,
                    mcap_path,
                    csv: csv_file,
                    csv_path,
                };
                write_loop(rx, pool_tx, meta, files, chunk_span_s, live)
            })
            .map_err(|source| TelemetryError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        Ok(Telemetry {
            tx: Some(tx),
            pool,
            handle: Some(handle),
            on_full,
            dropped: 0,
            stopped: false,
        })
    }

    /// The writer stopped on a write error; [`Telemetry::close`] returns the error.
    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// Queues one record. With [`OnFull::Drop`] it never blocks: a full queue drops the
    /// record and counts the drop; with [`OnFull::Wait`] it waits for space.
    pub fn record(&mut self, r: &TickRecord) {
        if self.stopped {
            return;
        }
        let boxed = match self.pool.try_recv() {
            Ok(mut b) => {
                *b = *r;
                b
            }
            Err(_) => Box::new(*r),
        };
        self.send(Msg::Tick(boxed));
    }

    /// Queues an event, like a record.
    pub fn event(&mut self, e: &EventRecord) {
        if !self.stopped {
            self.send(Msg::Event(e.clone()));
        }
    }

    fn send(&mut self, msg: Msg) {
        let Some(tx) = &self.tx else { return };
        let sent = match self.on_full {
            OnFull::Wait => tx.send(msg).map_err(|_| TrySendError::Disconnected(())),
            OnFull::Drop => tx.try_send(msg).map_err(|e| match e {
                TrySendError::Full(_) => TrySendError::Full(()),
                TrySendError::Disconnected(_) => TrySendError::Disconnected(()),
            }),
        };
        match sent {
            Ok(()) => {}
            Err(TrySendError::Full(())) => self.dropped += 1,
            // The writer only hangs up on an error, which `close` reports.
            Err(TrySendError::Disconnected(())) => self.stopped = true,
        }
    }

    /// Closes the queue, waits for the writer to finish both files, and reports what was
    /// written, with the error that stopped the writer, if one did.
    pub fn close(mut self) -> (TelemetryStats, Option<TelemetryError>) {
        self.tx = None;
        let Some(handle) = self.handle.take() else {
            return (TelemetryStats::default(), Some(TelemetryError::Thread));
        };
        let (mut stats, error) = handle
            .join()
            .unwrap_or((TelemetryStats::default(), Some(TelemetryError::Thread)));
        stats.dropped += self.dropped;
        (stats, error)
    }

    /// [`Telemetry::close`], with a write error as the result.
    pub fn finish(self) -> Result<TelemetryStats, TelemetryError> {
        match self.close() {
            (stats, None) => Ok(stats),
            (_, Some(e)) => Err(e),
        }
    }
}

/// Writes until the queue closes or a write fails; on failure the queue is closed at once
/// (the tick side sees it hang up) and the error returned with what was written.
fn write_loop(
    rx: Receiver<Msg>,
    pool: SyncSender<Box<TickRecord>>,
    meta: TelemetryMeta,
    files: Files,
    chunk_span_s: Option<f64>,
    live: Option<Live>,
) -> (TelemetryStats, Option<TelemetryError>) {
    let mut stats = TelemetryStats::default();
    let r = write_all(&rx, pool, meta, files, chunk_span_s, live, &mut stats);
    drop(rx);
    (stats, r.err())
}

/// The two files the writer owns, with their paths for its errors.
struct Files {
    mcap: File,
    mcap_path: PathBuf,
    csv: File,
    csv_path: PathBuf,
}

/// The MCAP options of every telemetry file (and of a recovered one): zstd chunks that close
/// only when the writer says so, compressed on the writer's own thread.
pub(crate) fn mcap_options() -> mcap::WriteOptions {
    mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_threads(0)
        .chunk_size(None)
        .profile("")
        .library(concat!("seahelm ", env!("CARGO_PKG_VERSION")))
}

fn write_all(
    rx: &Receiver<Msg>,
    pool: SyncSender<Box<TickRecord>>,
    meta: TelemetryMeta,
    files: Files,
    chunk_span_s: Option<f64>,
    live: Option<Live>,
    stats: &mut TelemetryStats,
) -> Result<(), TelemetryError> {
    let Files {
        mcap: mcap_file,
        mcap_path,
        csv: csv_file,
        csv_path,
    } = files;
    let mcap_err = |source| TelemetryError::Mcap {
        path: mcap_path.clone(),
        source,
    };
    let csv_err = |source| TelemetryError::Io {
        path: csv_path.clone(),
        source,
    };
    let mut mcap = Sink {
        mcap: mcap_options()
            .create(BufWriter::new(mcap_file))
            .map_err(mcap_err)?,
        live,
    };
    let mut csv = BufWriter::new(csv_file);
    let mut channels: Option<Channels> = None;
    let mut csv_header: Vec<String> = Vec::new();
    let mut in_chunk = 0u64;
    // Mission time of the chunk's first record, s.
    let mut chunk_t0 = 0.0;
    let mut seq = 0u32;
    let no_meta = BTreeMap::new();
    // Events logged before the first record (the first tick's) wait for the channels.
    let mut early: Vec<EventRecord> = Vec::new();

    // Channels are declared with the first record, whose fields define the schemas. Seahelm's
    // channels come first, then Foxglove's (`FOXGLOVE_TOPICS` order), each with its published
    // schema as it is.
    let ensure_channels =
        |sink: &mut Sink, first: &[serde_json::Value; 7]| -> Result<Channels, mcap::McapError> {
            let mcap = &mut sink.mcap;
            let mut advertised = Vec::new();
            let mut add = |mcap: &mut mcap::Writer<BufWriter<File>>,
                           topic: &str,
                           schema_name: &str,
                           schema: &str|
             -> Result<u16, mcap::McapError> {
                // The same schema twice (the two fixes) is stored once: `add_schema` dedupes.
                let sid = mcap.add_schema(schema_name, "jsonschema", schema.as_bytes())?;
                let id = mcap.add_channel(sid, topic, "json", &no_meta)?;
                advertised.push(live::Channel {
                    id,
                    topic: topic.to_string(),
                    schema_name: schema_name.to_string(),
                    schema: schema.to_string(),
                });
                Ok(id)
            };
            let mut ids = Vec::with_capacity(TOPICS.len());
            for (i, topic) in TOPICS.iter().enumerate() {
                let schema = if i < first.len() {
                    schema_of(topic.schema_name, &first[i])
                } else {
                    event_schema()
                };
                ids.push(add(
                    mcap,
                    topic.name,
                    topic.schema_name,
                    &schema.to_string(),
                )?);
            }
            let mut fox = [0u16; FOXGLOVE_TOPICS.len()];
            for (id, topic) in fox.iter_mut().zip(FOXGLOVE_TOPICS.iter()) {
                *id = add(mcap, topic.name, topic.schema_name, topic.schema)?;
            }
            if let Some(l) = &sink.live {
                l.advertise(&advertised);
            }
            Ok(Channels {
                seahelm: ids,
                foxglove: fox,
            })
        };
    let plane = foxglove::plane_of(&meta);

    while let Ok(msg) = rx.recv() {
        match msg {
            Msg::Tick(r) => {
                let msgs = messages(&r, &meta);
                let time_ns = (r.nav.time_s.max(0.0) * 1e9) as u64;
                if channels.is_none() {
                    let ch = ensure_channels(&mut mcap, &msgs).map_err(mcap_err)?;
                    // The plan and the scene, once, with the first record.
                    let scene =
                        foxglove::scene_message(r.nav.time_s, &meta.plan, meta.vehicle_length_m);
                    let plan = plane
                        .as_ref()
                        .map(|p| foxglove::plan_message(&meta.plan, p));
                    for (i, m) in [(foxglove::PLAN, plan), (foxglove::SCENE, Some(scene))] {
                        if let Some(m) = m {
                            write_json(&mut mcap, ch.foxglove[i], &mut seq, time_ns, &m)
                                .map_err(mcap_err)?;
                        }
                    }
                    for e in early.drain(..) {
                        write_event(&mut mcap, &ch, &mut seq, &e).map_err(mcap_err)?;
                    }
                    channels = Some(ch);
                    csv_header = flat_header(&msgs);
                    writeln!(csv, "{}", csv_header.join(",")).map_err(csv_err)?;
                }
                let Some(ch) = channels.as_ref() else {
                    continue;
                };
                for (m, &id) in msgs.iter().zip(&ch.seahelm) {
                    write_json(&mut mcap, id, &mut seq, time_ns, m).map_err(mcap_err)?;
                }
                let fox = foxglove::tick_messages(&r, plane.as_ref());
                for (i, m) in fox.iter().enumerate() {
                    if let Some(m) = m {
                        write_json(&mut mcap, ch.foxglove[i], &mut seq, time_ns, m)
                            .map_err(mcap_err)?;
                    }
                }
                writeln!(csv, "{}", flat_row(&csv_header, &msgs)).map_err(csv_err)?;
                csv.flush().map_err(csv_err)?;
                stats.records += 1;
                if in_chunk == 0 {
                    chunk_t0 = r.nav.time_s;
                }
                in_chunk += 1;
                let spanned = chunk_span_s.is_some_and(|s| r.nav.time_s - chunk_t0 >= s);
                let _ = pool.try_send(r);
                if in_chunk >= CHUNK_RECORDS || spanned {
                    mcap.mcap.flush().map_err(mcap_err)?;
                    in_chunk = 0;
                }
            }
            Msg::Event(e) => {
                match channels.as_ref() {
                    Some(ch) => write_event(&mut mcap, ch, &mut seq, &e).map_err(mcap_err)?,
                    None => early.push(e),
                }
                stats.events += 1;
            }
        }
    }
    let mut mcap = mcap.mcap;
    mcap.finish().map_err(mcap_err)?;
    // `finish` leaves the summary section in the buffer; a full disk shows here.
    mcap.into_inner()
        .flush()
        .map_err(|source| TelemetryError::Io {
            path: mcap_path.clone(),
            source,
        })?;
    Ok(())
}

/// The channel ids of a file: Seahelm's in `TOPICS` order, Foxglove's in `FOXGLOVE_TOPICS`
/// order.
struct Channels {
    seahelm: Vec<u16>,
    foxglove: [u16; FOXGLOVE_TOPICS.len()],
}

/// Where the writer's messages go: the MCAP file, and the live clients if any.
struct Sink {
    mcap: mcap::Writer<BufWriter<File>>,
    live: Option<Live>,
}

/// Writes one JSON message at `time_ns` (log and publish time).
fn write_json(
    sink: &mut Sink,
    channel_id: u16,
    seq: &mut u32,
    time_ns: u64,
    body: &serde_json::Value,
) -> Result<(), mcap::McapError> {
    *seq = seq.wrapping_add(1);
    let header = mcap::records::MessageHeader {
        channel_id,
        sequence: *seq,
        log_time: time_ns,
        publish_time: time_ns,
    };
    let bytes = body.to_string();
    if let Some(l) = &sink.live {
        l.publish(channel_id, time_ns, bytes.as_bytes());
    }
    sink.mcap.write_to_known_channel(&header, bytes.as_bytes())
}

/// An event on `/events` and, as a `foxglove.Log`, on `/foxglove/log`.
fn write_event(
    mcap: &mut Sink,
    ch: &Channels,
    seq: &mut u32,
    e: &EventRecord,
) -> Result<(), mcap::McapError> {
    let time_ns = (e.t.max(0.0) * 1e9) as u64;
    let body = serde_json::json!({ "t": e.t, "kind": e.kind, "detail": e.detail });
    write_json(mcap, ch.seahelm[TOPICS.len() - 1], seq, time_ns, &body)?;
    let log = foxglove::log_message(e);
    write_json(mcap, ch.foxglove[foxglove::LOG_TOPIC], seq, time_ns, &log)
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
