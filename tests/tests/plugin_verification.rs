//! Verify before load (docs/PLUGIN_API.md, "Before any code runs"): nothing about a plugin
//! file that fails a check runs in the executive — no constructor, no signal — and every
//! refusal is exit status 2 naming the file and what is wrong. Real `.so` files from the
//! fixture crates and the real binary throughout.

mod common;

use seahelm::host::{Isolation, LoadOptions, PanicStrategy, PluginLoadError, Registry, SearchPath};
use std::collections::BTreeMap;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Output;

const MARKER_ENV: &str = "SEAHELM_FIXTURE_CONSTRUCTOR_MARKER";

fn mode(p: &Path, m: u32) {
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(m)).unwrap();
}

/// Asserts a refusal: exit status 2 (not a signal), no panic, the file named; returns stderr.
fn assert_refused(out: &Output, file: &str) -> String {
    let err = common::stderr(out);
    assert_eq!(
        out.status.code(),
        Some(2),
        "status {:?}, stderr: {err}",
        out.status
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains(file), "names `{file}`: {err}");
    err
}

/// `seahelm --plugin-path DIR plugins`, with the constructor fixture's marker at `marker`.
fn plugins_in(dir: &Path, marker: &Path) -> Output {
    let pp = common::plugin_path(dir);
    common::seahelm_cmd(&[&pp[0], &pp[1], "plugins"])
        .env(MARKER_ENV, marker)
        .output()
        .expect("seahelm runs")
}

/// A folder holding only the constructor fixture, and a marker path in another folder.
fn constructor_folder() -> (tempfile::TempDir, PathBuf, tempfile::TempDir, PathBuf) {
    let so = common::fixture("broken-constructor");
    let dir = common::folder_with(&[&so]);
    let file = dir.path().join(so.file_name().unwrap());
    let scratch = tempfile::tempdir().unwrap();
    let marker = scratch.path().join("constructor-ran");
    (dir, file, scratch, marker)
}

/// A mission folder whose AutoSub5 flies the constructor fixture as its velocity
/// regulator, the slot carrying `isolation` when given.
fn constructor_mission(isolation: Option<&str>) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("vehicles")).unwrap();
    let vehicle = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml")).unwrap();
    let (start, _) = vehicle.split_once("  velocity:\n").unwrap();
    let (_, rest) = vehicle.split_once("  orientation:\n").unwrap();
    let slot = match isolation {
        Some(i) => {
            format!("  velocity: {{plugin: fixture.regulator.constructor, isolation: {i}}}\n")
        }
        None => "  velocity: {plugin: fixture.regulator.constructor}\n".to_string(),
    };
    std::fs::write(
        dir.path().join("vehicles/autosub5.yaml"),
        format!("{start}{slot}  orientation:\n{rest}"),
    )
    .unwrap();
    std::fs::copy(
        common::root().join("missions/tutorial/three-legs.yaml"),
        dir.path().join("m.yaml"),
    )
    .unwrap();
    dir
}

/// `seahelm check m.yaml` in `mission` with `plugins` on the path and the marker at `marker`.
fn check_in(mission: &Path, plugins: &Path, marker: &Path) -> Output {
    let pp = common::plugin_path(plugins);
    common::seahelm_cmd(&[&pp[0], &pp[1], "check", "m.yaml"])
        .current_dir(mission)
        .env(MARKER_ENV, marker)
        .output()
        .expect("seahelm runs")
}

#[test]
fn the_constructor_fixture_runs_its_constructor_when_a_slot_runs_it_in_process() {
    // The control for every test below: a trusted copy loaded by the executive (a slot that
    // asks for it in-process) does create the file, so "not created" there means "not
    // run", not "the fixture does nothing".
    let (dir, _file, _s, marker) = constructor_folder();
    let m = constructor_mission(Some("in_process"));
    let out = check_in(m.path(), dir.path(), &marker);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    assert!(marker.is_file(), "the constructor ran");
}

