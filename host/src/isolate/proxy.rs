//! The executive's side of an isolated plugin: the host process, and a proxy that implements
//! the plugin API's `*Ffi` traits by posting each call into the shared page.
//!
//! A call spins for [`SPINS`] polls, then sleeps on the futex in slices of [`SLICE`],
//! checking between slices whether the host process is still there (`waitpid(WNOHANG)`), until
//! the deadline. A dead host (any signal, or an exit) or a missed deadline makes this call and
//! every later one fail; the reason is kept in the shared [`HostStatus`], which the checked
//! wrapper turns into a typed fault. A host that missed its deadline is killed at once; none
//! is restarted.

use super::logpipe;
use super::sandbox::{Layers, SandboxStatus};
use super::shm::{self, state, Mapping, Op, Shared, OUTCOME_ERROR};
use super::status::HostStatus;
use super::witness;
use abi_stable::std_types::RResult::{self, RErr, ROk};
use seahelm_plugin_api::traits::{
    AllocatorFfi, AvoidanceFfi, EffectorFfi, GuidanceFfi, RegulatorFfi,
};
use seahelm_plugin_api::{
    AllocationProblem, AllocationResult, AvoidanceInput, AvoidanceOutput, ErrorKind, FlowState,
    GuidanceInput, Path, PlaneOutput, PluginError, PluginKind, RegulatorInput, Vec3,
};
use std::os::fd::{AsRawFd, OwnedFd};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Polls of the response word before sleeping. About 10–30 µs on a 2–3 GHz core: longer than
/// a typical standard plugin call, so most calls never sleep.
pub const SPINS: u32 = 20_000;
/// Longest sleep between two checks that the host still lives.
pub const SLICE: Duration = Duration::from_millis(1);
/// How long loading and constructing the plugin in the host may take.
pub const START_TIMEOUT: Duration = Duration::from_secs(20);

/// The hidden subcommand of `seahelm` that serves one plugin.
pub const SUBCOMMAND: &str = "__plugin-host";

/// One plugin host process and its shared page.
pub struct Isolated {
    id: Arc<str>,
    map: Mapping,
    child: Child,
    seq: u32,
    deadline: Duration,
    status: Arc<HostStatus>,
    sandbox: SandboxStatus,
    _scratch: tempfile::TempDir,
}

/// What [`spawn`] needs.
pub struct Spawn<'a> {
    /// The executable that serves (`seahelm`).
    pub program: &'a std::path::Path,
    /// The verified bytes of the plugin file: the host maps exactly these.
    pub code: crate::library::Code<'a>,
    pub kind: PluginKind,
    pub id: &'a str,
    /// Parameters as JSON text, already validated.
    pub params: &'a str,
    pub deadline: Duration,
    /// The sandbox's layers: [`Layers::All`] for every flight.
    pub layers: Layers,
}

fn internal(message: String) -> PluginError {
    PluginError::new(ErrorKind::Internal, message)
}

pub(crate) fn clear_cloexec(fd: i32) -> std::io::Result<()> {
    // SAFETY: fcntl on a descriptor we own; async-signal-safe (called between fork and exec).
    let flags = unsafe { libc::fcntl(fd, libc::F_GETFD) };
    if flags < 0 || unsafe { libc::fcntl(fd, libc::F_SETFD, flags & !libc::FD_CLOEXEC) } < 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

fn pipe() -> std::io::Result<(OwnedFd, OwnedFd)> {
    use std::os::fd::FromRawFd;
    let mut fds = [0i32; 2];
    // SAFETY: fds is a valid two-int buffer.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    // SAFETY: both are fresh descriptors we own.
    Ok(unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) })
}

