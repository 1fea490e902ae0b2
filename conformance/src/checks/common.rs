//! The checks every kind runs, written once over [`Subject`].

use super::super::child::Ctx;
use super::super::describe::invalid_cases;
use super::super::probe::Probe;
use super::super::report::{CheckResult, Outcome};
use super::super::subject::Subject;
use seahelm_common::rng::Rng;
use seahelm_plugin_api::{ErrorKind, PluginError};
use std::time::{Duration, Instant};

/// Per-call time budget: p99 of the tick-path call over the sweep (docs/CONFORMANCE.md).
pub const BUDGET_P99: Duration = Duration::from_micros(50);
/// Calls made before counting allocations or measuring time, so that lazy one-off work
/// (a first factorisation, a cache filled once) is not counted against steady state.
pub const WARM_UP: usize = 20;

/// Debug text of an input, cut to a readable length.
pub fn show<T: std::fmt::Debug>(x: &T) -> String {
    let s = format!("{x:?}");
    if s.len() > 400 {
        let cut = (0..=400)
            .rev()
            .find(|&i| s.is_char_boundary(i))
            .unwrap_or(0);
        format!("{}…", &s[..cut])
    } else {
        s
    }
}

fn construct<S: Subject>(ctx: &Ctx, check: &str) -> Result<S, CheckResult> {
    S::construct(ctx.module, ctx.id, "{}").map_err(|e| {
        CheckResult::fail(
            check,
            format!("cannot construct with default parameters: {e}"),
        )
    })
}

fn inputs<S: Subject>(
    s: &mut S,
    ctx: &Ctx,
    check: &str,
    n: usize,
) -> Result<Vec<S::In>, CheckResult> {
    let mut rng = Rng::for_purpose(ctx.seed, check);
    s.inputs(&mut rng, ctx.role, n)
        .map_err(|e| CheckResult::fail(check, format!("could not prepare inputs: {e}")))
}

pub fn constructs_with_defaults<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "constructs_with_defaults";
    match construct::<S>(ctx, C) {
        Ok(_) => CheckResult::pass(C, "constructed from `{}` (every parameter at its default)"),
        Err(r) => r,
    }
}

pub fn rejects_invalid_parameters<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "rejects_invalid_parameters";
    let cases = invalid_cases(ctx.schema);
    let mut problems = Vec::new();
    for case in &cases {
        match S::construct(ctx.module, ctx.id, &case.params.to_string()) {
            Ok(_) => problems.push(format!("accepted {} silently", case.what)),
            Err(e) if e.kind == ErrorKind::Panic => {
                problems.push(format!("panicked on {}: {}", case.what, e.message))
            }
            Err(e) if e.kind != ErrorKind::InvalidParameter => problems.push(format!(
                "rejected {} with {:?}, expected InvalidParameter: {}",
                case.what, e.kind, e.message
            )),
            Err(e) => {
                if let Some(name) = &case.names {
                    if !e.message.contains(name.as_str()) {
                        problems.push(format!(
                            "rejected {} but the message does not name `{name}`: {}",
                            case.what, e.message
                        ));
                    }
                }
            }
        }
    }
    if problems.is_empty() {
        CheckResult::pass(
            C,
            format!("{} invalid parameter sets, generated from the schema, each rejected with an error naming the parameter", cases.len()),
        )
    } else {
        CheckResult::fail(
            C,
            format!(
                "{} of {} invalid parameter sets: {}",
                problems.len(),
                cases.len(),
                problems.join("; ")
            ),
        )
    }
}

/// Runs `inputs` in order, pushing the bits of every output (or of the error kind).
fn run_bits<S: Subject>(s: &mut S, inputs: &[S::In]) -> Vec<u64> {
    let mut bits = Vec::with_capacity(inputs.len() * 16);
    for i in inputs {
        let mut o = S::blank();
        match s.call(i, &mut o) {
            Ok(()) => S::bits(&o, &mut bits),
            Err(e) => bits.extend([u64::MAX, e.kind as u64]),
        }
        bits.push(u64::MAX - 1); // call separator
    }
    bits
}

fn first_difference(a: &[u64], b: &[u64]) -> usize {
    let call = |upto: usize, v: &[u64]| v[..upto].iter().filter(|&&x| x == u64::MAX - 1).count();
    let at = a
        .iter()
        .zip(b)
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    call(at.min(a.len()), a)
}

