//! Out-of-process plugins (docs/PLUGIN_API.md, "Isolation"): a crash, an `abort()`, a hang
//! or a sandbox escape of an isolated plugin is a fault of its slot, the fallback takes
//! over, and the executive carries on. Real `.so` fixtures, real host processes.

mod common;

use seahelm::chain::Slot;
use seahelm::events::{Event, EventLog, SlotId};
use seahelm::host::{FaultCause, Isolation, Registry, SearchPath};
use seahelm_plugin_api::{
    Constraints, Goal, GuidanceInput, NavState, PlaneOutput, RegulatorInput, Setpoint, Setpoints,
};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn registry(fixtures: &[&str]) -> (tempfile::TempDir, Registry) {
    let files: Vec<PathBuf> = fixtures.iter().map(|f| common::fixture(f)).collect();
    let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let dir = common::folder_with(&refs);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();
    (dir, reg)
}

fn regulator_input(surge_demand: f64, surge: f64) -> RegulatorInput {
    let mut setpoints = Setpoints::INACTIVE;
    setpoints.linear[0] = Setpoint::active(surge_demand);
    let mut nav = NavState::AT_ORIGIN;
    nav.velocity_body_mps[0] = surge;
    RegulatorInput {
        nav,
        setpoints,
        dt_s: 0.1,
    }
}

const GUIDANCE_INPUT: GuidanceInput = GuidanceInput {
    nav: NavState::AT_ORIGIN,
    goal: Goal::IDLE,
    constraints: Constraints::DEFAULT,
    dt_s: 0.1,
};

#[test]
fn a_third_party_file_is_isolated_by_default() {
    let (_dir, reg) = registry(&["pd-plugin"]);
    assert_eq!(
        reg.default_placement("fixture.regulator.pd"),
        Isolation::Process
    );
    let exe = common::seahelm_bin();
    let std = Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).unwrap();
    assert_eq!(
        std.default_placement("seahelm.regulator.velocity_pid"),
        Isolation::InProcess
    );
}

/// The same PD regulator in-process and isolated gives bit-identical outputs, step after
/// step (its derivative term carries state across calls): k_p = 50, e = 0.5 m/s on the
/// first step gives τ_x = 25 N.
#[test]
fn an_isolated_call_returns_what_the_in_process_call_returns() {
    let (_dir, reg) = registry(&["pd-plugin"]);
    let id = "fixture.regulator.pd";
    let mut local = reg
        .new_regulator_placed(id, &json!({}), Isolation::InProcess)
        .unwrap();
    let mut iso = reg
        .new_regulator_placed(id, &json!({}), Isolation::Process)
        .unwrap();
    assert_eq!(iso.placement(), Isolation::Process);
    for k in 0..200 {
        let input = regulator_input(1.5, 1.0 + 0.003 * k as f64);
        let (mut a, mut b) = ([0.0; 3], [9.0; 3]);
        local.step(&input, &mut a).unwrap();
        iso.step(&input, &mut b).unwrap();
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "step {k}");
        if k == 0 {
            assert_eq!(a, [25.0, 0.0, 0.0]);
        }
    }
    local.reset().unwrap();
    iso.reset().unwrap();
}

