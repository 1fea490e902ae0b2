//! The cost of the `.so` boundary (the figures of docs/PLUGIN_API.md): one regulator step of
//! the PD fixture (tests/fixtures/pd-plugin/src/pd.rs), called
//!
//! - `direct`: the same source compiled into this bench, a plain method call;
//! - `in_process_sabi`: through the panic guard and the `#[sabi_trait]` vtable, in process;
//! - `so_raw`: through the `.so` loaded by the registry, the raw `RegulatorBox`;
//! - `so_checked`: through the `.so`, with the executive's fault wrapper (the tick path).
//!
//! Run: `cargo bench -p seahelm --bench plugin_call`. The bench builds the fixture itself
//! (release) into target/fixtures.

// The fixture's source, compiled here for the direct call.
#[path = "../../tests/fixtures/pd-plugin/src/pd.rs"]
mod pd;

use abi_stable::sabi_trait::TD_Opaque;
use criterion::{criterion_group, criterion_main, Criterion};
use seahelm::host::Registry;
use seahelm_plugin_api::traits::{Guarded, RegulatorFfi_TO};
use seahelm_plugin_api::{Context, HostServices, Logger, Params, Plugin, Regulator};
use std::hint::black_box;
use std::path::{Path, PathBuf};

mod inputs;
use inputs::regulator_input;

fn build_fixture() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("seahelm/ sits in the workspace root")
        .to_path_buf();
    let target = root.join("target/fixtures");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = std::process::Command::new(cargo)
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(root.join("tests/fixtures/pd-plugin/Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .status()
        .expect("cargo runs");
    assert!(status.success(), "building the PD fixture failed");
    target.join("release/libseahelm_fixture_pd.so")
}

fn plugin_call(c: &mut Criterion) {
    let so = build_fixture();
    let mut reg = Registry::empty();
    reg.add_file(&so).expect("the fixture loads");
    let params = serde_json::json!({});
    let input = regulator_input();
    let mut g = c.benchmark_group("regulator_step");

    let ctx = Context {
        log: Logger::new(HostServices::SILENT, pd::Pd::ID),
    };
    let p = Params::parse("", pd::Pd::PARAMS).expect("defaults are valid");
    let mut direct = pd::Pd::new(&p, &ctx).expect("defaults are valid");
    g.bench_function("direct", |b| {
        b.iter(|| direct.step(black_box(&input)).expect("steps"))
    });

    let inner = pd::Pd::new(&p, &ctx).expect("defaults are valid");
    let mut sabi = RegulatorFfi_TO::from_value(Guarded::new(inner, ctx.log), TD_Opaque);
    g.bench_function("in_process_sabi", |b| {
        let mut out = [0.0; 3];
        b.iter(|| {
            sabi.step(black_box(&input), &mut out).expect("steps");
            black_box(out)
        })
    });

    let mut raw = reg
        .new_regulator("fixture.regulator.pd", &params)
        .expect("constructs")
        .into_inner();
    g.bench_function("so_raw", |b| {
        let mut out = [0.0; 3];
        b.iter(|| {
            raw.step(black_box(&input), &mut out).expect("steps");
            black_box(out)
        })
    });

    let mut checked = reg
        .new_regulator("fixture.regulator.pd", &params)
        .expect("constructs");
    g.bench_function("so_checked", |b| {
        let mut out = [0.0; 3];
        b.iter(|| {
            checked.step(black_box(&input), &mut out).expect("steps");
            black_box(out)
        })
    });
    g.finish();
}

criterion_group!(benches, plugin_call);
criterion_main!(benches);