pub fn deterministic<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "deterministic";
    let mut a = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let seq = match inputs(&mut a, ctx, C, ctx.sweep / 2 + 1) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let first = run_bits(&mut a, &seq);
    if let Err(e) = a.reset() {
        return CheckResult::fail(C, format!("reset failed: {e}"));
    }
    let after_reset = run_bits(&mut a, &seq);
    if first != after_reset {
        let k = first_difference(&first, &after_reset);
        return CheckResult::fail(
            C,
            format!("the same {} inputs after reset() gave different outputs, first at call {k} (input {})", seq.len(), show(&seq[k.min(seq.len() - 1)])),
        );
    }
    let mut b = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let fresh = run_bits(&mut b, &seq);
    if first != fresh {
        let k = first_difference(&first, &fresh);
        return CheckResult::fail(
            C,
            format!("a second instance given the same {} inputs gave different outputs, first at call {k}", seq.len()),
        );
    }
    CheckResult::pass(
        C,
        format!(
            "{} calls bit-identical after reset() and on a fresh instance",
            seq.len()
        ),
    )
}

pub fn finite_outputs<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "finite_outputs";
    let mut s = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let seq = match inputs(&mut s, ctx, C, ctx.sweep) {
        Ok(v) => v,
        Err(r) => return r,
    };
    for (k, i) in seq.iter().enumerate() {
        let mut o = S::blank();
        if let Err(e) = s.call(i, &mut o) {
            return CheckResult::fail(
                C,
                format!(
                    "call {k} of a valid finite input returned an error: {e}; input {}",
                    show(i)
                ),
            );
        }
        if let Some(what) = S::non_finite(&o) {
            return CheckResult::fail(
                C,
                format!(
                    "call {k}: non-finite {what} from a finite input; input {}; output {}",
                    show(i),
                    show(&o)
                ),
            );
        }
    }
    CheckResult::pass(
        C,
        format!(
            "{} seeded random finite inputs, every output finite",
            seq.len()
        ),
    )
}

pub fn non_finite_inputs<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "non_finite_inputs";
    let mut s = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let bases = match inputs(&mut s, ctx, C, 3) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let mut tried = 0;
    let mut rejected = 0;
    for base in &bases {
        for (what, bad) in S::poisoned(base) {
            tried += 1;
            let mut o = S::blank();
            match s.call(&bad, &mut o) {
                Err(e) if e.kind == ErrorKind::Panic => {
                    return CheckResult::fail(C, format!("panicked on {what}: {}", e.message))
                }
                Err(_) => rejected += 1,
                Ok(()) => {
                    if let Some(out) = S::non_finite(&o) {
                        return CheckResult::fail(C, format!("{what} gave a non-finite {out} (expected an error or a finite safe output)"));
                    }
                }
            }
            // Survived means the next valid call works: no NaN kept in the state.
            let mut o = S::blank();
            match s.call(base, &mut o) {
                Err(e) => {
                    return CheckResult::fail(
                        C,
                        format!("after {what}, the next valid call failed: {e}"),
                    )
                }
                Ok(()) => {
                    if let Some(out) = S::non_finite(&o) {
                        return CheckResult::fail(C, format!("after {what}, the next valid call gave a non-finite {out}: the state kept the bad value"));
                    }
                }
            }
        }
    }
    CheckResult::pass(C, format!("{tried} inputs with a NaN or ±inf field: {rejected} rejected with an error, the rest finite; every next valid call finite"))
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    if sorted.is_empty() {
        return Duration::ZERO;
    }
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// A p99 beyond this many budgets fails at every strictness the check runs at, and ends the
/// plugin's checks (the sweeps would take minutes).
pub const GROSS_OVERRUN: u32 = 10;
/// Wall time one measurement may take, warm-up included: a plugin far over its budget is
/// measured on fewer calls (at least [`MIN_MEASURED`]) instead of looking like a hang.
const MEASURE_CAP: Duration = Duration::from_secs(2);
const MIN_MEASURED: usize = 20;

/// Set by `time_budget` on a gross overrun: the child skips the plugin's remaining checks.
pub static GROSS_OVERRUN_FOUND: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

fn measure<S: Subject>(
    s: &mut S,
    seq: &[S::In],
    times: &mut Vec<Duration>,
) -> Result<(), PluginError> {
    times.clear();
    let start = Instant::now();
    for i in seq.iter().take(WARM_UP) {
        let mut o = S::blank();
        s.call(i, &mut o)?;
        if start.elapsed() > MEASURE_CAP / 2 {
            break;
        }
    }
    for i in seq {
        let mut o = S::blank();
        let t0 = Instant::now();
        let r = s.call(i, &mut o);
        times.push(t0.elapsed());
        r?;
        if times.len() >= MIN_MEASURED && start.elapsed() > MEASURE_CAP {
            break;
        }
    }
    times.sort();
    Ok(())
}