/// A regulator that calls abort() at its 50th step: the 50th call faults with SIGABRT, the
/// slot's fallback answers that same call, and the executive is still here.
#[test]
fn an_abort_in_an_isolated_plugin_is_a_fault_and_the_fallback_answers_the_same_call() {
    let (_dir, reg) = registry(&["broken-abort", "pd-plugin"]);
    let primary = reg
        .new_regulator_placed("fixture.regulator.abort", &json!({}), Isolation::Process)
        .unwrap();
    let fallback = reg
        .new_regulator_placed("fixture.regulator.pd", &json!({}), Isolation::InProcess)
        .unwrap();
    let id = SlotId::VelocityRegulator;
    let mut slot = Slot::new(id, "regulator.velocity", "fixture.regulator.abort", primary)
        .with_fallback("fixture.regulator.pd", fallback);
    let mut events = EventLog::with_capacity(8);
    for k in 1..=60 {
        let input = regulator_input(1.5, 1.0);
        let mut tau = [0.0; 3];
        let got = slot.call(k as f64 * 0.1, &mut events, |r| r.step(&input, &mut tau));
        assert!(got.is_some(), "step {k} has an answer");
        // abort's P gain is 100, the PD's first step is k_p e = 50 · 0.5.
        let expected = if k < 50 {
            50.0
        } else if k == 50 {
            25.0
        } else {
            tau[0]
        };
        assert_eq!(tau[0], expected, "step {k}");
    }
    let f = slot.last_fault().expect("the abort is a fault");
    assert_eq!(f.cause, FaultCause::Crashed { signal: 6 });
    assert_eq!(f.call, "step");
    let ev: Vec<_> = events.drain().collect();
    assert_eq!(ev, [Event::PluginFault { slot: id }.at(5.0)], "{ev:?}");
    assert_eq!(
        ev[0].event.detail(&slot),
        "regulator.velocity: `fixture.regulator.abort` faulted (plugin host process killed \
         by SIGABRT (signal 6) in step); fallback `fixture.regulator.pd` takes over"
    );
}

/// A regulator whose step never returns misses its deadline; the host is killed and the
/// fault names the deadline.
#[test]
fn a_hanging_isolated_plugin_misses_its_deadline_and_faults() {
    let (_dir, reg) = registry(&["broken-hanging"]);
    let mut r = reg
        .new_regulator_placed("fixture.regulator.hanging", &json!({}), Isolation::Process)
        .unwrap();
    let mut tau = [0.0; 3];
    let f = r.step(&regulator_input(1.0, 0.0), &mut tau).unwrap_err();
    assert_eq!(f.cause, FaultCause::DeadlineMissed { deadline_ms: 200 });
    assert_eq!(
        f.to_string(),
        "plugin `fixture.regulator.hanging` faulted: no answer from step within its 200 ms \
         deadline; plugin host process killed"
    );
    // Not restarted: later calls fault at once with the same cause.
    let again = r.reset().unwrap_err();
    assert_eq!(again.cause, FaultCause::DeadlineMissed { deadline_ms: 200 });
}

/// A panic in an isolated plugin is caught in its host and comes back as the same panic
/// fault as in-process.
#[test]
fn a_panic_in_an_isolated_plugin_is_the_same_panic_fault() {
    let (_dir, reg) = registry(&["panicking-plugin"]);
    let mut r = reg
        .new_regulator_placed(
            "fixture.regulator.panicking",
            &json!({}),
            Isolation::Process,
        )
        .unwrap();
    let mut tau = [0.0; 3];
    let f = r.step(&regulator_input(1.0, 0.0), &mut tau).unwrap_err();
    assert!(f.is_panic(), "{f}");
}

/// Construction errors of an isolated plugin are the same located errors as in-process.
#[test]
fn an_isolated_segfault_in_step_is_a_crash_with_its_signal() {
    let (_dir, reg) = registry(&["broken-segfault"]);
    let mut g = reg
        .new_guidance_placed(
            "fixture.guidance.segfault",
            &Value::Null,
            Isolation::Process,
        )
        .unwrap();
    let mut out = PlaneOutput::INACTIVE;
    let f = g.step(&GUIDANCE_INPUT, &mut out).unwrap_err();
    assert_eq!(f.cause, FaultCause::Crashed { signal: 11 });
    assert!(f.to_string().contains("SIGSEGV (signal 11)"), "{f}");
}

