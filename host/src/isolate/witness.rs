//! What the executive establishes about a host's sandbox without taking the plugin's word
//! for it. Everything in the host's shared page is within the plugin's reach, and the
//! plugin's code (its initialisers, its constructor) runs before the host serves, so the
//! page cannot carry the sandbox's report. Two witnesses the plugin cannot forge instead:
//!
//! - the **status pipe**: the host writes what [`super::sandbox::enter`] enforced as one
//!   4-byte word into a pipe and closes its end *before* the dynamic loader maps the plugin.
//!   The first four bytes in the pipe are therefore the host's, whatever the plugin writes
//!   afterwards (it could reach the executive's end through `/proc` only where Landlock is
//!   missing; extra bytes are noticed and ignored);
//! - the kernel's own view, `/proc/PID/status` of the host (`NoNewPrivs:`, `Seccomp:`,
//!   `Seccomp_filters:`), read by the executive. A process can add restrictions but never
//!   drop them, so these lines bound what the plugin could have undone; they cannot prove
//!   that the *host* took them (a plugin may set no_new_privs and install a filter of its
//!   own), which is what the pipe says.
//!
//! A layer counts as enforced only when both agree (Landlock has no `/proc` line: the pipe
//! alone says it).

use super::sandbox::{SandboxStatus, SECCOMP_FILTERS};
use std::os::fd::{AsRawFd, OwnedFd};

/// The kernel's view of a process's restrictions, from `/proc/PID/status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct KernelView {
    pub no_new_privs: bool,
    /// 0 none, 1 strict, 2 filter.
    pub seccomp_mode: u32,
    pub seccomp_filters: u32,
}

impl KernelView {
    /// Reads `/proc/PID/status`; `None` if it cannot be read (the process is gone).
    pub fn of(pid: u32) -> Option<KernelView> {
        let text = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
        Some(KernelView::parse(&text))
    }

    /// Parses the text of a `/proc/PID/status` file; a missing line reads as "not set".
    pub fn parse(text: &str) -> KernelView {
        let field = |name: &str| -> u32 {
            text.lines()
                .find_map(|l| l.strip_prefix(name)?.strip_prefix(':'))
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or(0)
        };
        KernelView {
            no_new_privs: field("NoNewPrivs") == 1,
            seccomp_mode: field("Seccomp"),
            seccomp_filters: field("Seccomp_filters"),
        }
    }
}

/// What the status pipe held: the host's word, and whether anything else was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PipeReport {
    /// The first four bytes, `None` if the host wrote fewer.
    pub word: Option<u32>,
    /// Bytes after the host's word: someone else wrote into the pipe.
    pub tampered: bool,
}

/// Reads the executive's end of the status pipe without blocking (it is non-blocking).
pub fn read_pipe(fd: &OwnedFd) -> PipeReport {
    let mut word = [0u8; 4];
    let mut got = 0usize;
    let mut extra = 0usize;
    let mut buf = [0u8; 64];
    loop {
        let into: &mut [u8] = if got < 4 { &mut word[got..] } else { &mut buf };
        // SAFETY: a valid buffer of `into.len()` bytes and a descriptor we own.
        let n = unsafe { libc::read(fd.as_raw_fd(), into.as_mut_ptr().cast(), into.len()) };
        if n <= 0 {
            break;
        }
        if got < 4 {
            got += n as usize;
        } else {
            extra += n as usize;
        }
    }
    PipeReport {
        word: (got == 4).then(|| u32::from_le_bytes(word)),
        tampered: extra > 0,
    }
}

/// What is enforced: each layer the host reported *and* the kernel shows.
pub fn establish(report: PipeReport, kernel: Option<KernelView>) -> SandboxStatus {
    let Some(word) = report.word else {
        return SandboxStatus::NONE;
    };
    let claimed = SandboxStatus::from_word(word);
    let kernel = kernel.unwrap_or_default();
    SandboxStatus {
        no_new_privs: claimed.no_new_privs && kernel.no_new_privs,
        seccomp: claimed.seccomp
            && kernel.seccomp_mode == 2
            && kernel.seccomp_filters >= SECCOMP_FILTERS,
        landlock: claimed.landlock,
    }
}

#[cfg(test)]
mod tests {
    use super::super::sandbox::Landlock;
    use super::*;

    const STATUS: &str = "Name:\tseahelm\nUmask:\t0022\nState:\tS (sleeping)\n\
        NoNewPrivs:\t1\nSeccomp:\t2\nSeccomp_filters:\t3\nSpeculation_Store_Bypass:\tthread vulnerable\n";

    #[test]
    fn the_kernel_view_is_read_from_its_three_lines() {
        assert_eq!(
            KernelView::parse(STATUS),
            KernelView {
                no_new_privs: true,
                seccomp_mode: 2,
                seccomp_filters: 3
            }
        );
        assert_eq!(KernelView::parse("Name:\tx\n"), KernelView::default());
    }

    const ALL: SandboxStatus = SandboxStatus {
        no_new_privs: true,
        seccomp: true,
        landlock: Landlock::Full,
    };

    #[test]
    fn a_layer_counts_only_when_the_host_reported_it_and_the_kernel_shows_it() {
        let full = KernelView::parse(STATUS);
        let honest = PipeReport {
            word: Some(ALL.to_word()),
            tampered: false,
        };
        assert_eq!(establish(honest, Some(full)), ALL);
        // The host reported nothing enforced; the plugin set no_new_privs and installed a
        // filter of its own: the kernel shows both, the host's word does not.
        let none = PipeReport {
            word: Some(SandboxStatus::NONE.to_word()),
            tampered: false,
        };
        assert_eq!(establish(none, Some(full)), SandboxStatus::NONE);
        // Fewer filters than the host installs: not the host's filter.
        let one = KernelView {
            seccomp_filters: 1,
            ..full
        };
        assert!(!establish(honest, Some(one)).seccomp);
        // No word at all, or the process is gone.
        let silent = PipeReport {
            word: None,
            tampered: false,
        };
        assert_eq!(establish(silent, Some(full)), SandboxStatus::NONE);
        let gone = establish(honest, None);
        assert!(!gone.no_new_privs && !gone.seccomp);
    }

    #[test]
    fn the_first_word_in_the_pipe_is_the_hosts_and_extra_bytes_are_noticed() {
        use std::io::Write;
        let (r, w) = std::io::pipe().unwrap();
        let r: OwnedFd = r.into();
        // SAFETY: fcntl on a descriptor we own.
        unsafe {
            let fl = libc::fcntl(r.as_raw_fd(), libc::F_GETFL);
            libc::fcntl(r.as_raw_fd(), libc::F_SETFL, fl | libc::O_NONBLOCK);
        }
        let mut w = w;
        w.write_all(&0x8000_0001u32.to_le_bytes()).unwrap();
        w.write_all(&ALL.to_word().to_le_bytes()).unwrap();
        drop(w);
        assert_eq!(
            read_pipe(&r),
            PipeReport {
                word: Some(0x8000_0001),
                tampered: true
            }
        );
    }
}
