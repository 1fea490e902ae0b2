//! The host process's sandbox (docs/PLUGIN_API.md, "The sandbox"), entered after the plugin
//! file has been verified into its sealed memfd and before the dynamic loader maps it: none
//! of the plugin's code (its initialisers, its constructor, its calls) runs outside it.
//!
//! Three layers, each taken without privileges and each kept once taken:
//!
//! - `PR_SET_NO_NEW_PRIVS`: no privilege gain through set-uid files or file capabilities
//!   (and the condition for an unprivileged seccomp filter);
//! - Landlock (best effort, up to ABI 6): no file may be written, created, renamed or removed
//!   anywhere but in the host's scratch folder; the dynamic loader's folders and a few
//!   system files are readable; TCP bind and connect are refused; signals to processes
//!   outside the host and abstract UNIX sockets outside it are refused. On a kernel without
//!   Landlock the host still runs, and says so;
//! - seccomp (a BPF filter): `execve`/`execveat` kill the host (SIGSYS); networking, new
//!   processes (`fork`, `vfork`, a `clone` without `CLONE_THREAD`), `ptrace`, mounts,
//!   namespaces, kernel modules, `bpf`, `io_uring` and the like fail with `EPERM`; `clone3`
//!   fails with `ENOSYS`, so that the C library falls back to `clone`, whose flags the filter
//!   can read (threads are allowed). Every other system call is allowed: the filter is a
//!   deny list, so that the host's shared page, its futex wake-ups and the plugin's ordinary
//!   work (memory, time, threads, its log pipe) are untouched.

use landlock::{
    path_beneath_rules, Access, AccessFs, AccessNet, Ruleset, RulesetAttr, RulesetCreatedAttr,
    RulesetStatus, Scope, ABI,
};
use seccompiler::{
    BpfProgram, SeccompAction, SeccompCmpArgLen, SeccompCmpOp, SeccompCondition, SeccompFilter,
    SeccompRule, TargetArch,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How much of Landlock the kernel enforced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Landlock {
    /// The kernel has no Landlock (or it is disabled): file and signal rules are not enforced.
    NotEnforced = 0,
    /// Some of the requested rights are enforced (an older Landlock ABI).
    Partial = 1,
    /// Everything requested is enforced.
    Full = 2,
}

/// Which layers a host takes on. Flights always take [`Layers::All`]; the others exist only
/// for the library's callers that measure what a layer costs (the `isolated_call` bench) or
/// test that the executive's view of the sandbox cannot be forged. No command-line option
/// or vehicle key selects them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layers {
    /// no_new_privs, Landlock and seccomp.
    All,
    /// no_new_privs and Landlock, no seccomp filter.
    NoSeccomp,
    /// Nothing: the host runs with the executive's rights.
    None,
}

impl Layers {
    /// The word on the host's command line.
    pub fn as_arg(self) -> &'static str {
        match self {
            Layers::All => "all",
            Layers::NoSeccomp => "no-seccomp",
            Layers::None => "none",
        }
    }

    pub fn from_arg(s: &str) -> Option<Layers> {
        [Layers::All, Layers::NoSeccomp, Layers::None]
            .into_iter()
            .find(|l| l.as_arg() == s)
    }
}

/// What the host's sandbox enforces, as the executive established it (see
/// [`super::proxy::Isolated::sandbox`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SandboxStatus {
    pub no_new_privs: bool,
    pub seccomp: bool,
    pub landlock: Landlock,
}

impl SandboxStatus {
    /// Nothing enforced (a host that has not entered its sandbox).
    pub const NONE: SandboxStatus = SandboxStatus {
        no_new_privs: false,
        seccomp: false,
        landlock: Landlock::NotEnforced,
    };

    /// The word the host sends through its status pipe: bit 0 no_new_privs, bit 1 seccomp, bits 2–3
    /// the Landlock level, bit 31 set once the sandbox was entered.
    pub fn to_word(self) -> u32 {
        (1 << 31)
            | u32::from(self.no_new_privs)
            | (u32::from(self.seccomp) << 1)
            | ((self.landlock as u32) << 2)
    }

    /// The inverse of [`SandboxStatus::to_word`]; `NONE` for a word never written.
    pub fn from_word(w: u32) -> SandboxStatus {
        if w & (1 << 31) == 0 {
            return SandboxStatus::NONE;
        }
        SandboxStatus {
            no_new_privs: w & 1 != 0,
            seccomp: w & 2 != 0,
            landlock: match (w >> 2) & 3 {
                2 => Landlock::Full,
                1 => Landlock::Partial,
                _ => Landlock::NotEnforced,
            },
        }
    }

