//! The plugin host process:
//! `seahelm __plugin-host FILE KIND ID PARAMS SHM_FD LOG_FD STATUS_FD SCRATCH LAYERS`.
//!
//! Verifies FILE with the executive's own checks (every check of [`LoadedModule::load`] runs
//! here), enters the sandbox ([`super::sandbox`]), loads the verified bytes, constructs plugin
//! ID of KIND with PARAMS (JSON text the executive has validated), then serves calls posted in
//! the shared page until the executive kills it. SCRATCH is the one folder the host may
//! write to; STATUS_FD is the pipe that carries what the sandbox enforced, written and
//! closed before the plugin is mapped ([`super::witness`]); LAYERS is
//! [`super::sandbox::Layers::as_arg`]. A load or construction error is written into the page and the process exits 0.

use super::logpipe;
use super::shm::{self, state, Mapping, Op, Shared, OUTCOME_ERROR, OUTCOME_OK};
use crate::library::{Isolation, Layout, LoadedModule};
use abi_stable::std_types::RResult;
use seahelm_plugin_api::{
    AllocatorBox, AvoidanceBox, EffectorBox, ErrorKind, GuidanceBox, HostServices, LogLevel,
    PluginError, RegulatorBox,
};
use std::ffi::OsString;
use std::sync::atomic::{AtomicI32, Ordering};
use std::time::Duration;

/// Polls of the request word before the host sleeps: short, because a spinning host takes
/// a core from the executive and from other hosts.
const SPINS: u32 = 2_000;

static LOG_FD: AtomicI32 = AtomicI32::new(-1);

/// The host's [`HostServices::log`]: one record into the log pipe, never blocking.
extern "C" fn log_to_pipe(
    level: LogLevel,
    plugin_id: abi_stable::std_types::RStr<'_>,
    message: abi_stable::std_types::RStr<'_>,
) {
    let fd = LOG_FD.load(Ordering::Relaxed);
    if fd < 0 {
        return;
    }
    let mut buf = [0u8; logpipe::RECORD_MAX];
    let n = logpipe::encode(level, plugin_id.as_str(), message.as_str(), &mut buf);
    // SAFETY: a valid buffer of n bytes; a failed or short write drops the line.
    unsafe { libc::write(fd, buf.as_ptr().cast(), n) };
}

/// Logs on behalf of the host itself.
pub(crate) fn host_log(level: LogLevel, message: &str) {
    log_to_pipe(
        level,
        abi_stable::std_types::RStr::from_str("seahelm.plugin-host"),
        abi_stable::std_types::RStr::from_str(message),
    );
}

enum Instance {
    Guidance(GuidanceBox),
    Regulator(RegulatorBox),
    Avoidance(AvoidanceBox),
    Allocator(AllocatorBox),
    Effector(EffectorBox),
}

fn fail(map: &Mapping, error: &PluginError) -> ! {
    // SAFETY: the executive reads the page only after FAILED is published.
    unsafe { write_error(map.shared(), error) };
    let w = map.words();
    shm::publish(&w.state.0, &w.executive_sleeping.0, state::FAILED);
    std::process::exit(0)
}

/// # Safety
/// It must be the host's turn on the page.
unsafe fn write_error(sh: *mut Shared, error: &PluginError) {
    let msg = error.message.as_str();
    let mut len = msg.len().min(shm::ERROR_CAPACITY);
    while !msg.is_char_boundary(len) {
        len -= 1;
    }
    // SAFETY: per the contract; len ≤ capacity.
    unsafe {
        (*sh).outcome = OUTCOME_ERROR;
        (*sh).error_kind = error.kind as u32;
        (*sh).error_len = len as u32;
        (&mut (*sh).error)[..len].copy_from_slice(&msg.as_bytes()[..len]);
    }
}

