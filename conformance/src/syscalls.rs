//! The system-call probe of `no_tick_syscalls`: which calls the tick path makes that it must
//! not (docs/PLUGIN_API.md, "forbidden on the tick path").
//!
//! The child forks a probe process for the check. The probe installs a seccomp filter that
//! traps (`SECCOMP_RET_TRAP`) every forbidden system call: a write to any file descriptor but
//! the probe's own result pipe (stdout and stderr included), opening files, sockets, sleeping
//! (`nanosleep`, `clock_nanosleep`), waiting on a futex (a contended lock, a condition
//! variable, a channel), and spawning (`clone`, `clone3`, `fork`, `vfork`, `execve`,
//! `execveat`). The `SIGSYS` handler counts each by category and makes the call fail with
//! `EPERM` — the call is never made, so a plugin that sleeps 50 ms costs no time. The probe
//! then runs the tick-path calls, writes the counts into the pipe and exits; the filter dies
//! with it, so the other checks run unfiltered. No `ptrace`, no `LD_PRELOAD`, no privileges
//! (`PR_SET_NO_NEW_PRIVS` is enough for a filter of one's own).
//!
//! Linux on x86_64 only; elsewhere the check is skipped, saying so.

/// What the probe counted, by category.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// `write`, `writev`, `pwrite64`, … to a file descriptor (stdout and stderr included).
    pub output: u64,
    /// `open`, `openat`, `creat`, `socket`, `connect`, `sendto`, `sendmsg`.
    pub files: u64,
    /// `nanosleep`, `clock_nanosleep`.
    pub sleep: u64,
    /// A futex wait: a lock that was contended, a condition variable, a channel.
    pub lock: u64,
    /// `clone`, `clone3`, `fork`, `vfork`, `execve`, `execveat`.
    pub spawn: u64,
    /// The tick-path calls that returned an error (or panicked).
    pub errors: u64,
    /// The tick-path calls made.
    pub calls: u64,
    /// A trapped call was made with every signal blocked (glibc does that around `clone`),
    /// which the kernel answers by killing the probe: counted as one spawn, the other
    /// counts are lost.
    pub killed: bool,
}

impl Counts {
    pub fn forbidden(&self) -> u64 {
        self.output + self.files + self.sleep + self.lock + self.spawn
    }

    /// "2 writes (stdout, stderr or a file), 1 sleep" — the non-zero categories.
    pub fn describe(&self) -> String {
        let parts: Vec<String> = [
            (
                self.output,
                "write (stdout, stderr or a file)",
                "writes (stdout, stderr or a file)",
            ),
            (
                self.files,
                "file or socket opened",
                "files or sockets opened",
            ),
            (self.sleep, "sleep", "sleeps"),
            (
                self.lock,
                "futex wait (a blocking lock)",
                "futex waits (blocking locks)",
            ),
            (
                self.spawn,
                "thread or process spawned",
                "threads or processes spawned",
            ),
        ]
        .iter()
        .filter(|(n, _, _)| *n > 0)
        .map(|(n, one, many)| format!("{n} {}", if *n == 1 { one } else { many }))
        .collect();
        let mut text = parts.join(", ");
        if self.killed {
            text.push_str(
                " (trapped with every signal blocked, as glibc does around `clone`, which ends \
                 the probe process)",
            );
        }
        text
    }
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
mod imp {
    use super::Counts;
    use std::sync::atomic::{AtomicU64, Ordering};

    static OUTPUT: AtomicU64 = AtomicU64::new(0);
    static FILES: AtomicU64 = AtomicU64::new(0);
    static SLEEP: AtomicU64 = AtomicU64::new(0);
    static LOCK: AtomicU64 = AtomicU64::new(0);
    static SPAWN: AtomicU64 = AtomicU64::new(0);

    const AUDIT_ARCH_X86_64: u32 = 0xc000_003e;
    const WRITES: &[i64] = &[
        libc::SYS_write,
        libc::SYS_writev,
        libc::SYS_pwrite64,
        libc::SYS_pwritev,
        libc::SYS_pwritev2,
    ];
    const FILES_: &[i64] = &[
        libc::SYS_open,
        libc::SYS_openat,
        libc::SYS_creat,
        libc::SYS_socket,
        libc::SYS_connect,
        libc::SYS_sendto,
        libc::SYS_sendmsg,
    ];
    const SLEEPS: &[i64] = &[libc::SYS_nanosleep, libc::SYS_clock_nanosleep];
    const SPAWNS: &[i64] = &[
        libc::SYS_clone,
        libc::SYS_clone3,
        libc::SYS_fork,
        libc::SYS_vfork,
        libc::SYS_execve,
        libc::SYS_execveat,
    ];
    /// futex operations that wait (after masking FUTEX_PRIVATE_FLAG and
    /// FUTEX_CLOCK_REALTIME): WAIT, LOCK_PI, WAIT_BITSET, WAIT_REQUEUE_PI, LOCK_PI2.
    const FUTEX_WAITS: &[u32] = &[0, 6, 9, 11, 13];