    /// Everything is enforced.
    pub fn is_complete(self) -> bool {
        self.no_new_privs && self.seccomp && self.landlock == Landlock::Full
    }
}

impl std::fmt::Display for SandboxStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let on = |b: bool| if b { "enforced" } else { "not enforced" };
        let landlock = match self.landlock {
            Landlock::Full => "enforced",
            Landlock::Partial => "partially enforced",
            Landlock::NotEnforced => "not enforced",
        };
        write!(
            f,
            "no_new_privs {}, seccomp {}, Landlock {landlock}",
            on(self.no_new_privs),
            on(self.seccomp)
        )
    }
}

/// The Landlock ABI whose rights are asked for (and tested): file system, TCP and scopes.
const LANDLOCK_ABI: ABI = ABI::V6;

/// Folders the dynamic loader and the C library read from (those that exist).
const READ_DIRS: &[&str] = &["/lib", "/lib64", "/usr/lib", "/usr/lib64", "/usr/local/lib"];
/// Single files read-only.
const READ_FILES: &[&str] = &[
    "/etc/ld.so.cache",
    "/etc/ld.so.preload",
    "/etc/localtime",
    "/dev/urandom",
];

/// The number of seccomp filters [`enter`] installs (`Seccomp_filters:` in
/// `/proc/PID/status` is at least this once they are in place).
pub const SECCOMP_FILTERS: u32 = 3;

/// Enters the sandbox: no_new_privs, then Landlock, then seccomp (those of `layers`). What
/// could not be applied is logged as a warning through the log pipe; the host serves either
/// way.
pub fn enter(scratch: &Path, layers: Layers) -> SandboxStatus {
    if layers == Layers::None {
        return SandboxStatus::NONE;
    }
    let warn = |what: &str| {
        super::serve::host_log(
            seahelm_plugin_api::LogLevel::Warn,
            &format!("sandbox: {what}"),
        )
    };
    // SAFETY: prctl with constant arguments.
    let no_new_privs = unsafe { libc::prctl(libc::PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) } == 0;
    if !no_new_privs {
        warn(&format!(
            "no_new_privs refused: {}",
            std::io::Error::last_os_error()
        ));
    }
    let landlock = match landlock(scratch) {
        Ok(l) => l,
        Err(e) => {
            warn(&format!("Landlock not enforced: {e}"));
            Landlock::NotEnforced
        }
    };
    if landlock != Landlock::Full {
        warn(&format!(
            "Landlock {} on this kernel: file writes, TCP and signals are not fully confined",
            if landlock == Landlock::Partial {
                "only partially enforced"
            } else {
                "not enforced"
            }
        ));
    }
    let seccomp = match (layers == Layers::All).then(seccomp) {
        None => false,
        Some(Ok(())) => true,
        Some(Err(e)) => {
            warn(&format!("seccomp filter not installed: {e}"));
            false
        }
    };
    SandboxStatus {
        no_new_privs,
        seccomp,
        landlock,
    }
}

fn landlock(scratch: &Path) -> Result<Landlock, landlock::RulesetError> {
    let abi = LANDLOCK_ABI;
    let read = AccessFs::from_read(abi);
    // Directories named by the loader's search path (the executive's environment).
    let library_path: Vec<PathBuf> = std::env::var_os("LD_LIBRARY_PATH")
        .map(|v| std::env::split_paths(&v).collect())
        .unwrap_or_default();
    let status = Ruleset::default()
        .handle_access(AccessFs::from_all(abi))?
        .handle_access(AccessNet::from_all(abi))?
        .scope(Scope::from_all(abi))?
        .create()?
        .add_rules(path_beneath_rules(READ_DIRS, read))?
        .add_rules(path_beneath_rules(READ_FILES, read))?
        .add_rules(path_beneath_rules(&library_path, read))?
        // The process's own entries (maps, status, the memfd's /proc/self/fd link).
        .add_rules(path_beneath_rules(["/proc/self"], read))?
        .add_rules(path_beneath_rules(
            ["/dev/null"],
            AccessFs::ReadFile | AccessFs::WriteFile,
        ))?
        .add_rules(path_beneath_rules([scratch], AccessFs::from_all(abi)))?
        .restrict_self()?;
    Ok(match status.ruleset {
        RulesetStatus::FullyEnforced => Landlock::Full,
        RulesetStatus::PartiallyEnforced => Landlock::Partial,
        RulesetStatus::NotEnforced => Landlock::NotEnforced,
    })
}