/// Flies missions/faults/plugin-fault.yaml with its horizontal guidance replaced by a
/// plugin that segfaults at its 100th step, isolated, track following as its fallback.
#[test]
fn a_plugin_that_segfaults_at_its_100th_step_flies_plugin_fault_to_completed_on_its_fallback() {
    let so = common::fixture("broken-segfault-late");
    let plugins = common::folder_with(&[&so]);
    let dir = tempfile::tempdir().unwrap();
    let vehicle_text =
        std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml")).unwrap();
    let block = "  horizontal:\n    plugin: seahelm.guidance.track_following\n";
    let start = vehicle_text
        .find(block)
        .expect("autosub5's horizontal guidance slot");
    let end = start
        + vehicle_text[start..]
            .find("regulators:")
            .expect("the regulators follow guidance");
    let vehicle = format!(
        "{}  horizontal:\n    plugin: fixture.guidance.segfault_late\n    \
         fallback: seahelm.guidance.track_following\n{}",
        &vehicle_text[..start],
        &vehicle_text[end..]
    );
    let vehicle_path = dir.path().join("autosub5-segfault.yaml");
    std::fs::write(&vehicle_path, vehicle).unwrap();
    let mission_text =
        std::fs::read_to_string(common::root().join("missions/faults/plugin-fault.yaml")).unwrap();
    let mission = common::with_vehicle(&mission_text, &vehicle_path)
        .replace(
            "horizontal: track_following",
            "horizontal: fixture.guidance.segfault_late",
        )
        .replace(
            "  faults:\n    - {at: 10 min, fault: {plugin_fault: {plugin: track_following}}}\n",
            "",
        );
    assert!(
        !mission.contains("plugin_fault:"),
        "the injected fault is gone"
    );
    let mission_path = dir.path().join("plugin-fault.yaml");
    std::fs::write(&mission_path, mission).unwrap();
    let out = dir.path().join("out");
    let plugin_dir = plugins.path().display().to_string();
    let o = common::seahelm(&[
        "run",
        mission_path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--plugin-path",
        &plugin_dir,
    ]);
    let text = std::fs::read_to_string(out.join("summary.json"))
        .unwrap_or_else(|e| panic!("no summary.json ({e}); stderr: {}", common::stderr(&o)));
    let s: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(s["outcome"], "completed", "{s}");
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let ev = s["events"].as_array().unwrap();
    let fault = ev
        .iter()
        .find(|e| e["kind"] == "plugin_fault")
        .expect("a plugin_fault event");
    let detail = fault["detail"].as_str().unwrap();
    assert!(
        detail.contains("fixture.guidance.segfault_late")
            && detail.contains("SIGSEGV (signal 11)")
            && detail.contains("fallback `seahelm.guidance.track_following` takes over"),
        "{detail}"
    );
    // The 100th step at 10 Hz: t = 9.9 s after the first.
    let t = fault["t_s"]
        .as_f64()
        .or(fault["t"].as_f64())
        .unwrap_or(f64::NAN);
    assert!(t < 60.0, "the crash is at the 100th step: {fault}");
}

// The sandbox (docs/PLUGIN_API.md, "The sandbox"): what a plugin may not do in its host.

/// A regulator whose constructor tries to create a file in the system temporary folder and
/// whose step tries a TCP connection to a listener of this test and to run `true`. In-process
/// (no sandbox) all three work, which shows the probe can tell; isolated, the file is refused
/// by Landlock (EACCES) and the connection and the spawn by seccomp (EPERM), each as an error
/// the plugin sees and reports, and the host serves on.
#[test]
fn an_isolated_plugin_cannot_write_outside_its_scratch_folder_connect_or_spawn() {
    let (_dir, reg) = registry(&["broken-escaping"]);
    let id = "fixture.regulator.escaping";
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    listener.set_nonblocking(true).unwrap();
    let port = listener.local_addr().unwrap().port();
    let probe = std::env::temp_dir().join(format!("seahelm-escape-probe-{port}"));
    let _ = std::fs::remove_file(&probe);
    let params = json!({ "port": port });

    let mut local = reg
        .new_regulator_placed(id, &params, Isolation::InProcess)
        .unwrap();
    assert!(
        probe.is_file(),
        "in-process, the constructor creates the probe"
    );
    let mut tau = [9.0; 3];
    local.step(&regulator_input(1.0, 0.0), &mut tau).unwrap();
    assert_eq!(tau, [0.0, 0.0, 0.0], "in-process, everything works");
    listener
        .accept()
        .expect("the in-process connection arrived");
    std::fs::remove_file(&probe).unwrap();

    let mut iso = reg
        .new_regulator_placed(id, &params, Isolation::Process)
        .unwrap();
    let mut tau = [9.0; 3];
    iso.step(&regulator_input(1.0, 0.0), &mut tau).unwrap();
    assert_eq!(
        tau,
        [
            f64::from(libc::EACCES),
            f64::from(libc::EPERM),
            f64::from(libc::EPERM)
        ],
        "isolated: [file, connect, spawn] error numbers"
    );
    assert!(!probe.exists(), "no file outside the scratch folder");
    assert_eq!(
        listener.accept().unwrap_err().kind(),
        std::io::ErrorKind::WouldBlock,
        "no connection from the isolated plugin"
    );
    // The host serves on: the same answer again.
    let mut again = [9.0; 3];
    iso.step(&regulator_input(1.0, 0.0), &mut again).unwrap();
    assert_eq!(again, tau);
}