/// Entry point of the hidden subcommand; `args` are the words after it. Never returns.
pub fn main(args: &[OsString]) -> ! {
    let usage = || -> ! {
        eprintln!(
            "{} is started by the executive only: FILE SHA256 CODE_FD KIND ID PARAMS SHM_FD LOG_FD STATUS_FD SCRATCH LAYERS",
            super::SUBCOMMAND
        );
        std::process::exit(2)
    };
    if args.len() != 11 {
        usage();
    }
    let text = |i: usize| args[i].to_str().unwrap_or_else(|| usage());
    let fd = |i: usize| text(i).parse::<i32>().unwrap_or_else(|_| usage());
    let file = std::path::PathBuf::from(&args[0]);
    let (sha256, code_fd) = (text(1), fd(2));
    let (kind, id, params) = (text(3), text(4), text(5));
    let (shm_fd, log_fd, status_fd) = (fd(6), fd(7), fd(8));
    let scratch = std::path::PathBuf::from(&args[9]);
    let layers = super::sandbox::Layers::from_arg(text(10)).unwrap_or_else(|| usage());

    // SAFETY: fcntl on an inherited descriptor; a failure leaves it blocking, which only
    // matters if the pipe fills.
    unsafe {
        let fl = libc::fcntl(log_fd, libc::F_GETFL);
        if fl >= 0 {
            libc::fcntl(log_fd, libc::F_SETFL, fl | libc::O_NONBLOCK);
        }
    }
    LOG_FD.store(log_fd, Ordering::Relaxed);
    let map = Mapping::map(shm_fd).unwrap_or_else(|e| {
        eprintln!("plugin host: cannot map the shared page: {e}");
        std::process::exit(2)
    });
    // SAFETY: the descriptor is no longer needed once mapped.
    unsafe { libc::close(shm_fd) };

    let host = HostServices { log: log_to_pipe };
    let load_error = |e: crate::PluginLoadError| -> ! {
        fail(&map, &PluginError::new(ErrorKind::Internal, e.to_string()))
    };
    // The executive's verified copy, inherited: the bytes it checked and hashed (and
    // compared with any pin) are the bytes mapped here, and the sandbox needs no access to
    // the file itself.
    let verified = crate::library::Verified::inherited(&file, sha256, code_fd)
        .unwrap_or_else(|m| fail(&map, &PluginError::new(ErrorKind::Internal, m)));
    // Before the dynamic loader maps the file: its initialisers are its first code.
    let sandbox = super::sandbox::enter(&scratch, layers);
    // The report leaves through a channel the plugin never sees: written and closed before
    // its first instruction runs.
    let word = sandbox.to_word().to_le_bytes();
    // SAFETY: a valid 4-byte buffer; the descriptor is ours and closed right after.
    let sent = unsafe { libc::write(status_fd, word.as_ptr().cast(), word.len()) };
    // SAFETY: as above.
    unsafe { libc::close(status_fd) };
    if sent != word.len() as isize {
        fail(
            &map,
            &PluginError::new(
                ErrorKind::Internal,
                format!(
                    "plugin host: cannot report its sandbox: {}",
                    std::io::Error::last_os_error()
                ),
            ),
        );
    }
    let module = LoadedModule::load_verified(verified, Layout::ByVersion, Isolation::Process)
        .unwrap_or_else(|e| load_error(e));
    let built = match kind {
        "guidance" => module
            .new_guidance(id, params, host)
            .map(Instance::Guidance),
        "regulator" => module
            .new_regulator(id, params, host)
            .map(Instance::Regulator),
        "avoidance" => module
            .new_avoidance(id, params, host)
            .map(Instance::Avoidance),
        "allocation" => module
            .new_allocator(id, params, host)
            .map(Instance::Allocator),
        "effector" => module
            .new_effector(id, params, host)
            .map(Instance::Effector),
        _ => usage(),
    };
    let mut instance = built.unwrap_or_else(|e| fail(&map, &e));

    let w = map.words();
    shm::publish(&w.state.0, &w.executive_sleeping.0, state::READY);
    let mut seen = 0u32;
    loop {
        let Some(n) = shm::await_change(
            &w.request.0,
            &w.host_sleeping.0,
            seen,
            SPINS,
            Duration::from_secs(1),
        ) else {
            continue;
        };
        seen = n;
        // SAFETY: the executive published request n after writing its inputs, and waits
        // for our response before touching the page again.
        let cpu0 = thread_cpu_ns();
        unsafe { serve(&mut instance, map.shared()) };
        // SAFETY: still the host's turn on the page.
        unsafe { (*map.shared()).cpu_ns = thread_cpu_ns().saturating_sub(cpu0) };
        shm::publish(&w.response.0, &w.executive_sleeping.0, n);
    }
}

/// This thread's CPU time, ns.
fn thread_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid timespec to write; the clock id is a constant.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (ts.tv_sec as u64)
        .saturating_mul(1_000_000_000)
        .saturating_add(ts.tv_nsec as u64)
}

/// Runs the posted call and writes its outcome.
///
/// # Safety
/// It must be the host's turn on the page.
unsafe fn serve(instance: &mut Instance, sh: *mut Shared) {
    // SAFETY: per the contract; each arm reads the union field its op was posted with.
    unsafe {
        let op = Op::from_u32((*sh).op);
        let s = &mut *sh;
        let r: RResult<(), PluginError> = match (instance, op) {
            (Instance::Guidance(b), Some(Op::GuidanceStep)) => {
                b.step(&s.input.guidance, &mut s.output.plane)
            }
            (Instance::Guidance(b), Some(Op::GuidanceReset)) => b.reset(),
            (Instance::Regulator(b), Some(Op::RegulatorStep)) => {
                b.step(&s.input.regulator, &mut s.output.vec3)
            }
            (Instance::Regulator(b), Some(Op::RegulatorReset)) => b.reset(),
            (Instance::Avoidance(b), Some(Op::AvoidanceReact)) => {
                b.react(&s.input.avoidance, &mut s.output.avoidance)
            }
            (Instance::Avoidance(b), Some(Op::AvoidancePropose)) => {
                match b.propose(&s.input.avoidance, &mut s.output.path) {
                    RResult::ROk(has) => {
                        s.flag = u32::from(has);
                        RResult::ROk(())
                    }
                    RResult::RErr(e) => RResult::RErr(e),
                }
            }
            (Instance::Avoidance(b), Some(Op::AvoidanceReset)) => b.reset(),
            (Instance::Allocator(b), Some(Op::AllocatorSolve)) => {
                b.solve(&s.input.allocation, &mut s.output.allocation)
            }
            (Instance::Allocator(b), Some(Op::AllocatorReset)) => b.reset(),
            (Instance::Effector(b), Some(Op::EffectorForce)) => {
                let a = s.input.effector;
                b.force(a.value, &a.flow).map(|f| s.output.scalar = f)
            }
            (Instance::Effector(b), Some(Op::EffectorCommand)) => {
                let a = s.input.effector;
                b.command(a.value, &a.flow).map(|u| s.output.scalar = u)
            }
            (Instance::Effector(b), Some(Op::EffectorInputBounds)) => {
                b.input_bounds().map(|v| s.output.bounds = v)
            }
            _ => RResult::RErr(PluginError::new(
                ErrorKind::Internal,
                format!("plugin host: call {} does not fit this plugin's kind", s.op),
            )),
        };
        match r {
            RResult::ROk(()) => s.outcome = OUTCOME_OK,
            RResult::RErr(e) => write_error(sh, &e),
        }
    }
}