/// A third-party file on the search path is verified and kept sealed; its catalogue is read
/// in a sandboxed child, and a slot that flies it isolated (the default) maps it only in its
/// sandboxed host. Its constructor runs in neither `check` nor `run` of the executive, and
/// its write outside the host's scratch folder is refused. Before, `check` and `run`
/// loaded every file into the executive, and the file was written.
#[test]
fn a_third_party_file_runs_none_of_its_code_in_the_executive_unless_a_slot_asks() {
    let (dir, _file, _s, marker) = constructor_folder();
    // On the path, unused.
    let pp = common::plugin_path(dir.path());
    let out = common::seahelm_cmd(&[&pp[0], &pp[1], "check", "missions/tutorial/three-legs.yaml"])
        .current_dir(common::root())
        .env(MARKER_ENV, &marker)
        .output()
        .expect("seahelm runs");
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    assert!(
        !marker.exists(),
        "an unused third-party file's constructor ran"
    );
    // Flown by a slot, isolated by default.
    let m = constructor_mission(None);
    let out = check_in(m.path(), dir.path(), &marker);
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        !marker.exists(),
        "an isolated plugin's constructor ran outside its sandbox"
    );
    let out = common::seahelm_cmd(&[&pp[0], &pp[1], "-q", "run", "m.yaml", "--out", "out"])
        .current_dir(m.path())
        .env(MARKER_ENV, &marker)
        .output()
        .expect("seahelm runs");
    // The fixture answers zero forces: the mission need not complete, but the flight runs
    // and ends with its summary.
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        common::stderr(&out)
    );
    assert!(m.path().join("out/summary.json").is_file());
    assert!(
        !marker.exists(),
        "an isolated plugin's constructor ran outside its sandbox"
    );
}

/// `seahelm plugins` reads a third-party file's catalogue in a child that enters the plugin
/// host's sandbox before the file is mapped: the plugin is listed, and its constructor (an
/// `.init_array` entry that writes a file outside the child's scratch folder) ran only
/// there, where the write was refused. Before, the listing loaded the file in the executive
/// and the file was written.
#[test]
fn listing_a_third_party_file_runs_none_of_its_code_in_the_executive() {
    let (dir, _file, _s, marker) = constructor_folder();
    let out = plugins_in(dir.path(), &marker);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let text = common::stdout(&out);
    assert!(text.contains("fixture.regulator.constructor"), "{text}");
    assert!(
        !marker.exists(),
        "the constructor of a listed third-party file ran outside the sandbox"
    );
}

#[test]
fn an_untrusted_owner_or_mode_is_refused_before_the_constructor_runs() {
    let (dir, file, _s, marker) = constructor_folder();
    let name = "libseahelm_fixture_constructor.so";

    mode(&file, 0o664);
    let err = assert_refused(&plugins_in(dir.path(), &marker), name);
    assert!(
        err.contains("group-writable") && err.contains("chmod g-w"),
        "{err}"
    );
    assert!(!marker.exists(), "the constructor of a refused file ran");

    mode(&file, 0o646);
    let err = assert_refused(&plugins_in(dir.path(), &marker), name);
    assert!(err.contains("world-writable"), "{err}");
    assert!(!marker.exists());
    mode(&file, 0o644);

    // Owned by `nobody`: neither root nor the running user. Only root can give a file away.
    if std::process::Command::new("chown")
        .arg("65534")
        .arg(&file)
        .status()
        .is_ok_and(|s| s.success())
    {
        let err = assert_refused(&plugins_in(dir.path(), &marker), name);
        assert!(err.contains("owned by uid 65534"), "{err}");
        assert!(!marker.exists());
    } else {
        // SAFETY: geteuid cannot fail.
        assert_ne!(unsafe { libc::geteuid() }, 0, "root can chown");
    }
}

#[test]
fn a_symlink_in_a_world_writable_folder_is_refused_though_its_target_is_safe() {
    let (dir, file, _s, marker) = constructor_folder();
    let open = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(&file, open.path().join("linked.so")).unwrap();
    mode(open.path(), 0o777);
    let err = assert_refused(&plugins_in(open.path(), &marker), "linked.so");
    assert!(
        err.contains(&format!("the folder `{}`", open.path().display()))
            && err.contains("world-writable"),
        "{err}"
    );
    assert!(!marker.exists());
    // The same link in a safe folder loads (the target was never the problem).
    mode(open.path(), 0o755);
    let out = plugins_in(open.path(), &marker);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    drop(dir);
}