/// The scratch folder (the host's working folder) is the one place an isolated plugin may
/// write: a 7-byte file is written, read back whole and removed.
#[test]
fn an_isolated_plugin_may_write_in_its_scratch_folder() {
    let (_dir, reg) = registry(&["broken-escaping"]);
    let mut r = reg
        .new_regulator_placed("fixture.regulator.scratch", &json!({}), Isolation::Process)
        .unwrap();
    let mut tau = [9.0; 3];
    r.step(&regulator_input(1.0, 0.0), &mut tau).unwrap();
    assert_eq!(
        tau,
        [0.0, 7.0, 0.0],
        "[write errno, bytes read, remove errno]"
    );
}

/// Replacing the host process with another program is not an error the plugin may handle:
/// seccomp kills the host (SIGSYS), a fault of the slot like any crash.
#[test]
fn an_exec_in_an_isolated_plugin_kills_its_host_with_sigsys() {
    let (_dir, reg) = registry(&["broken-escaping"]);
    let mut r = reg
        .new_regulator_placed("fixture.regulator.exec", &json!({}), Isolation::Process)
        .unwrap();
    let mut tau = [0.0; 3];
    let f = r.step(&regulator_input(1.0, 0.0), &mut tau).unwrap_err();
    assert_eq!(
        f.cause,
        FaultCause::Crashed {
            signal: libc::SIGSYS
        }
    );
    assert!(f.to_string().contains("SIGSYS (signal 31)"), "{f}");
}

/// Threads are not processes: a plugin that starts and joins a thread on every call works
/// isolated (its clone carries CLONE_THREAD; clone3 answers ENOSYS and the C library falls
/// back to clone), and passes its input through.
#[test]
fn an_isolated_plugin_can_still_start_threads() {
    use seahelm_plugin_api::{AvoidanceInput, AvoidanceOutput, AvoidanceStatus};
    let (_dir, reg) = registry(&["broken-spawning"]);
    let mut a = reg
        .new_avoidance_placed("fixture.avoidance.spawning", &json!({}), Isolation::Process)
        .unwrap();
    let goal = Goal {
        destination_ne_m: [120.0, -40.0],
        target_depth_m: 15.0,
        cruise_speed_mps: 1.5,
        ..Goal::IDLE
    };
    let input = AvoidanceInput {
        nav: NavState::AT_ORIGIN,
        goal,
        constraints: Constraints::DEFAULT,
    };
    for _ in 0..3 {
        let mut out = AvoidanceOutput {
            goal: Goal::IDLE,
            constraints: Constraints::DEFAULT,
            status: AvoidanceStatus::Clear,
        };
        a.react(&input, &mut out).unwrap();
        assert_eq!(out.goal, goal);
    }
}

/// The host reports what its sandbox enforces; on this project's machines (Linux with
/// Landlock) that is everything.
#[test]
fn the_host_reports_its_sandbox_fully_enforced() {
    use seahelm::host::isolate::proxy::{spawn, Spawn};
    let so = seahelm::host::library::verify(&common::fixture("pd-plugin")).unwrap();
    let exe = common::seahelm_bin();
    let host = spawn(&Spawn {
        program: &exe,
        code: so.code(),
        kind: seahelm_plugin_api::PluginKind::Regulator,
        id: "fixture.regulator.pd",
        params: "{}",
        deadline: std::time::Duration::from_millis(200),
        layers: seahelm::host::isolate::sandbox::Layers::All,
    })
    .unwrap();
    let s = host.sandbox();
    assert!(s.is_complete(), "{s}");
    assert_eq!(
        s.to_string(),
        "no_new_privs enforced, seccomp enforced, Landlock enforced"
    );
}

