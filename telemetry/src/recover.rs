//! Making a cut-off `telemetry.mcap` whole.
//!
//! A run killed with SIGKILL, or a machine that lost power, leaves an MCAP file without its
//! summary section and footer, and with the chunk being written half there. The official
//! readers' default calls refuse such a file. [`recover`] reads every message of the
//! finished chunks, in order, and writes them again as a whole file (with its summary, with
//! the writer's own options), keeping the cut-off original next to it. What is lost is the
//! chunk being written at the kill: at most [`CHUNK_RECORDS`](crate::CHUNK_RECORDS) records,
//! and in a real-time flight at most about a second.

use crate::writer::mcap_options;
use seahelm_input::InputError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Messages per chunk of a recovered file: about as many as a written one holds.
const CHUNK_MESSAGES: usize = 512;

/// What [`recover`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Recovered {
    /// The file already had its summary and footer: nothing was changed.
    AlreadyWhole,
    /// The file was rewritten whole with `messages` messages; the cut-off original was kept
    /// as `kept`.
    Rewritten { messages: u64, kept: PathBuf },
}

#[derive(Debug, thiserror::Error)]
pub enum RecoverError {
    #[error("{}: {source}", path.display())]
    Input { path: PathBuf, source: InputError },
    #[error("{}: not an MCAP file (it does not start with the MCAP magic bytes)", path.display())]
    NotMcap { path: PathBuf },
    #[error("{}: no finished chunk: the run was cut off before any telemetry was complete", path.display())]
    Empty { path: PathBuf },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot write {}: {source}", path.display())]
    Mcap {
        path: PathBuf,
        source: mcap::McapError,
    },
}

