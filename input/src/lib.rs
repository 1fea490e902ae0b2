//! The one way Seahelm reads a file an operator names: missions, vehicle files, seabed grids,
//! a run's telemetry and summary for `seahelm report`. Each kind of file has a size cap
//! ([`Cap`], all listed in [`CAPS`] and in docs/REFERENCE.md), and only a regular file is
//! read: a device (`/dev/zero`), a FIFO, a socket or a folder is refused before a byte is
//! read. The file is opened with `O_NONBLOCK`, so naming a FIFO with no writer cannot hang
//! the command, and the check is made on the opened file itself (`fstat`), so nothing can be
//! swapped in between the check and the read. The cap is applied to the bytes actually read,
//! not only to the size the file system reports.
//!
//! Plugin files are read by the loader's own trust checks (`seahelm-host`), which also refuse
//! anything but a regular file and cap its size.

use std::fmt;
use std::fs::File;
use std::io::Read;
use std::path::Path;

const MIB: u64 = 1024 * 1024;

/// The size cap of one kind of input file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cap {
    /// What the file is, as messages name it ("mission file").
    pub what: &'static str,
    /// The largest accepted size, bytes.
    pub max_bytes: u64,
    /// Why this cap is generous for the real thing.
    pub why: &'static str,
}

/// A mission file. Real missions are a few kilobytes; the YAML reader's own budgets (nodes,
/// nesting, aliases) bound the rest.
pub const MISSION: Cap = Cap {
    what: "mission file",
    max_bytes: 4 * MIB,
    why: "a mission is a few kilobytes",
};
/// A vehicle file. The shipped ones are 5–10 kB.
pub const VEHICLE: Cap = Cap {
    what: "vehicle file",
    max_bytes: MIB,
    why: "a vehicle file is a few kilobytes",
};
/// A seabed grid (CSV) named by a mission's `simulation.seabed.grid.file`.
pub const SEABED_GRID: Cap = Cap {
    what: "seabed grid",
    max_bytes: 64 * MIB,
    why: "about 6 million depths, a 2500 × 2500 grid",
};
/// A run's `telemetry.csv`, read by `seahelm report`.
pub const TELEMETRY_CSV: Cap = Cap {
    what: "telemetry CSV",
    max_bytes: 4096 * MIB,
    why: "48 h at 10 Hz is 1.7 million rows",
};
/// A run's `telemetry.mcap`, read by `seahelm recover`.
pub const TELEMETRY_MCAP: Cap = Cap {
    what: "telemetry MCAP",
    max_bytes: 4096 * MIB,
    why: "48 h at 10 Hz is about 1 GB uncompressed",
};
/// A run's `summary.json`, read by `seahelm report`.
pub const SUMMARY_JSON: Cap = Cap {
    what: "run summary",
    max_bytes: 64 * MIB,
    why: "a summary is a few kilobytes plus its events",
};

/// A commands table (CSV) for `seahelm replay`.
pub const COMMANDS_CSV: Cap = Cap {
    what: "commands CSV",
    max_bytes: 1024 * MIB,
    why: "48 h of eight effectors at 10 Hz is about 170 MB",
};

/// A campaign file (`seahelm campaign`, docs/CAMPAIGNS.md).
pub const CAMPAIGN: Cap = Cap {
    what: "campaign file",
    max_bytes: MIB,
    why: "a campaign is a few kilobytes",
};

/// A campaign's run record or its `campaign.json` (`seahelm campaign`, resumed or merged).
pub const CAMPAIGN_RECORD: Cap = Cap {
    what: "campaign record",
    max_bytes: MIB,
    why: "a run record is about a kilobyte plus a stderr tail of at most 4 kB",
};

/// Every cap, in the order docs/REFERENCE.md lists them.
pub const CAPS: &[Cap] = &[
    MISSION,
    VEHICLE,
    SEABED_GRID,
    TELEMETRY_CSV,
    TELEMETRY_MCAP,
    SUMMARY_JSON,
    COMMANDS_CSV,
    CAMPAIGN,
    CAMPAIGN_RECORD,
];

/// Why a file was not read. The message says what the file should have been; the caller
/// adds the path (and the place in the file that named it).
#[derive(Debug)]
pub enum InputError {
    /// The file could not be opened or read.
    Io(std::io::Error),
    /// It is not a regular file: `kind` says what it is ("a character device").
    NotRegular {
        what: &'static str,
        kind: &'static str,
    },
    /// It is larger than the cap.
    TooLarge { cap: Cap, size: u64 },
    /// The text is not UTF-8 from this 1-based line and column on.
    NotUtf8 { line: u64, column: u64 },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::Io(e) => write!(f, "cannot read it: {e}"),
            InputError::NotRegular { what, kind } => {
                write!(
                    f,
                    "it is {kind}, not a regular file; a {what} must be a regular file"
                )
            }
            InputError::TooLarge { cap, size } => write!(
                f,
                "it is larger than the {} a {} may be ({size} bytes or more; {})",
                show_bytes(cap.max_bytes),
                cap.what,
                cap.why
            ),
            InputError::NotUtf8 { .. } => write!(f, "it is not UTF-8 text (binary data?)"),
        }
    }
}