    extern "C" fn on_sigsys(_: libc::c_int, info: *mut libc::siginfo_t, ctx: *mut libc::c_void) {
        // SAFETY: the kernel hands a valid siginfo for SIGSYS, whose `_sigsys` member holds
        // `void *call_addr; int syscall; unsigned arch` after the three leading ints and their
        // padding (offset 16 + 8 on x86_64); and a valid ucontext_t, whose saved RAX becomes
        // the trapped call's return value.
        unsafe {
            let nr = i64::from(*(info as *const u8).add(24).cast::<i32>());
            let counter = if WRITES.contains(&nr) {
                &OUTPUT
            } else if FILES_.contains(&nr) {
                &FILES
            } else if SLEEPS.contains(&nr) {
                &SLEEP
            } else if SPAWNS.contains(&nr) {
                &SPAWN
            } else {
                &LOCK
            };
            counter.fetch_add(1, Ordering::Relaxed);
            let uc = ctx.cast::<libc::ucontext_t>();
            (*uc).uc_mcontext.gregs[libc::REG_RAX as usize] = -i64::from(libc::EPERM);
        }
    }

    /// A tiny BPF assembler: forward jumps to labels, resolved at the end.
    enum Op {
        LdAbs(u32),
        And(u32),
        /// Jump to the label when A == k, else fall through.
        JeqTo(u32, usize),
        Ret(u32),
        Label(usize),
    }

    fn assemble(ops: &[Op]) -> Vec<libc::sock_filter> {
        let mut at = std::collections::HashMap::new();
        let mut n = 0usize;
        for op in ops {
            match op {
                Op::Label(l) => {
                    at.insert(*l, n);
                }
                _ => n += 1,
            }
        }
        let mut out = Vec::with_capacity(n);
        for op in ops {
            let i = out.len();
            let f = |code: u32, jt: u8, jf: u8, k: u32| libc::sock_filter {
                code: code as u16,
                jt,
                jf,
                k,
            };
            match op {
                Op::Label(_) => continue,
                Op::LdAbs(k) => out.push(f(libc::BPF_LD | libc::BPF_W | libc::BPF_ABS, 0, 0, *k)),
                Op::And(k) => out.push(f(libc::BPF_ALU | libc::BPF_AND | libc::BPF_K, 0, 0, *k)),
                Op::Ret(k) => out.push(f(libc::BPF_RET | libc::BPF_K, 0, 0, *k)),
                Op::JeqTo(k, l) => {
                    let jt = at[l] - (i + 1);
                    out.push(f(
                        libc::BPF_JMP | libc::BPF_JEQ | libc::BPF_K,
                        jt as u8,
                        0,
                        *k,
                    ));
                }
            }
        }
        out
    }

    fn filter(pipe_fd: i32) -> Vec<libc::sock_filter> {
        const ALLOW: usize = 0;
        const TRAP: usize = 1;
        const FD: usize = 2;
        const FUTEX: usize = 3;
        // seccomp_data: nr at 0, arch at 4, args[i] at 16 + 8i (low word first).
        let mut ops = vec![
            Op::LdAbs(4),
            Op::JeqTo(AUDIT_ARCH_X86_64, 10),
            Op::Ret(libc::SECCOMP_RET_ALLOW),
            Op::Label(10),
            Op::LdAbs(0),
        ];
        for &nr in WRITES {
            ops.push(Op::JeqTo(nr as u32, FD));
        }
        for &nr in FILES_.iter().chain(SLEEPS).chain(SPAWNS) {
            ops.push(Op::JeqTo(nr as u32, TRAP));
        }
        ops.push(Op::JeqTo(libc::SYS_futex as u32, FUTEX));
        ops.push(Op::JeqTo(libc::SYS_futex_waitv as u32, TRAP));
        ops.extend([
            Op::Label(ALLOW),
            Op::Ret(libc::SECCOMP_RET_ALLOW),
            Op::Label(FD),
            Op::LdAbs(16),
            Op::JeqTo(pipe_fd as u32, ALLOW + 100),
            Op::Label(TRAP),
            Op::Ret(libc::SECCOMP_RET_TRAP),
            Op::Label(FUTEX),
            Op::LdAbs(24),
            Op::And(0x7f),
        ]);
        for &w in FUTEX_WAITS {
            ops.push(Op::JeqTo(w, TRAP + 100));
        }
        ops.extend([
            Op::Label(ALLOW + 100),
            Op::Ret(libc::SECCOMP_RET_ALLOW),
            Op::Label(TRAP + 100),
            Op::Ret(libc::SECCOMP_RET_TRAP),
        ]);
        assemble(&ops)
    }