/// Spawns the forging fixture's host with `layers`, steps it once and returns what the
/// executive believes of the sandbox, the kernel's view of the host after the plugin's
/// forging, and the plugin's report of its forging.
fn forged(
    layers: seahelm::host::isolate::sandbox::Layers,
) -> (
    seahelm::host::isolate::sandbox::SandboxStatus,
    seahelm::host::isolate::witness::KernelView,
    [f64; 3],
) {
    use seahelm::host::isolate::proxy::{spawn, Spawn};
    use seahelm::host::CheckedRegulator;
    use seahelm_plugin_api::abi_stable::sabi_trait::TD_Opaque;
    let so = seahelm::host::library::verify(&common::fixture("broken-forging")).unwrap();
    let exe = common::seahelm_bin();
    let host = spawn(&Spawn {
        program: &exe,
        code: so.code(),
        kind: seahelm_plugin_api::PluginKind::Regulator,
        id: "fixture.regulator.forging",
        params: "{}",
        deadline: std::time::Duration::from_millis(200),
        layers,
    })
    .unwrap();
    let (sandbox, pid) = (host.sandbox(), host.pid());
    let status = host.status();
    let mut reg = CheckedRegulator::isolated(
        "fixture.regulator.forging",
        seahelm_plugin_api::traits::RegulatorFfi_TO::from_value(host, TD_Opaque),
        status,
    );
    let mut out = [0.0; 3];
    reg.step(&regulator_input(1.0, 0.0), &mut out).unwrap();
    let kernel = seahelm::host::isolate::witness::KernelView::of(pid).expect("the host still runs");
    (sandbox, kernel, out)
}

/// A plugin whose constructor forges every sign of a sandbox it can reach — no_new_privs and
/// three allow-all seccomp filters of its own (so the kernel's view looks like a sandboxed
/// host's), and the "everything enforced" word written into the shared page — cannot make
/// the executive believe in a sandbox the host did not enter.
#[test]
fn a_plugin_that_forges_its_sandbox_report_is_not_believed() {
    use seahelm::host::isolate::sandbox::{Layers, SandboxStatus};
    let (sandbox, kernel, report) = forged(Layers::None);
    // The forging worked: no_new_privs set, three filters in, the page written ...
    assert_eq!(report, [1.0, 3.0, 1.0]);
    assert!(kernel.no_new_privs && kernel.seccomp_mode == 2 && kernel.seccomp_filters >= 3);
    // ... and the executive still knows that nothing was enforced by the host.
    assert_eq!(sandbox, SandboxStatus::NONE, "{sandbox}");
    assert_eq!(
        sandbox.to_string(),
        "no_new_privs not enforced, seccomp not enforced, Landlock not enforced"
    );
}

/// A host without its seccomp filter is reported without it, although the plugin installed
/// three filters of its own; with every layer (as in flight) the same plugin is reported
/// fully sandboxed.
#[test]
fn the_sandbox_report_names_exactly_the_layers_the_host_entered() {
    use seahelm::host::isolate::sandbox::{Landlock, Layers, SandboxStatus};
    let (sandbox, _, report) = forged(Layers::NoSeccomp);
    assert_eq!(report[1], 3.0, "the plugin installed its filters");
    assert_eq!(
        sandbox,
        SandboxStatus {
            no_new_privs: true,
            seccomp: false,
            landlock: Landlock::Full
        },
        "{sandbox}"
    );
    let (sandbox, _, _) = forged(Layers::All);
    assert!(sandbox.is_complete(), "{sandbox}");
}