/// Starts a host process for plugin `s.id` of `s.code` and waits until it has loaded the
/// executive's verified copy of the file (inherited as a sealed memfd, so that no file on
/// disk is read again between the executive's checks and the load), entered its sandbox and
/// constructed the plugin. A load or construction error comes back as the plugin's own
/// error.
pub fn spawn(s: &Spawn<'_>) -> Result<Isolated, PluginError> {
    let io = |what: &str, e: std::io::Error| internal(format!("plugin host: {what}: {e}"));
    let (memfd, map) = Mapping::create().map_err(|e| io("shared memory", e))?;
    let (log_r, log_w) = pipe().map_err(|e| io("log pipe", e))?;
    let (status_r, status_w) = pipe().map_err(|e| io("status pipe", e))?;
    // SAFETY: fcntl on a descriptor we own: reading the report must never block.
    unsafe {
        let fl = libc::fcntl(status_r.as_raw_fd(), libc::F_GETFL);
        libc::fcntl(status_r.as_raw_fd(), libc::F_SETFL, fl | libc::O_NONBLOCK);
    }
    let scratch = tempfile::Builder::new()
        .prefix("seahelm-plugin-")
        .tempdir()
        .map_err(|e| io("scratch folder", e))?;
    let (shm_fd, log_fd, status_fd) = (memfd.as_raw_fd(), log_w.as_raw_fd(), status_w.as_raw_fd());
    // SAFETY: getpid has no preconditions.
    let parent = unsafe { libc::getpid() };
    let code_fd = s.code.fd;
    let mut cmd = Command::new(s.program);
    cmd.arg(SUBCOMMAND)
        .arg(s.code.file)
        .arg(s.code.sha256)
        .arg(code_fd.to_string())
        .arg(s.kind.as_str())
        .arg(s.id)
        .arg(s.params)
        .arg(shm_fd.to_string())
        .arg(log_fd.to_string())
        .arg(status_fd.to_string())
        .arg(scratch.path())
        .arg(s.layers.as_arg())
        .current_dir(scratch.path())
        .env_remove("RUST_LOG")
        // A plugin's panic prints through its own std; a symbolised backtrace would take
        // longer than the call's deadline.
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .stdin(Stdio::null())
        // A plugin's stdout must never mix into the executive's own (`--json` output).
        .stdout(Stdio::null())
        .stderr(Stdio::inherit());
    // SAFETY: the closure only makes async-signal-safe calls (prctl, getppid, fcntl, _exit).
    unsafe {
        cmd.pre_exec(move || {
            // The host dies with the executive (with the thread that spawned it, strictly:
            // slots are built on the executive's main thread).
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            if libc::getppid() != parent {
                libc::_exit(1);
            }
            clear_cloexec(code_fd)?;
            clear_cloexec(shm_fd)?;
            clear_cloexec(log_fd)?;
            clear_cloexec(status_fd)
        });
    }
    let child = cmd
        .spawn()
        .map_err(|e| io(&format!("cannot start {}", s.program.display()), e))?;
    drop(log_w);
    // Once this end is closed, only the host holds a write end of the status pipe, and it
    // closes it before the plugin is mapped.
    drop(status_w);
    drop(memfd);
    let mut host = Isolated {
        id: Arc::from(s.id),
        map,
        child,
        seq: 0,
        deadline: s.deadline,
        status: Arc::new(HostStatus::new()),
        sandbox: SandboxStatus::NONE,
        _scratch: scratch,
    };
    let ready = host.await_ready();
    // Lines logged while loading and constructing are in the pipe before READY or FAILED is
    // published: emit them now, so that they are never lost to an early exit.
    logpipe::drain(&log_r);
    logpipe::forward(log_r, s.id);
    ready?;
    let report = witness::read_pipe(&status_r);
    if report.tampered {
        tracing::warn!(
            plugin = s.id,
            "something besides the plugin host wrote into its sandbox status pipe"
        );
    }
    host.sandbox = witness::establish(report, witness::KernelView::of(host.child.id()));
    if host.sandbox.is_complete() {
        tracing::debug!(plugin = s.id, sandbox = %host.sandbox, "plugin host sandboxed");
    } else {
        tracing::warn!(
            plugin = s.id,
            sandbox = %host.sandbox,
            "the plugin host's sandbox is incomplete on this system"
        );
    }
    Ok(host)
}

impl Isolated {
    /// What the host's sandbox enforces: what the host reported through its status pipe
    /// before the plugin was mapped, confirmed by the kernel's `/proc/PID/status` of the
    /// host ([`witness`]). Nothing the plugin writes can raise it.
    pub fn sandbox(&self) -> SandboxStatus {
        self.sandbox
    }

    /// The host process's id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// The status the checked wrapper reads.
    pub fn status(&self) -> Arc<HostStatus> {
        Arc::clone(&self.status)
    }