    /// Runs `calls` in a forked probe process under the filter and returns what it counted,
    /// or why it could not. `deadline_s` bounds the wait for a plugin that never returns.
    pub fn probe(calls: &mut dyn FnMut() -> (u64, u64), deadline_s: u64) -> Result<Counts, String> {
        let mut fds = [0i32; 2];
        // SAFETY: pipe2 writes two descriptors into the array it is given.
        if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
            return Err(format!("pipe: {}", std::io::Error::last_os_error()));
        }
        let [rd, wr] = fds;
        let mut prog_ops = filter(wr);
        // SAFETY: the child is single-threaded (the conformance child runs its checks on its
        // main thread), so the forked process may go on running Rust code.
        let pid = unsafe { libc::fork() };
        if pid < 0 {
            return Err(format!("fork: {}", std::io::Error::last_os_error()));
        }
        if pid == 0 {
            // The probe process: never returns.
            // SAFETY: plain syscalls on this process; the handler only touches atomics and
            // the saved registers; `_exit` skips every destructor.
            unsafe {
                libc::close(rd);
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                let mut sa: libc::sigaction = std::mem::zeroed();
                sa.sa_sigaction = on_sigsys as *const () as libc::sighandler_t;
                sa.sa_flags = libc::SA_SIGINFO;
                libc::sigemptyset(&mut sa.sa_mask);
                libc::sigaction(libc::SIGSYS, &sa, std::ptr::null_mut());
                let prog = libc::sock_fprog {
                    len: prog_ops.len() as u16,
                    filter: prog_ops.as_mut_ptr(),
                };
                if libc::prctl(libc::PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0
                    || libc::prctl(
                        libc::PR_SET_SECCOMP,
                        libc::SECCOMP_MODE_FILTER,
                        &prog as *const libc::sock_fprog,
                    ) != 0
                {
                    libc::_exit(3);
                }
                let (n, errors) = calls();
                let words = [
                    OUTPUT.load(Ordering::Relaxed),
                    FILES.load(Ordering::Relaxed),
                    SLEEP.load(Ordering::Relaxed),
                    LOCK.load(Ordering::Relaxed),
                    SPAWN.load(Ordering::Relaxed),
                    errors,
                    n,
                ];
                libc::write(wr, words.as_ptr().cast(), std::mem::size_of_val(&words));
                libc::_exit(0);
            }
        }
        // SAFETY: closing our copy of the write end; reading into a buffer of its size;
        // waiting for and killing our own child.
        unsafe {
            libc::close(wr);
            let mut pfd = libc::pollfd {
                fd: rd,
                events: libc::POLLIN,
                revents: 0,
            };
            let ready = libc::poll(&mut pfd, 1, (deadline_s * 1000) as i32);
            let mut words = [0u64; 7];
            let got = if ready == 1 {
                libc::read(rd, words.as_mut_ptr().cast(), std::mem::size_of_val(&words))
            } else {
                -1
            };
            libc::close(rd);
            if ready != 1 {
                libc::kill(pid, libc::SIGKILL);
            }
            let mut status = 0;
            libc::waitpid(pid, &mut status, 0);
            if ready != 1 {
                return Err(format!(
                    "the tick-path calls did not return within {deadline_s} s"
                ));
            }
            if libc::WIFSIGNALED(status) && libc::WTERMSIG(status) == libc::SIGSYS {
                // A trapped call made with every signal blocked cannot be handled: the kernel
                // kills the process with SIGSYS. glibc blocks all signals around `clone` in
                // `pthread_create`, `fork` and `posix_spawn`, so this is a spawn.
                return Ok(Counts {
                    spawn: 1,
                    killed: true,
                    ..Counts::default()
                });
            }
            if got != std::mem::size_of_val(&words) as isize {
                return Err(
                    if libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 3 {
                        "the seccomp filter could not be installed".to_string()
                    } else if libc::WIFSIGNALED(status) {
                        format!(
                            "the probe process was killed by {}",
                            crate::signals::name(libc::WTERMSIG(status))
                        )
                    } else {
                        "the probe process ended without reporting".to_string()
                    },
                );
            }
            Ok(Counts {
                output: words[0],
                files: words[1],
                sleep: words[2],
                lock: words[3],
                spawn: words[4],
                errors: words[5],
                calls: words[6],
                killed: false,
            })
        }
    }
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
pub use imp::probe;

/// Whether this platform has the probe.
pub const AVAILABLE: bool = cfg!(all(target_os = "linux", target_arch = "x86_64"));

/// Not available on this platform.
#[cfg(not(all(target_os = "linux", target_arch = "x86_64")))]
pub fn probe(_: &mut dyn FnMut() -> (u64, u64), _: u64) -> Result<Counts, String> {
    Err("the system-call probe needs Linux on x86_64".to_string())
}