/// System calls that fail with `EPERM`.
const EPERM_SYSCALLS: &[libc::c_long] = &[
    // networking
    libc::SYS_socket,
    libc::SYS_socketpair,
    libc::SYS_connect,
    libc::SYS_bind,
    libc::SYS_listen,
    libc::SYS_accept,
    libc::SYS_accept4,
    libc::SYS_sendto,
    libc::SYS_sendmsg,
    libc::SYS_sendmmsg,
    libc::SYS_recvfrom,
    libc::SYS_recvmsg,
    libc::SYS_recvmmsg,
    // new processes (clone is conditional, below)
    #[cfg(target_arch = "x86_64")]
    libc::SYS_fork,
    #[cfg(target_arch = "x86_64")]
    libc::SYS_vfork,
    // other processes, mounts, namespaces, the kernel
    libc::SYS_ptrace,
    libc::SYS_process_vm_readv,
    libc::SYS_process_vm_writev,
    libc::SYS_mount,
    libc::SYS_umount2,
    libc::SYS_pivot_root,
    libc::SYS_chroot,
    libc::SYS_unshare,
    libc::SYS_setns,
    libc::SYS_open_tree,
    libc::SYS_move_mount,
    libc::SYS_fsopen,
    libc::SYS_fsmount,
    libc::SYS_init_module,
    libc::SYS_finit_module,
    libc::SYS_delete_module,
    libc::SYS_kexec_load,
    libc::SYS_reboot,
    libc::SYS_swapon,
    libc::SYS_swapoff,
    libc::SYS_bpf,
    libc::SYS_perf_event_open,
    libc::SYS_userfaultfd,
    libc::SYS_keyctl,
    libc::SYS_add_key,
    libc::SYS_request_key,
    // io_uring runs operations without passing through this filter
    libc::SYS_io_uring_setup,
    libc::SYS_io_uring_enter,
    libc::SYS_io_uring_register,
];

/// A system call number as seccompiler takes it (`c_long` is narrower than `i64` on 32-bit
/// targets).
#[allow(clippy::useless_conversion)]
fn syscall_number(nr: libc::c_long) -> i64 {
    i64::from(nr)
}

/// The filters, in the order they are installed. Stacked, the kernel takes the strictest
/// answer of all of them for each call.
fn filters() -> Result<Vec<BpfProgram>, seccompiler::Error> {
    let arch = TargetArch::try_from(std::env::consts::ARCH)?;
    let deny = |calls: &[(libc::c_long, Vec<SeccompRule>)], action: SeccompAction| {
        let rules: BTreeMap<i64, Vec<SeccompRule>> = calls
            .iter()
            .map(|(nr, r)| (syscall_number(*nr), r.clone()))
            .collect();
        SeccompFilter::new(rules, SeccompAction::Allow, action, arch)
            .and_then(BpfProgram::try_from)
            .map_err(seccompiler::Error::Backend)
    };
    // A clone that makes a process, not a thread: (flags & CLONE_THREAD) == 0.
    let not_a_thread = SeccompRule::new(vec![SeccompCondition::new(
        0,
        SeccompCmpArgLen::Qword,
        SeccompCmpOp::MaskedEq(libc::CLONE_THREAD as u64),
        0,
    )?])?;
    let mut eperm: Vec<(libc::c_long, Vec<SeccompRule>)> =
        EPERM_SYSCALLS.iter().map(|&nr| (nr, vec![])).collect();
    eperm.push((libc::SYS_clone, vec![not_a_thread]));
    Ok(vec![
        deny(&eperm, SeccompAction::Errno(libc::EPERM as u32))?,
        deny(
            &[(libc::SYS_clone3, vec![])],
            SeccompAction::Errno(libc::ENOSYS as u32),
        )?,
        deny(
            &[(libc::SYS_execve, vec![]), (libc::SYS_execveat, vec![])],
            SeccompAction::KillProcess,
        )?,
    ])
}

fn seccomp() -> Result<(), seccompiler::Error> {
    for f in filters()? {
        seccompiler::apply_filter(&f)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_status_word_round_trips() {
        for no_new_privs in [false, true] {
            for seccomp in [false, true] {
                for landlock in [Landlock::NotEnforced, Landlock::Partial, Landlock::Full] {
                    let s = SandboxStatus {
                        no_new_privs,
                        seccomp,
                        landlock,
                    };
                    assert_eq!(SandboxStatus::from_word(s.to_word()), s);
                }
            }
        }
        assert_eq!(SandboxStatus::from_word(0), SandboxStatus::NONE);
        assert_eq!(
            SandboxStatus::from_word(0x8000_000b),
            SandboxStatus {
                no_new_privs: true,
                seccomp: true,
                landlock: Landlock::Full
            }
        );
    }

    #[test]
    fn the_filters_compile_for_this_machine() {
        let f = filters().unwrap();
        assert_eq!(f.len(), SECCOMP_FILTERS as usize);
        assert!(f.iter().all(|p| !p.is_empty()));
    }
}
