//! Plugin log lines from a host process back to the executive's `tracing`.
//!
//! The host writes each line as one record into a pipe, without blocking (a full pipe drops
//! the line rather than stall the plugin's call); a thread of the executive reads the pipe
//! and re-emits every record at its level, with the plugin id, off the tick path. Records are
//! at most [`RECORD_MAX`] bytes, so each write is atomic (`PIPE_BUF`).
//!
//! Record: level (1 byte), id length (2 bytes, little-endian), message length (2 bytes),
//! id, message.

use seahelm_plugin_api::LogLevel;
use std::io::Read;
use std::os::fd::OwnedFd;

/// Largest record, bytes (≤ PIPE_BUF = 4096 on Linux).
pub const RECORD_MAX: usize = 4096;
const HEADER: usize = 5;

/// Encodes one record into `buf`, cutting the message to fit; returns its length.
pub fn encode(level: LogLevel, id: &str, message: &str, buf: &mut [u8; RECORD_MAX]) -> usize {
    let id = cut(id, 256);
    let message = cut(message, RECORD_MAX - HEADER - id.len());
    buf[0] = level as u8;
    buf[1..3].copy_from_slice(&(id.len() as u16).to_le_bytes());
    buf[3..5].copy_from_slice(&(message.len() as u16).to_le_bytes());
    buf[HEADER..HEADER + id.len()].copy_from_slice(id.as_bytes());
    let m = HEADER + id.len();
    buf[m..m + message.len()].copy_from_slice(message.as_bytes());
    m + message.len()
}

/// The longest prefix of `s` of at most `max` bytes that ends on a char boundary.
fn cut(s: &str, max: usize) -> &str {
    if s.len() <= max {
        return s;
    }
    let mut end = max;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    &s[..end]
}

/// Decodes every whole record at the start of `buf`, calling `emit` on each; returns the
/// bytes consumed (a trailing partial record stays for the next read).
pub fn decode(buf: &[u8], mut emit: impl FnMut(LogLevel, &str, &str)) -> usize {
    let mut at = 0;
    while buf.len() - at >= HEADER {
        let r = &buf[at..];
        let id_len = u16::from_le_bytes([r[1], r[2]]) as usize;
        let msg_len = u16::from_le_bytes([r[3], r[4]]) as usize;
        let total = HEADER + id_len + msg_len;
        if r.len() < total {
            break;
        }
        let level = match r[0] {
            0 => LogLevel::Error,
            1 => LogLevel::Warn,
            2 => LogLevel::Info,
            3 => LogLevel::Debug,
            _ => LogLevel::Trace,
        };
        let id = String::from_utf8_lossy(&r[HEADER..HEADER + id_len]);
        let msg = String::from_utf8_lossy(&r[HEADER + id_len..total]);
        emit(level, &id, &msg);
        at += total;
    }
    at
}

fn emit(level: LogLevel, plugin: &str, message: &str) {
    match level {
        LogLevel::Error => {
            tracing::error!(target: "seahelm::plugin", plugin, isolated = true, "{message}")
        }
        LogLevel::Warn => {
            tracing::warn!(target: "seahelm::plugin", plugin, isolated = true, "{message}")
        }
        LogLevel::Info => {
            tracing::info!(target: "seahelm::plugin", plugin, isolated = true, "{message}")
        }
        LogLevel::Debug => {
            tracing::debug!(target: "seahelm::plugin", plugin, isolated = true, "{message}")
        }
        LogLevel::Trace => {
            tracing::trace!(target: "seahelm::plugin", plugin, isolated = true, "{message}")
        }
    }
}

/// Emits every whole record already in `pipe`, without waiting for more.
pub fn drain(pipe: &OwnedFd) {
    use std::os::fd::AsRawFd;
    let fd = pipe.as_raw_fd();
    let mut buf = vec![0u8; 16 * RECORD_MAX];
    let mut have = 0;
    loop {
        let mut poll = libc::pollfd {
            fd,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: one valid pollfd; a zero timeout never blocks.
        if unsafe { libc::poll(&mut poll, 1, 0) } <= 0 || poll.revents & libc::POLLIN == 0 {
            break;
        }
        // SAFETY: reading into the free tail of buf; poll said data is there.
        let n = unsafe { libc::read(fd, buf[have..].as_mut_ptr().cast(), buf.len() - have) };
        if n <= 0 {
            break;
        }
        have += n as usize;
        let used = decode(&buf[..have], emit);
        buf.copy_within(used..have, 0);
        have -= used;
    }
}

/// Reads `pipe` on a thread of its own until the host closes it, re-emitting every record.
/// The thread inherits the spawning thread's default `tracing` subscriber.
pub fn forward(pipe: OwnedFd, id: &str) {
    let dispatch = tracing::dispatcher::get_default(|d| d.clone());
    let name = format!("plugin-log {id}");
    let spawned = std::thread::Builder::new().name(name).spawn(move || {
        tracing::dispatcher::with_default(&dispatch, || {
            let mut file = std::fs::File::from(pipe);
            let mut buf = vec![0u8; 4 * RECORD_MAX];
            let mut have = 0;
            loop {
                match file.read(&mut buf[have..]) {
                    Ok(0) | Err(_) => break,
                    Ok(n) => have += n,
                }
                let used = decode(&buf[..have], emit);
                buf.copy_within(used..have, 0);
                have -= used;
            }
        })
    });
    if let Err(e) = spawned {
        tracing::warn!(
            plugin = id,
            "plugin log lines are lost: no reader thread: {e}"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_round_trip_and_a_partial_record_waits() {
        let mut a = [0u8; RECORD_MAX];
        let n = encode(
            LogLevel::Warn,
            "v.guidance.x",
            "integrator saturated",
            &mut a,
        );
        assert_eq!(n, HEADER + 12 + 20);
        let mut stream = a[..n].to_vec();
        let mut b = [0u8; RECORD_MAX];
        let m = encode(LogLevel::Error, "v.guidance.x", "é", &mut b);
        stream.extend_from_slice(&b[..m - 1]);
        let mut seen = Vec::new();
        let used = decode(&stream, |l, id, msg| {
            seen.push((l, id.to_string(), msg.to_string()))
        });
        assert_eq!(used, n);
        assert_eq!(
            seen,
            [(
                LogLevel::Warn,
                "v.guidance.x".into(),
                "integrator saturated".into()
            )]
        );
    }

    #[test]
    fn a_long_message_is_cut_on_a_char_boundary_to_fit_one_atomic_write() {
        let mut a = [0u8; RECORD_MAX];
        let long = "ü".repeat(3000);
        let n = encode(LogLevel::Info, "id", &long, &mut a);
        assert!(n <= RECORD_MAX);
        let mut msg_len = 0;
        decode(&a[..n], |_, _, m| msg_len = m.chars().count());
        assert_eq!(msg_len, (RECORD_MAX - HEADER - 2) / 2);
    }
}