/// Makes `path` (a run's `telemetry.mcap`) whole if it was cut off: see the module doc. The
/// original is kept as `telemetry.mcap.cut`; the new file replaces `path` by a rename, so a
/// reader never sees a half-written file.
pub fn recover(path: &Path) -> Result<Recovered, RecoverError> {
    let bytes = seahelm_input::read(path, seahelm_input::TELEMETRY_MCAP).map_err(|source| {
        RecoverError::Input {
            path: path.to_path_buf(),
            source,
        }
    })?;
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(RecoverError::NotMcap {
            path: path.to_path_buf(),
        });
    }
    if matches!(mcap::Summary::read(&bytes), Ok(Some(_))) && bytes.ends_with(mcap::MAGIC) {
        return Ok(Recovered::AlreadyWhole);
    }
    let stream =
        mcap::MessageStream::new_with_options(&bytes, mcap::read::Options::IgnoreEndMagic.into())
            .map_err(|_| RecoverError::NotMcap {
            path: path.to_path_buf(),
        })?;
    // The first error is the cut: the chunk being written when the run stopped.
    let messages: Vec<mcap::Message> = stream.map_while(Result::ok).collect();
    if messages.is_empty() {
        return Err(RecoverError::Empty {
            path: path.to_path_buf(),
        });
    }
    let with_suffix = |suffix: &str| {
        let mut p = path.as_os_str().to_owned();
        p.push(suffix);
        PathBuf::from(p)
    };
    let partial = with_suffix(".recovering");
    let kept = with_suffix(".cut");
    let write_err = |source| RecoverError::Write {
        path: partial.clone(),
        source,
    };
    let mcap_err = |source| RecoverError::Mcap {
        path: partial.clone(),
        source,
    };
    let file = File::create(&partial).map_err(write_err)?;
    let mut w = mcap_options()
        .create(BufWriter::new(file))
        .map_err(mcap_err)?;
    for (i, m) in messages.iter().enumerate() {
        w.write(m).map_err(mcap_err)?;
        if (i + 1) % CHUNK_MESSAGES == 0 {
            w.flush().map_err(mcap_err)?;
        }
    }
    w.finish().map_err(mcap_err)?;
    let mut file = w
        .into_inner()
        .into_inner()
        .map_err(|e| write_err(e.into_error()))?;
    file.flush().map_err(write_err)?;
    file.sync_all().map_err(write_err)?;
    let rename = |from: &Path, to: &Path| {
        std::fs::rename(from, to).map_err(|source| RecoverError::Write {
            path: to.to_path_buf(),
            source,
        })
    };
    rename(path, &kept)?;
    rename(&partial, path)?;
    Ok(Recovered::Rewritten {
        messages: messages.len() as u64,
        kept,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{record, OnFull, Telemetry, TelemetryMeta, CHUNK_RECORDS, TOPICS};

    fn write_run(dir: &Path, records: u32, on_full: OnFull) -> Vec<u8> {
        let mut tel = Telemetry::start(dir, TelemetryMeta::default(), on_full).unwrap();
        for i in 0..records {
            tel.record(&record::sample(f64::from(i) * 0.1));
        }
        tel.finish().unwrap();
        std::fs::read(dir.join("telemetry.mcap")).unwrap()
    }

    /// (topic, log time, data) of every message, in file order.
    fn messages(bytes: &[u8]) -> Vec<(String, u64, Vec<u8>)> {
        mcap::MessageStream::new(bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (m.channel.topic.clone(), m.log_time, m.data.into_owned())
            })
            .collect()
    }

    /// A file cut anywhere (as a kill or a power loss leaves it) is rewritten whole with
    /// exactly the messages of its finished chunks, in order; the cut-off file is kept.
    #[test]
    fn a_cut_file_is_rewritten_whole_with_every_finished_chunk() {
        let dir = tempfile::tempdir().unwrap();
        let whole = write_run(dir.path(), 300, OnFull::Wait);
        let all = messages(&whole);
        // No events in this run; each record also writes the estimated fix, the transform and
        // the pose (no origin: no true fix); the 3D scene is written once, first.
        let per_record = TOPICS.len() - 1 + 3;
        let once = 1;
        assert_eq!(all.len(), once + 300 * per_record);
        assert_eq!(all[0].0, "/foxglove/scene");
        let path = dir.path().join("telemetry.mcap");
        assert_eq!(recover(&path).unwrap(), Recovered::AlreadyWhole);
        let mut cuts_with_data = 0;
        for cut in (1..10).map(|k| whole.len() * k / 10) {
            std::fs::write(&path, &whole[..cut]).unwrap();
            match recover(&path) {
                Ok(Recovered::Rewritten { messages: n, kept }) => {
                    cuts_with_data += 1;
                    assert_eq!(std::fs::read(&kept).unwrap(), &whole[..cut]);
                    let fixed = std::fs::read(&path).unwrap();
                    assert!(
                        matches!(mcap::Summary::read(&fixed), Ok(Some(_))),
                        "the recovered file has its summary"
                    );
                    let got = messages(&fixed);
                    assert_eq!(got.len() as u64, n);
                    // Whole records only, at most one chunk short of what was written before
                    // the cut, and exactly the messages of the original, in order.
                    assert_eq!((got.len() - once) % per_record, 0, "cut at {cut}");
                    assert_eq!(got[..], all[..got.len()], "cut at {cut}");
                    let records_before_cut = all.len() * cut / whole.len() / per_record;
                    assert!(
                        got.len() / per_record + 2 * CHUNK_RECORDS as usize > records_before_cut,
                        "cut at {cut}: {} of about {records_before_cut} records",
                        got.len() / per_record
                    );
                    assert_eq!(recover(&path).unwrap(), Recovered::AlreadyWhole);
                }
                Err(RecoverError::Empty { .. }) => assert!(cut < whole.len() / 4),
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
        assert!(cuts_with_data >= 7, "{cuts_with_data} cuts had data");
    }

    #[test]
    fn what_is_not_an_mcap_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("telemetry.mcap");
        std::fs::write(&path, b"t,north_m\n0,0\n").unwrap();
        assert!(matches!(recover(&path), Err(RecoverError::NotMcap { .. })));
        let missing = dir.path().join("none.mcap");
        assert!(matches!(recover(&missing), Err(RecoverError::Input { .. })));
    }

    /// A real-time flight closes its chunk once it spans a second of mission time (wall time
    /// there), a simulation only every CHUNK_RECORDS records.
    #[test]
    fn real_time_chunks_span_about_a_second() {
        let chunks = |on_full| {
            let dir = tempfile::tempdir().unwrap();
            let bytes = write_run(dir.path(), 50, on_full);
            mcap::Summary::read(&bytes).unwrap().unwrap().chunk_indexes
        };
        let simulated = chunks(OnFull::Wait);
        assert_eq!(simulated.len(), 1, "50 records fit one chunk");
        let real_time = chunks(OnFull::Drop);
        assert!(real_time.len() >= 4, "{} chunks", real_time.len());
        for c in &real_time {
            let span_s = (c.message_end_time - c.message_start_time) as f64 * 1e-9;
            assert!(span_s <= 1.0 + 0.1 + 1e-6, "a chunk spans {span_s} s");
        }
    }
}