pub fn time_budget<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "time_budget";
    let mut s = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let seq = match inputs(&mut s, ctx, C, ctx.sweep.max(100)) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let mut times = Vec::with_capacity(seq.len());
    // A second measurement rules out one burst of scheduling noise on a loaded machine.
    let mut p99 = Duration::MAX;
    for _attempt in 0..2 {
        if let Err(e) = measure(&mut s, &seq, &mut times) {
            return CheckResult::fail(C, format!("a call failed during the measurement: {e}"));
        }
        p99 = percentile(&times, 0.99);
        if p99 <= BUDGET_P99 {
            break;
        }
    }
    let text = format!(
        "p50 {:.1} µs, p99 {:.1} µs, max {:.1} µs over {} calls (budget: p99 ≤ {} µs)",
        micros(percentile(&times, 0.5)),
        micros(p99),
        micros(times.last().copied().unwrap_or_default()),
        times.len(),
        BUDGET_P99.as_micros()
    );
    if p99 <= BUDGET_P99 {
        CheckResult::pass(C, text)
    } else if p99 > BUDGET_P99 * GROSS_OVERRUN {
        GROSS_OVERRUN_FOUND.store(true, std::sync::atomic::Ordering::Relaxed);
        CheckResult::fail(
            C,
            format!(
                "overrun: {text}, {:.0}× the budget (more than {GROSS_OVERRUN}× fails at every strictness)",
                p99.as_secs_f64() / BUDGET_P99.as_secs_f64()
            ),
        )
    } else if ctx.strictness < 5 {
        CheckResult::new(
            C,
            Outcome::Advisory,
            format!("{text}; advisory below strictness 5"),
        )
    } else {
        CheckResult::fail(C, text)
    }
}

fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

pub fn no_tick_allocation<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "no_tick_allocation";
    let Some(probe) = Probe::get() else {
        return CheckResult::skip(C, Probe::missing_reason());
    };
    let mut s = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let seq = match inputs(&mut s, ctx, C, ctx.sweep) {
        Ok(v) => v,
        Err(r) => return r,
    };
    for i in seq.iter().take(WARM_UP) {
        let mut o = S::blank();
        let _ = s.call(i, &mut o);
    }
    let mut errors = 0usize;
    let mut out = S::blank();
    probe.arm();
    for i in &seq {
        if s.call(i, &mut out).is_err() {
            errors += 1;
        }
    }
    probe.disarm();
    let (allocs, frees) = (probe.allocations(), probe.frees());
    let calls = seq.len();
    if allocs == 0 && frees == 0 {
        CheckResult::pass(
            C,
            format!("0 heap allocations in {calls} tick-path calls after {WARM_UP} warm-up calls"),
        )
    } else {
        let errs = if errors > 0 {
            format!(" ({errors} calls returned an error, whose message allocates)")
        } else {
            String::new()
        };
        CheckResult::fail(
            C,
            format!("{allocs} heap allocations and {frees} frees in {calls} tick-path calls after warm-up ({:.2} allocations per call){errs}", allocs as f64 / calls as f64),
        )
    }
}

/// How long the system-call probe waits for its tick-path calls, s.
const SYSCALL_PROBE_DEADLINE_S: u64 = 20;
/// Tick-path calls the system-call probe makes (after the warm-up): trapped calls fail at
/// once, so a plugin that sleeps costs no time here.
const SYSCALL_PROBE_CALLS: usize = 50;

pub fn no_tick_syscalls<S: Subject>(ctx: &Ctx) -> CheckResult {
    const C: &str = "no_tick_syscalls";
    let mut s = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let seq = match inputs(&mut s, ctx, C, WARM_UP + SYSCALL_PROBE_CALLS) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let (warm, probed) = seq.split_at(WARM_UP.min(seq.len()));
    for i in warm {
        let mut o = S::blank();
        let _ = s.call(i, &mut o);
    }
    let mut calls = || {
        let mut errors = 0;
        let mut out = S::blank();
        for i in probed {
            if s.call(i, &mut out).is_err() {
                errors += 1;
            }
        }
        (probed.len() as u64, errors)
    };
    if !super::super::syscalls::AVAILABLE {
        return CheckResult::skip(C, "not run: the system-call probe needs Linux on x86_64");
    }
    let counts = match super::super::syscalls::probe(&mut calls, SYSCALL_PROBE_DEADLINE_S) {
        Ok(c) => c,
        Err(why) => return CheckResult::fail(C, why),
    };
    if counts.forbidden() == 0 {
        CheckResult::pass(
            C,
            format!(
                "no write, file, socket, sleep, blocking lock or spawn in {} tick-path calls after {WARM_UP} warm-up calls",
                counts.calls
            ),
        )
    } else {
        let errs = if counts.errors > 0 {
            format!(
                "; {} calls then failed (the trapped calls return EPERM)",
                counts.errors
            )
        } else {
            String::new()
        };
        let calls = if counts.killed {
            String::new()
        } else {
            format!(" in {} calls", counts.calls)
        };
        CheckResult::fail(
            C,
            format!(
                "forbidden system calls on the tick path: {}{calls}{errs}",
                counts.describe()
            ),
        )
    }
}