#[test]
fn a_constructor_plugin_with_a_wrong_pin_is_refused_by_run_and_never_runs() {
    let (plugins, file, _s, marker) = constructor_folder();
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("vehicles")).unwrap();
    let vehicle = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml")).unwrap();
    let wrong = "0".repeat(64);
    std::fs::write(
        dir.path().join("vehicles/autosub5.yaml"),
        format!("{vehicle}\nplugin_pins:\n  fixture.regulator.constructor: \"{wrong}\"\n"),
    )
    .unwrap();
    std::fs::copy(
        common::root().join("missions/tutorial/three-legs.yaml"),
        dir.path().join("m.yaml"),
    )
    .unwrap();
    let pp = common::plugin_path(plugins.path());
    let out = common::seahelm_cmd(&[&pp[0], &pp[1], "run", "m.yaml", "--out", "out"])
        .current_dir(dir.path())
        .env(MARKER_ENV, &marker)
        .output()
        .unwrap();
    let err = assert_refused(&out, "libseahelm_fixture_constructor.so");
    let actual = seahelm::host::sha256_hex(&file).unwrap();
    assert!(
        err.contains("does not match the SHA-256 pinned")
            && err.contains(&wrong)
            && err.contains(&actual),
        "{err}"
    );
    assert!(!marker.exists(), "the constructor of a mispinned file ran");

    // Through the library: the pinned id found in no matching file stops the load.
    let mut pins = BTreeMap::new();
    pins.insert("fixture.regulator.constructor".to_string(), wrong.clone());
    let opts = LoadOptions { pins };
    let e = Registry::load_with(&SearchPath::only(&[plugins.path().into()]), &opts).unwrap_err();
    assert!(matches!(e, PluginLoadError::PinMismatch { .. }), "{e}");
    // A pin no file on the path could match, with no file naming the id.
    let mut pins = BTreeMap::new();
    pins.insert("fixture.regulator.elsewhere".to_string(), wrong);
    let e = Registry::load_with(
        &SearchPath::only(&[plugins.path().into()]),
        &LoadOptions { pins },
    )
    .unwrap_err();
    assert!(matches!(e, PluginLoadError::PinNotFound { .. }), "{e}");
}

#[test]
fn the_right_pin_loads_and_verify_pin_checks_the_loaded_bytes() {
    let dir = common::folder_with(&[&common::fixture("pd-plugin")]);
    let so = dir.path().join("libseahelm_fixture_pd.so");
    let good = seahelm::host::sha256_hex(&so).unwrap();
    let mut pins = BTreeMap::new();
    pins.insert(
        "fixture.regulator.pd".to_string(),
        good.to_ascii_uppercase(),
    );
    let reg = Registry::load_with(
        &SearchPath::only(&[dir.path().into()]),
        &LoadOptions { pins },
    )
    .unwrap();
    assert_eq!(reg.code_of("fixture.regulator.pd").unwrap().sha256, good);
    // A third-party file is kept sealed until a slot runs it in-process.
    assert!(!reg.is_loaded("fixture.regulator.pd"));
    // Replacing the file on disk after loading changes neither what runs nor the pin check:
    // the bytes came from a sealed memfd.
    std::fs::write(&so, b"replaced").unwrap();
    reg.verify_pin("fixture.regulator.pd", &good).unwrap();
    reg.new_regulator("fixture.regulator.pd", &serde_json::json!({}))
        .unwrap();
    assert!(reg.is_loaded("fixture.regulator.pd"));
    assert_eq!(reg.modules()[0].sha256(), good);
    let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
    assert!(
        maps.contains("/memfd:seahelm:libseahelm_fixture_pd.so"),
        "mapped from the verified memfd"
    );
}

/// A copy of the first `len` bytes of a real plugin, as `name` in a fresh folder.
fn truncated_copy(len: usize, name: &str) -> tempfile::TempDir {
    let bytes = std::fs::read(common::fixture("pd-plugin")).unwrap();
    assert!(bytes.len() > len, "the fixture is {} bytes", bytes.len());
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), &bytes[..len]).unwrap();
    dir
}

#[test]
fn a_truncated_plugin_is_a_clear_error_from_plugins_check_and_run() {
    for len in [4096, 65_536, 600_000] {
        let dir = truncated_copy(len, "libcut.so");
        let pp = common::plugin_path(dir.path());
        let tutorial = common::root().join("missions/tutorial/three-legs.yaml");
        let tutorial = tutorial.to_str().unwrap();
        let out_dir = tempfile::tempdir().unwrap();
        let out_path = out_dir.path().join("out");
        for args in [
            vec!["plugins"],
            vec!["check", tutorial],
            vec!["run", tutorial, "--out", out_path.to_str().unwrap()],
        ] {
            let mut all = vec![pp[0].as_str(), pp[1].as_str()];
            all.extend(&args);
            let out = common::seahelm(&all);
            let err = assert_refused(&out, "libcut.so");
            assert!(
                err.contains("not a loadable plugin file")
                    && err.contains("truncated")
                    && err.contains(&format!("the file is {len} bytes")),
                "{args:?} at {len} bytes: {err}"
            );
        }
    }
}