    fn await_ready(&mut self) -> Result<(), PluginError> {
        let start = Instant::now();
        loop {
            let w = self.map.words();
            let st = shm::await_change(
                &w.state.0,
                &w.executive_sleeping.0,
                state::STARTING,
                0,
                Duration::from_millis(5),
            );
            match st {
                Some(state::READY) => return Ok(()),
                Some(_) => {
                    // SAFETY: the host wrote the error before publishing FAILED.
                    let e = unsafe { read_error(self.map.shared()) };
                    return Err(e);
                }
                None => {}
            }
            if let Ok(Some(exit)) = self.child.try_wait() {
                return Err(internal(format!(
                    "the plugin host process {} while loading `{}`",
                    describe_exit(exit),
                    self.id
                )));
            }
            if start.elapsed() > START_TIMEOUT {
                return Err(internal(format!(
                    "the plugin host did not finish loading `{}` within {} s",
                    self.id,
                    START_TIMEOUT.as_secs()
                )));
            }
        }
    }

    /// Records why the host is gone (reaping it) and returns the error for this call.
    fn lost(&mut self) -> PluginError {
        match self.child.try_wait() {
            Ok(Some(exit)) => self.record(exit),
            _ => {
                let ms = u32::try_from(self.deadline.as_millis()).unwrap_or(u32::MAX);
                self.status.deadline_missed(ms);
                let _ = self.child.kill();
                let _ = self.child.wait();
            }
        }
        internal(format!("the plugin host process of `{}` is gone", self.id))
    }

    fn record(&self, exit: ExitStatus) {
        match (exit.signal(), exit.code()) {
            (Some(sig), _) => self.status.crashed(sig),
            (None, Some(code)) => self.status.exited(code),
            (None, None) => self.status.exited(-1),
        }
    }

    /// Posts the call whose inputs are already in the page and waits for its answer.
    #[inline]
    fn call(&mut self, op: Op) -> Result<(), PluginError> {
        if self.status.cause().is_some() {
            return Err(internal(format!(
                "the plugin host process of `{}` is gone",
                self.id
            )));
        }
        let seq = self.seq.wrapping_add(1);
        self.seq = seq;
        let sh = self.map.shared();
        // SAFETY: between calls the page is the executive's to write.
        unsafe { (*sh).op = op as u32 };
        let w = self.map.words();
        shm::publish(&w.request.0, &w.host_sleeping.0, seq);
        let old = seq.wrapping_sub(1);
        let start = Instant::now();
        let mut spins = SPINS;
        loop {
            let w = self.map.words();
            if shm::await_change(&w.response.0, &w.executive_sleeping.0, old, spins, SLICE)
                .is_some()
            {
                break;
            }
            spins = 0;
            let gone = matches!(self.child.try_wait(), Ok(Some(_)));
            if gone || start.elapsed() >= self.deadline {
                return Err(self.lost());
            }
        }
        // SAFETY: the host published the response after writing it.
        let cpu = Duration::from_nanos(unsafe { (*sh).cpu_ns });
        if self.status.timed(start.elapsed(), cpu) {
            // An overrun under an enforcing watch: a fault like a missed deadline.
            let _ = self.child.kill();
            let _ = self.child.wait();
            return Err(internal(format!(
                "the plugin host process of `{}` overran its time limit",
                self.id
            )));
        }
        debug_assert_eq!(self.map.words().response.0.load(Ordering::Acquire), seq);
        // SAFETY: the host published the response after writing it.
        if unsafe { (*sh).outcome } == OUTCOME_ERROR {
            return Err(unsafe { read_error(sh) });
        }
        Ok(())
    }
}

/// The error a host wrote into the page.
///
/// # Safety
/// The page must hold a published error (the host's turn is over).
unsafe fn read_error(sh: *const Shared) -> PluginError {
    // SAFETY: per the contract; the length is clamped to the buffer.
    let (kind, bytes) = unsafe {
        let len = ((*sh).error_len as usize).min(shm::ERROR_CAPACITY);
        ((*sh).error_kind, &(&(*sh).error)[..len])
    };
    let kind = match kind {
        0 => ErrorKind::InvalidParameter,
        1 => ErrorKind::InvalidInput,
        2 => ErrorKind::Panic,
        3 => ErrorKind::UnknownPlugin,
        _ => ErrorKind::Internal,
    };
    PluginError::new(kind, String::from_utf8_lossy(bytes).into_owned())
}

fn describe_exit(exit: ExitStatus) -> String {
    match (exit.signal(), exit.code()) {
        (Some(sig), _) => format!(
            "was killed by {} (signal {sig})",
            super::status::signal_name(sig)
        ),
        (None, Some(code)) => format!("exited with status {code}"),
        (None, None) => "ended".to_string(),
    }
}

impl Drop for Isolated {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}