/// Calls of `survives_isolation`'s sweep: an escape shows on the first call; the check runs
/// before `time_budget`, so a plugin that sleeps on every call must not make it take minutes.
pub const SURVIVAL_CALLS: usize = 20;

/// The plugin's host process for `survives_isolation`: the flight's own (the running
/// `seahelm`, every sandbox layer, the flight's deadline).
fn host<S: super::super::subject::Hosted>(
    ctx: &Ctx,
) -> Result<seahelm_host::isolate::Isolated, String> {
    use seahelm_host::isolate::{self, proxy, sandbox::Layers};
    let program = isolate::host_program()?;
    proxy::spawn(&proxy::Spawn {
        program: &program,
        code: ctx.module.code(),
        kind: S::KIND,
        id: ctx.id,
        params: "{}",
        deadline: isolate::call_deadline(isolate::CALL_TIME_BUDGET),
        layers: Layers::All,
    })
    .inspect(|h| {
        // Survival is about the sandbox; the time a call takes is `time_budget`'s verdict.
        let (_, limit) = h.status().watched();
        h.status().watch(isolate::TimeWatch::Report, limit);
    })
    .map_err(|e| e.to_string())
}

/// The plugin flown isolated, as a third party's plugin flies by default: constructed in a
/// sandboxed plugin host process and given the sweep; then the same sweep in-process. It
/// fails when the host is lost (a crash, a forbidden system call such as `execve`, a missed
/// deadline: the cause is named), when an isolated call fails, or when the isolated outputs
/// differ from the in-process ones (the plugin depends on something its sandbox refuses:
/// files outside its scratch folder, the network, new processes). The isolated sweep runs
/// first, so a plugin that escapes in-process has been caught before it does.
pub fn survives_isolation<S: super::super::subject::Hosted>(ctx: &Ctx) -> CheckResult {
    const C: &str = "survives_isolation";
    let host = match host::<S>(ctx) {
        Ok(h) => h,
        Err(e) => return CheckResult::fail(C, format!("cannot start isolated: {e}")),
    };
    let sandbox = host.sandbox();
    let status = host.status();
    let lost = |call: usize, e: &PluginError| match status.cause() {
        Some(cause) => {
            let f = seahelm_host::Fault {
                plugin_id: std::sync::Arc::from(ctx.id),
                call: "the tick-path call",
                cause,
            };
            format!("isolated, call {call}: {}", f.reason())
        }
        None => format!("isolated, call {call} returned an error: {e}"),
    };
    let mut iso = S::hosted(host);
    let seq = match inputs(&mut iso, ctx, C, ctx.sweep.min(SURVIVAL_CALLS)) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let mut isolated_bits = Vec::with_capacity(seq.len() * 16);
    for (k, i) in seq.iter().enumerate() {
        let mut o = S::blank();
        match iso.call(i, &mut o) {
            Ok(()) => S::bits(&o, &mut isolated_bits),
            Err(e) if status.cause().is_some() => return CheckResult::fail(C, lost(k, &e)),
            Err(e) => isolated_bits.extend([u64::MAX, e.kind as u64]),
        }
        isolated_bits.push(u64::MAX - 1);
    }
    drop(iso);
    let mut local = match construct::<S>(ctx, C) {
        Ok(s) => s,
        Err(r) => return r,
    };
    let local_bits = run_bits(&mut local, &seq);
    drop(local);
    // A plugin whose outputs depend on more than its inputs (process-wide state, a clock)
    // cannot be compared; `deterministic` says why.
    let again = match construct::<S>(ctx, C) {
        Ok(mut s) => run_bits(&mut s, &seq),
        Err(r) => return r,
    };
    if again != local_bits {
        return CheckResult::skip(
            C,
            "not compared: two fresh in-process instances given the same inputs disagree \
             (see `deterministic`); the isolated sweep did not fault",
        );
    }
    if local_bits != isolated_bits {
        let k = first_difference(&local_bits, &isolated_bits);
        return CheckResult::fail(
            C,
            format!(
                "isolated, call {k} gave another output than in-process: the plugin depends on \
                 something its sandbox refuses (files outside its scratch folder, the network, \
                 new processes); input {}",
                show(&seq[k.min(seq.len() - 1)])
            ),
        );
    }
    if !sandbox.is_complete() {
        return CheckResult::new(
            C,
            Outcome::Advisory,
            format!(
                "{} calls isolated, bit-identical to in-process, but this system's sandbox is \
                 incomplete: {sandbox}",
                seq.len()
            ),
        );
    }
    CheckResult::pass(
        C,
        format!(
            "{} calls in a sandboxed host process ({sandbox}), bit-identical to in-process",
            seq.len()
        ),
    )
}