#[test]
fn a_truncated_plugin_beside_the_executable_is_an_error_too() {
    // The executable's own folder is a default folder, where foreign libraries are skipped;
    // a truncated plugin is not foreign, it is broken.
    let dir = truncated_copy(600_000, "libseahelm_cut.so");
    let exe = dir.path().join("seahelm");
    if std::fs::hard_link(common::seahelm_bin(), &exe).is_err() {
        std::fs::copy(common::seahelm_bin(), &exe).unwrap();
    }
    let out = std::process::Command::new(&exe)
        .arg("plugins")
        .env_remove("SEAHELM_PLUGIN_PATH")
        .output()
        .unwrap();
    let err = assert_refused(&out, "libseahelm_cut.so");
    assert!(err.contains("truncated"), "{err}");
}

/// Makes one kind of non-file at a path.
type Maker = dyn Fn(&Path);

#[test]
fn things_named_so_that_are_not_files_are_errors_in_an_explicit_folder() {
    let (_s, marker) = (
        tempfile::tempdir().unwrap(),
        PathBuf::from("/nonexistent/m"),
    );
    let cases: [(&str, &Maker, &str); 4] = [
        (
            "dir.so",
            &|p| std::fs::create_dir(p).unwrap(),
            "is a folder",
        ),
        (
            "dangling.so",
            &|p| std::os::unix::fs::symlink(p.with_file_name("gone"), p).unwrap(),
            "dangling symlink",
        ),
        (
            "loop.so",
            &|p| std::os::unix::fs::symlink(p, p).unwrap(),
            "symlink loop",
        ),
        (
            "fifo.so",
            &|p| {
                let ok = std::process::Command::new("mkfifo")
                    .arg(p)
                    .status()
                    .unwrap();
                assert!(ok.success());
            },
            "FIFO",
        ),
    ];
    for (name, make, says) in cases {
        let dir = tempfile::tempdir().unwrap();
        make(&dir.path().join(name));
        // A FIFO that were opened would block here for a writer: the check never opens it.
        let err = assert_refused(&plugins_in(dir.path(), &marker), name);
        assert!(err.contains(says), "{name}: {err}");
    }
}

#[test]
fn a_panic_abort_build_is_refused_in_process_naming_the_fix_and_flies_isolated() {
    let so = common::fixture("broken-panic-abort");
    let dir = common::folder_with(&[&so]);
    let marker = dir.path().join("unused");
    // Listing reads its catalogue in the sandboxed child: listed, never refused.
    let out = plugins_in(dir.path(), &marker);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    assert!(common::stdout(&out).contains("fixture.regulator.pd"));

    let id = "fixture.regulator.pd";
    let reg = Registry::load(&SearchPath::only(&[dir.path().into()])).unwrap();
    assert_eq!(reg.panic_strategy(id).unwrap(), PanicStrategy::Abort);
    // In-process: refused, saying how to fix it; nothing of the file was loaded here.
    let err = reg.new_regulator(id, &serde_json::json!({})).unwrap_err();
    assert!(matches!(err, PluginLoadError::PanicAbort { .. }), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("panic = \"abort\"") && text.contains("panic = \"unwind\""),
        "{text}"
    );
    // Isolated (the default for a third-party file): it flies.
    assert_eq!(reg.default_placement(id), Isolation::Process);
    let mut r = reg
        .new_regulator_placed(id, &serde_json::json!({}), Isolation::Process)
        .expect("an abort build runs in its own host process");
    let input = seahelm_plugin_api::RegulatorInput {
        nav: seahelm_plugin_api::NavState::AT_ORIGIN,
        setpoints: seahelm_plugin_api::Setpoints::INACTIVE,
        dt_s: 0.1,
    };
    let mut out = [f64::NAN; 3];
    assert!(r.step(&input, &mut out).is_ok());
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");

    let pd = common::folder_with(&[&common::fixture("pd-plugin")]);
    let reg = Registry::load(&SearchPath::only(&[pd.path().into()])).unwrap();
    assert_eq!(reg.panic_strategy(id).unwrap(), PanicStrategy::Unwind);
}
