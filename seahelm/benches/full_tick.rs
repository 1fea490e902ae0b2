//! One full tick: the helm plus the GNC chain through the standard `.so` plugins (target:
//! median ≤ 2 µs), the same with every plugin isolated in its own host process, and one
//! whole control period including ten RK4 physics steps, on AS5M062 while its first leg
//! runs. Run after `cargo build --release --workspace`:
//! `cargo bench -p seahelm --bench full_tick`.

use criterion::{criterion_group, criterion_main, Criterion};
use seahelm::chain::ChainInput;
use seahelm::helm::{Helm, HelmInputs};
use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::{build, Step, CONTROL_PERIOD_S};
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::{NavState, MAX_EFFECTORS};
use std::hint::black_box;
use std::path::Path;

fn registry() -> Registry {
    let exe = Path::new(env!("CARGO_BIN_EXE_seahelm"));
    Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).expect("plugins")
}

fn setup() -> (Mission, Vehicle, Registry) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let m = Mission::load(&root.join("missions/as5m062.yaml")).expect("mission");
    let v = Vehicle::load(root.join("vehicles/autosub5.yaml")).expect("vehicle");
    (m, v, registry())
}

/// Benchmarks one helm tick and chain tick, as `name`, with the plugins of `r`.
fn tick(c: &mut Criterion, name: &str, m: &Mission, v: &Vehicle, r: &Registry) {
    let mut helm = Helm::new(m);
    let mut chain = build::chain(v, &m.plan, r).expect("chain");
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [100.0, 2.0, 30.0];
    nav.velocity_body_mps = [1.1, 0.0, 0.0];
    let mut t = 0.0;
    c.bench_function(name, |b| {
        b.iter(|| {
            t += CONTROL_PERIOD_S;
            nav.time_s = t;
            let out = *helm.tick(&HelmInputs::nominal(t, nav));
            let cin = ChainInput {
                nav,
                goal: out.goal,
                constraints: out.constraints,
                modes: out.modes.indices(),
                available: [true; MAX_EFFECTORS],
                fixed_inputs: [f64::NAN; MAX_EFFECTORS],
                dt_s: CONTROL_PERIOD_S,
            };
            black_box(chain.tick(&cin));
            while helm.pop_event().is_some() {}
            for _ in chain.events.drain() {}
        })
    });
}

fn bench(c: &mut Criterion) {
    let (m, v, r) = setup();
    tick(
        c,
        "helm + chain through the .so plugins (AS5M062, first leg)",
        &m,
        &v,
        &r,
    );
    let mut isolated = registry();
    isolated.place_every_plugin(seahelm::host::Isolation::Process);
    tick(
        c,
        "helm + chain, every plugin isolated (AS5M062, first leg)",
        &m,
        &v,
        &isolated,
    );

    let mut flight = seahelm::run::simulated(&m, &v, &r, 1).expect("flight");
    for _ in 0..600 {
        flight.step(&mut |_| {}, &mut |_| {});
    }
    // The mission ends after ~88,000 periods; a finished flight is replaced by a fresh one
    // (its construction, amortised over a whole mission, adds ~10 ns per period).
    c.bench_function("control period with 10 RK4 steps (AS5M062)", |b| {
        b.iter(|| match flight.step(&mut |_| {}, &mut |_| {}) {
            Step::Flying(r) => black_box(r.t),
            Step::Finished(_) => {
                flight = seahelm::run::simulated(&m, &v, &r, 1).expect("flight");
                0.0
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