impl std::fmt::Debug for Isolated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Isolated")
            .field("id", &self.id)
            .field("pid", &self.child.id())
            .finish_non_exhaustive()
    }
}

fn to_rresult<T>(r: Result<T, PluginError>) -> RResult<T, PluginError> {
    match r {
        Ok(v) => ROk(v),
        Err(e) => RErr(e),
    }
}

// The page's inputs and in/out buffers are written before `call` and read after it; the
// `unsafe` blocks below are the executive's turn on the page (see shm's protocol).

impl GuidanceFfi for Isolated {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> RResult<(), PluginError> {
        let sh = self.map.shared();
        // SAFETY: the executive's turn.
        unsafe {
            (*sh).input.guidance = *input;
            (*sh).output.plane = *out;
        }
        let r = self.call(Op::GuidanceStep);
        to_rresult(r.map(|()| *out = unsafe { (*sh).output.plane }))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        to_rresult(self.call(Op::GuidanceReset))
    }
}

impl RegulatorFfi for Isolated {
    fn step(&mut self, input: &RegulatorInput, out: &mut Vec3) -> RResult<(), PluginError> {
        let sh = self.map.shared();
        // SAFETY: the executive's turn.
        unsafe {
            (*sh).input.regulator = *input;
            (*sh).output.vec3 = *out;
        }
        let r = self.call(Op::RegulatorStep);
        to_rresult(r.map(|()| *out = unsafe { (*sh).output.vec3 }))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        to_rresult(self.call(Op::RegulatorReset))
    }
}

impl AvoidanceFfi for Isolated {
    fn react(
        &mut self,
        input: &AvoidanceInput,
        out: &mut AvoidanceOutput,
    ) -> RResult<(), PluginError> {
        let sh = self.map.shared();
        // SAFETY: the executive's turn.
        unsafe {
            (*sh).input.avoidance = *input;
            (*sh).output.avoidance = *out;
        }
        let r = self.call(Op::AvoidanceReact);
        to_rresult(r.map(|()| *out = unsafe { (*sh).output.avoidance }))
    }
    fn propose(&mut self, input: &AvoidanceInput, out: &mut Path) -> RResult<bool, PluginError> {
        let sh = self.map.shared();
        // SAFETY: the executive's turn.
        unsafe {
            (*sh).input.avoidance = *input;
            (*sh).output.path = *out;
        }
        let r = self.call(Op::AvoidancePropose);
        to_rresult(r.map(|()| unsafe {
            *out = (*sh).output.path;
            (*sh).flag != 0
        }))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        to_rresult(self.call(Op::AvoidanceReset))
    }
}

impl AllocatorFfi for Isolated {
    fn solve(
        &mut self,
        problem: &AllocationProblem,
        out: &mut AllocationResult,
    ) -> RResult<(), PluginError> {
        let sh = self.map.shared();
        // SAFETY: the executive's turn.
        unsafe {
            (*sh).input.allocation = *problem;
            (*sh).output.allocation = *out;
        }
        let r = self.call(Op::AllocatorSolve);
        to_rresult(r.map(|()| *out = unsafe { (*sh).output.allocation }))
    }
    fn reset(&mut self) -> RResult<(), PluginError> {
        to_rresult(self.call(Op::AllocatorReset))
    }
}

impl Isolated {
    fn effector(&mut self, op: Op, value: f64, flow: &FlowState) -> Result<f64, PluginError> {
        let sh = self.map.shared();
        // SAFETY: the executive's turn.
        unsafe {
            (*sh).input.effector = shm::EffectorArgs { value, flow: *flow };
        }
        self.call(op)?;
        // SAFETY: the host's answer is published.
        Ok(unsafe { (*sh).output.scalar })
    }
}

impl EffectorFfi for Isolated {
    fn force(&mut self, command: f64, flow: &FlowState) -> RResult<f64, PluginError> {
        to_rresult(self.effector(Op::EffectorForce, command, flow))
    }
    fn command(&mut self, force: f64, flow: &FlowState) -> RResult<f64, PluginError> {
        to_rresult(self.effector(Op::EffectorCommand, force, flow))
    }
    fn input_bounds(&mut self) -> RResult<[f64; 2], PluginError> {
        let sh = self.map.shared();
        let r = self.call(Op::EffectorInputBounds);
        // SAFETY: the host's answer is published.
        to_rresult(r.map(|()| unsafe { (*sh).output.bounds }))
    }
}