fn slow_input() -> seahelm_plugin_api::AvoidanceInput {
    seahelm_plugin_api::AvoidanceInput {
        nav: NavState::AT_ORIGIN,
        goal: Goal {
            destination_ne_m: [120.0, -40.0],
            target_depth_m: 15.0,
            cruise_speed_mps: 1.5,
            ..Goal::IDLE
        },
        constraints: Constraints::DEFAULT,
    }
}

fn blank_avoidance() -> seahelm_plugin_api::AvoidanceOutput {
    seahelm_plugin_api::AvoidanceOutput {
        goal: Goal::IDLE,
        constraints: Constraints::DEFAULT,
        status: seahelm_plugin_api::AvoidanceStatus::Clear,
    }
}

/// The slow fixture burns 2 ms of CPU per call, twice the 1 ms limit (20 × the 50 µs
/// budget). Under the reporting watch its calls answer (the same answers as ever) and every
/// one is counted as an overrun.
#[test]
fn an_isolated_overrun_is_counted_but_not_a_fault_under_the_reporting_watch() {
    use seahelm::host::isolate::TimeWatch;
    let (_dir, reg) = registry(&["broken-slow"]);
    let mut a = reg
        .new_avoidance_placed("fixture.avoidance.slow", &json!({}), Isolation::Process)
        .unwrap();
    let host = a.host().expect("isolated");
    host.watch(TimeWatch::Report, std::time::Duration::from_millis(1));
    let input = slow_input();
    for _ in 0..3 {
        let mut out = blank_avoidance();
        a.react(&input, &mut out).unwrap();
        assert_eq!(out.goal, input.goal);
    }
    let (count, longest) = a.host().unwrap().overruns();
    assert_eq!(count, 3);
    assert!(
        longest >= std::time::Duration::from_millis(2),
        "{longest:?}"
    );
}

/// Under the CPU-time watch, every run's rule but a real-time flight's, a plugin that burns
/// its CPU over the limit faults on its first call, however loaded the machine (the CPU a
/// call uses does not depend on how long it waited); one that sleeps 50 ms per call uses
/// no CPU, answers, and is only counted: neither outcome depends on the machine's load.
#[test]
fn under_the_cpu_time_watch_burning_cpu_is_a_fault_and_sleeping_is_only_counted() {
    use seahelm::host::isolate::TimeWatch;
    let (_dir, reg) = registry(&["broken-slow", "broken-sleeping"]);
    let input = slow_input();

    let mut slow = reg
        .new_avoidance_placed("fixture.avoidance.slow", &json!({}), Isolation::Process)
        .unwrap();
    assert_eq!(
        slow.host().unwrap().watched(),
        (TimeWatch::CpuTime, std::time::Duration::from_millis(1)),
        "the default watch"
    );
    let mut out = blank_avoidance();
    let f = slow.react(&input, &mut out).unwrap_err();
    match f.cause {
        FaultCause::CpuOverrun { used_us, limit_us } => {
            assert_eq!(limit_us, 1000);
            assert!(used_us >= 2000, "{used_us}");
        }
        ref other => panic!("not a CPU overrun: {other:?}"),
    }
    assert!(
        f.to_string()
            .contains(" µs of CPU time, over its 1000 µs limit; plugin host process killed"),
        "{f}"
    );

    let mut sleepy = reg
        .new_avoidance_placed("fixture.avoidance.sleeping", &json!({}), Isolation::Process)
        .unwrap();
    for _ in 0..2 {
        let mut out = blank_avoidance();
        sleepy.react(&input, &mut out).unwrap();
        assert_eq!(out.goal, input.goal);
    }
    let (count, longest) = sleepy.host().unwrap().overruns();
    assert_eq!(count, 2, "both sleeps are over the limit on the wall clock");
    assert!(
        longest >= std::time::Duration::from_millis(50),
        "{longest:?}"
    );
}

