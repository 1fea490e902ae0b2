//! The cost of one isolated plugin call (docs/PERFORMANCE.md, "Isolated plugin calls"): the
//! standard plugins' guidance step (`seahelm.guidance.track_following`) and regulator step
//! (`seahelm.regulator.velocity_pid`), each
//!
//! - `in_process`: through the `.so` in the executive, with the fault wrapper;
//! - `isolated`: through a plugin host process, sandboxed as in flight (no_new_privs,
//!   Landlock, seccomp);
//! - `isolated_no_seccomp`: the same host without its seccomp filter, which is the only layer
//!   with a cost per system call (Landlock is checked when a file is opened);
//!
//! once as criterion's estimate and once as a distribution: 100,000 calls each timed on
//! their own, printed as p50/p99/p99.9/max (the figures the time budget is stated in).
//!
//! Run after `cargo build --release -p seahelm -p seahelm-guidance -p seahelm-control`:
//! `cargo bench -p seahelm --bench isolated_call`.

use criterion::{criterion_group, criterion_main, Criterion};
use seahelm::host::isolate::proxy::{spawn, Spawn};
use seahelm::host::isolate::sandbox::Layers;
use seahelm::host::isolate::{call_deadline, CALL_TIME_BUDGET};
use seahelm::host::{CheckedGuidance, CheckedRegulator, Registry, SearchPath};
use seahelm_plugin_api::abi_stable::sabi_trait::TD_Opaque;
use seahelm_plugin_api::traits::{GuidanceFfi_TO, RegulatorFfi_TO};
use seahelm_plugin_api::*;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

mod inputs;
use inputs::{guidance_input, regulator_input};

const GUIDANCE: &str = "seahelm.guidance.track_following";
const REGULATOR: &str = "seahelm.regulator.velocity_pid";
const SAMPLES: usize = 100_000;
const PACED: usize = 2_000;

/// p50, p99, p99.9 and max of `SAMPLES` calls of `call`, each timed on its own, in µs.
fn distribution(name: &str, mut call: impl FnMut()) {
    for _ in 0..10_000 {
        call();
    }
    let mut ns: Vec<u64> = (0..SAMPLES)
        .map(|_| {
            let t0 = Instant::now();
            call();
            t0.elapsed().as_nanos() as u64
        })
        .collect();
    ns.sort_unstable();
    let at = |q: f64| ns[((ns.len() as f64 * q) as usize).min(ns.len() - 1)] as f64 / 1000.0;
    println!(
        "{name}: p50 {:.2} µs, p99 {:.2} µs, p99.9 {:.2} µs, max {:.1} µs ({SAMPLES} calls)",
        at(0.5),
        at(0.99),
        at(0.999),
        at(1.0)
    );
}

/// The same, for calls 1 ms apart (`paced` samples): the host has gone to sleep on its futex
/// before each call, as it has between two ticks of a flight, so each call pays a wake-up.
fn paced(name: &str, samples: usize, mut call: impl FnMut()) {
    let mut ns: Vec<u64> = (0..samples)
        .map(|_| {
            std::thread::sleep(std::time::Duration::from_millis(1));
            let t0 = Instant::now();
            call();
            t0.elapsed().as_nanos() as u64
        })
        .collect();
    ns.sort_unstable();
    let at = |q: f64| ns[((ns.len() as f64 * q) as usize).min(ns.len() - 1)] as f64 / 1000.0;
    println!(
        "{name} (1 ms apart): p50 {:.2} µs, p99 {:.2} µs, max {:.1} µs ({samples} calls)",
        at(0.5),
        at(0.99),
        at(1.0)
    );
}

fn host(
    r: &Registry,
    program: &Path,
    id: &str,
    kind: PluginKind,
    layers: Layers,
) -> seahelm::host::isolate::Isolated {
    let h = spawn(&Spawn {
        program,
        code: r.code_of(id).expect("a standard plugin"),
        kind,
        id,
        params: "{}",
        deadline: call_deadline(CALL_TIME_BUDGET),
        layers,
    })
    .expect("the host starts");
    println!("{id} ({}): {}", layers.as_arg(), h.sandbox());
    h
}

/// The isolated hosts measured beside the in-process plugin: every sandbox layer, and all
/// but seccomp (its share of a call's cost).
const ISOLATED: [(&str, Layers); 2] = [
    ("isolated", Layers::All),
    ("isolated_no_seccomp", Layers::NoSeccomp),
];

/// One criterion group `isolated_call/{group}`, plus the latency distribution of back-to-back
/// and of paced calls, for each subject.
fn measure<P>(
    c: &mut Criterion,
    group: &str,
    subjects: &mut [(&str, P)],
    mut step: impl FnMut(&mut P),
) {
    let mut g = c.benchmark_group(format!("isolated_call/{group}"));
    for (name, p) in subjects.iter_mut() {
        let label = format!("{group}/{name}");
        distribution(&label, || step(p));
        paced(&label, PACED, || step(p));
        g.bench_function(*name, |b| b.iter(|| step(p)));
    }
    g.finish();
}

/// The in-process plugin, then its isolated hosts, as [`measure`] takes them.
fn subjects<P>(
    in_process: P,
    isolated: [(&'static str, P); ISOLATED.len()],
) -> Vec<(&'static str, P)> {
    std::iter::once(("in_process", in_process))
        .chain(isolated)
        .collect()
}

fn bench(c: &mut Criterion) {
    let exe = Path::new(env!("CARGO_BIN_EXE_seahelm"));
    let r = Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).expect("plugins");
    let params = serde_json::json!({});

    let gi = guidance_input();
    let mut guidance = subjects(
        r.new_guidance(GUIDANCE, &params).expect("constructs"),
        ISOLATED.map(|(name, layers)| {
            let h = host(&r, exe, GUIDANCE, PluginKind::Guidance, layers);
            let status = h.status();
            let b = GuidanceFfi_TO::from_value(h, TD_Opaque);
            (name, CheckedGuidance::isolated(GUIDANCE, b, status))
        }),
    );
    let mut out = PlaneOutput::INACTIVE;
    measure(c, "guidance_step", &mut guidance, |p| {
        p.step(black_box(&gi), &mut out).expect("steps");
        black_box(&out);
    });

    let ri = regulator_input();
    let mut regulators = subjects(
        r.new_regulator(REGULATOR, &params).expect("constructs"),
        ISOLATED.map(|(name, layers)| {
            let h = host(&r, exe, REGULATOR, PluginKind::Regulator, layers);
            let status = h.status();
            let b = RegulatorFfi_TO::from_value(h, TD_Opaque);
            (name, CheckedRegulator::isolated(REGULATOR, b, status))
        }),
    );
    let mut out = [0.0; 3];
    measure(c, "regulator_step", &mut regulators, |p| {
        p.step(black_box(&ri), &mut out).expect("steps");
        black_box(&out);
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