impl std::error::Error for InputError {}

impl InputError {
    /// The stable machine code of this kind of error (`seahelm check --json`).
    pub fn code(&self) -> &'static str {
        match self {
            InputError::Io(_) => "read.io",
            InputError::NotRegular { .. } => "read.not_regular",
            InputError::TooLarge { .. } => "read.too_large",
            InputError::NotUtf8 { .. } => "read.not_utf8",
        }
    }
}

/// A size in bytes as the caps are written (`4 MiB`).
pub fn show_bytes(n: u64) -> String {
    if n >= MIB && n.is_multiple_of(MIB) {
        format!("{} MiB", n / MIB)
    } else {
        format!("{n} bytes")
    }
}

/// Opens `path` for reading if it is a regular file no larger than `cap`, without blocking;
/// the returned reader yields at most `cap.max_bytes + 1` bytes (so that a file growing after
/// the check is still caught by [`read`]).
pub fn open(path: &Path, cap: Cap) -> Result<std::io::Take<File>, InputError> {
    use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(InputError::Io)?;
    let meta = file.metadata().map_err(InputError::Io)?;
    let t = meta.file_type();
    if !t.is_file() {
        let kind = if t.is_dir() {
            "a folder"
        } else if t.is_fifo() {
            "a FIFO (named pipe)"
        } else if t.is_char_device() {
            "a character device"
        } else if t.is_block_device() {
            "a block device"
        } else if t.is_socket() {
            "a socket"
        } else {
            "something else"
        };
        return Err(InputError::NotRegular {
            what: cap.what,
            kind,
        });
    }
    if meta.len() > cap.max_bytes {
        return Err(InputError::TooLarge {
            cap,
            size: meta.len(),
        });
    }
    Ok(file.take(cap.max_bytes + 1))
}

/// All bytes of the regular file `path`, at most `cap.max_bytes`.
pub fn read(path: &Path, cap: Cap) -> Result<Vec<u8>, InputError> {
    let mut r = open(path, cap)?;
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes).map_err(InputError::Io)?;
    if bytes.len() as u64 > cap.max_bytes {
        return Err(InputError::TooLarge {
            cap,
            size: bytes.len() as u64,
        });
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file `path`, at most `cap.max_bytes`.
pub fn read_text(path: &Path, cap: Cap) -> Result<String, InputError> {
    String::from_utf8(read(path, cap)?).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // valid_up_to is a char boundary, so this cannot fail; fall back to 1:1 anyway.
        let prefix = std::str::from_utf8(good).unwrap_or("");
        let line = prefix.matches('\n').count() as u64 + 1;
        let column = prefix.rsplit('\n').next().map_or(0, |l| l.chars().count()) as u64 + 1;
        InputError::NotUtf8 { line, column }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    const SMALL: Cap = Cap {
        what: "test file",
        max_bytes: 8,
        why: "a test",
    };

    #[test]
    fn a_regular_file_within_its_cap_is_read_whole() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, "12345678").unwrap();
        assert_eq!(read_text(&p, SMALL).unwrap(), "12345678");
    }

    #[test]
    fn a_file_one_byte_over_its_cap_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, "123456789").unwrap();
        match read(&p, SMALL) {
            Err(InputError::TooLarge { size: 9, .. }) => {}
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn devices_and_folders_are_refused_by_kind() {
        let dir = tempfile::tempdir().unwrap();
        for (p, kind) in [
            (Path::new("/dev/zero"), "a character device"),
            (dir.path(), "a folder"),
        ] {
            match read(p, MISSION) {
                Err(InputError::NotRegular { kind: k, .. }) => assert_eq!(k, kind),
                other => panic!("{}: {other:?}", p.display()),
            }
        }
    }

    #[test]
    fn a_fifo_without_a_writer_is_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("pipe");
        let c = std::ffi::CString::new(p.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: `c` is a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        // A blocking open would never return: run it on a thread and wait for the answer.
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(read(&p, MISSION).map(|_| ()));
        });
        match rx.recv_timeout(Duration::from_secs(60)) {
            Ok(Err(InputError::NotRegular { kind, .. })) => assert_eq!(kind, "a FIFO (named pipe)"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn text_that_is_not_utf8_names_where_it_stops_being_text() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, b"ab\ncd\xff").unwrap();
        match read_text(&p, SMALL) {
            Err(InputError::NotUtf8 { line: 2, column: 3 }) => {}
            other => panic!("{other:?}"),
        }
    }
}