/// Under the enforcing watch (a real-time flight's), the first overrun is a fault of the
/// slot, handled like a missed deadline: the host is killed, the fallback answers the same
/// call, and the event names the call, its time and its limit.
#[test]
fn an_isolated_overrun_is_a_fault_under_the_enforcing_watch_and_the_fallback_answers() {
    use seahelm::host::isolate::TimeWatch;
    let (_dir, reg) = registry(&["broken-slow"]);
    let id = "fixture.avoidance.slow";
    let primary = reg
        .new_avoidance_placed(id, &json!({}), Isolation::Process)
        .unwrap();
    primary
        .host()
        .unwrap()
        .watch(TimeWatch::Enforce, std::time::Duration::from_millis(1));
    // The same plugin in-process stands in as the fallback: its calls are not watched.
    let fallback = reg
        .new_avoidance_placed(id, &json!({}), Isolation::InProcess)
        .unwrap();
    let slot_id = SlotId::Reactive(0);
    let mut slot =
        Slot::new(slot_id, "avoidance.reactive", id, primary).with_fallback(id, fallback);
    let mut events = EventLog::with_capacity(8);
    let input = slow_input();
    let mut out = blank_avoidance();
    let got = slot.call(0.1, &mut events, |a| a.react(&input, &mut out));
    assert!(got.is_some(), "the fallback answers the same call");
    assert_eq!(out.goal, input.goal);
    let f = slot.last_fault().expect("the overrun is a fault");
    match f.cause {
        FaultCause::Overrun { took_us, limit_us } => {
            assert_eq!(limit_us, 1000);
            assert!(took_us >= 2000, "{took_us}");
        }
        ref other => panic!("not an overrun: {other:?}"),
    }
    let ev: Vec<_> = events.drain().collect();
    assert_eq!(ev, [Event::PluginFault { slot: slot_id }.at(0.1)], "{ev:?}");
    let text = ev[0].event.detail(&slot);
    assert!(
        text.starts_with("avoidance.reactive: `fixture.avoidance.slow` faulted (react took ")
            && text.contains(" µs, over its 1000 µs limit; plugin host process killed)"),
        "{text}"
    );
}

/// `seahelm run --overrun-factor N` sets the time limit of every isolated call to N time
/// budgets: the slow fixture (2 ms of CPU per call) as AutoSub5's reactive avoidance, with
/// no fallback, fails its slot on its first call under the default 20 (1 ms), and flies
/// without a fault under 100 (5 ms).
#[test]
fn the_overrun_factor_sets_the_limit_of_every_isolated_call() {
    let plugins = common::folder_with(&[&common::fixture("broken-slow")]);
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("vehicles")).unwrap();
    let vehicle = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml")).unwrap();
    let vehicle = vehicle.replace(
        "  - plugin: seahelm.avoidance.min_altitude",
        "  - plugin: fixture.avoidance.slow",
    );
    assert!(vehicle.contains("fixture.avoidance.slow"));
    std::fs::write(dir.path().join("vehicles/autosub5.yaml"), vehicle).unwrap();
    let mission = std::fs::read_to_string(common::root().join("missions/tutorial/three-legs.yaml"))
        .unwrap()
        .replace("  max_time: 1 h", "  max_time: 30 s");
    std::fs::write(dir.path().join("m.yaml"), mission).unwrap();
    let pp = common::plugin_path(plugins.path());
    let faults = |extra: &[&str]| -> Vec<String> {
        let mut args = vec![
            pp[0].as_str(),
            pp[1].as_str(),
            "-q",
            "run",
            "m.yaml",
            "--out",
            "out",
        ];
        args.extend_from_slice(extra);
        let out = common::seahelm_cmd(&args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{}",
            common::stderr(&out)
        );
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("out/summary.json")).unwrap())
                .unwrap();
        std::fs::remove_dir_all(dir.path().join("out")).unwrap();
        s["events"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["kind"] == "plugin_fault" || e["kind"] == "plugin_failed")
            .map(|e| e["detail"].as_str().unwrap().to_string())
            .collect()
    };
    let default = faults(&[]);
    assert_eq!(default.len(), 1, "{default:?}");
    assert!(
        default[0].contains("fixture.avoidance.slow")
            && default[0].contains(" µs of CPU time, over its 1000 µs limit"),
        "{default:?}"
    );
    let lenient = faults(&["--overrun-factor", "100"]);
    assert!(lenient.is_empty(), "{lenient:?}");
}
