//! Every loader failure docs/PLUGIN_API.md lists is a clear message naming the file, exit
//! status 2, and never a panic.

mod common;

use seahelm::host::{sha256_hex, PluginLoadError, Registry, SearchPath};
use serde_json::json;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

/// `seahelm plugins --plugin-path DIR`; asserts exit 2 and no panic, returns stderr.
fn refused(dir: &Path) -> String {
    let pp = common::plugin_path(dir);
    let out = common::seahelm(&["plugins", &pp[0], &pp[1]]);
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        common::stdout(&out).is_empty(),
        "nothing is listed on failure"
    );
    err
}

fn system_libm() -> PathBuf {
    // The system's maths library, found the way the dynamic loader finds it.
    let out = std::process::Command::new("ldconfig").arg("-p").output();
    let from_ldconfig = out.ok().and_then(|o| {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter(|l| l.trim_start().starts_with("libm.so.6"))
            .find_map(|l| l.split("=> ").nth(1).map(|p| PathBuf::from(p.trim())))
    });
    from_ldconfig
        .filter(|p| p.is_file())
        .or_else(|| Some(PathBuf::from("/lib/x86_64-linux-gnu/libm.so.6")).filter(|p| p.is_file()))
        .expect("the system has a libm.so.6")
}

#[test]
fn a_foreign_shared_library_in_plugin_path_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(system_libm(), dir.path().join("libm.so")).unwrap();
    let err = refused(dir.path());
    assert!(err.contains("libm.so"), "names the file: {err}");
    assert!(err.contains("not a Seahelm plugin"), "{err}");
}

#[test]
fn a_file_that_is_not_a_shared_library_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("notes.so"), "not an ELF file\n").unwrap();
    let err = refused(dir.path());
    assert!(
        err.contains("notes.so") && err.contains("cannot be loaded"),
        "{err}"
    );
}

#[test]
fn a_world_writable_plugin_file_is_refused_saying_so() {
    let dir = common::folder_with(&[&common::fixture("pd-plugin")]);
    let so = dir.path().join("libseahelm_fixture_pd.so");
    std::fs::set_permissions(&so, std::fs::Permissions::from_mode(0o666)).unwrap();
    let err = refused(dir.path());
    assert!(err.contains("libseahelm_fixture_pd.so"), "{err}");
    assert!(err.contains("world-writable"), "{err}");
}

#[test]
fn a_plugin_in_a_world_writable_folder_is_refused_saying_so() {
    let dir = common::folder_with(&[&common::fixture("pd-plugin")]);
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o777)).unwrap();
    let err = refused(dir.path());
    assert!(
        err.contains("world-writable") && err.contains("folder"),
        "{err}"
    );
}

#[test]
fn the_same_id_in_two_files_is_refused_naming_both() {
    let so = common::fixture("pd-plugin");
    let a = common::folder_with(&[&so]);
    let b = common::folder_with(&[&so]);
    let err = Registry::load(&SearchPath::only(&[a.path().into(), b.path().into()])).unwrap_err();
    let PluginLoadError::DuplicateId { id, first, second } = &err else {
        panic!("expected a duplicate id, got {err}");
    };
    assert_eq!(id, "fixture.regulator.pd");
    assert!(
        first.starts_with(a.path()) && second.starts_with(b.path()),
        "{err}"
    );

    let (pa, pb) = (common::plugin_path(a.path()), common::plugin_path(b.path()));
    let out = common::seahelm(&["plugins", &pa[0], &pa[1], &pb[0], &pb[1]]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        common::stderr(&out).contains("two files"),
        "{}",
        common::stderr(&out)
    );
}

#[test]
fn the_same_folder_named_twice_is_not_a_duplicate() {
    let dir = common::folder_with(&[&common::fixture("pd-plugin")]);
    let p = dir.path().to_path_buf();
    let reg = Registry::load(&SearchPath::only(&[p.clone(), p])).unwrap();
    assert_eq!(reg.catalogue().len(), 1);
}

fn fixtures() -> (tempfile::TempDir, Registry) {
    let dir = common::folder_with(&[
        &common::fixture("pd-plugin"),
        &common::fixture("old-minor-plugin"),
        &common::fixture("panicking-plugin"),
    ]);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();
    (dir, reg)
}

#[test]
fn an_unknown_id_lists_the_nearest_ids() {
    let (_dir, reg) = fixtures();
    let err = reg
        .new_regulator("fixture.regulator.dp", &json!({}))
        .unwrap_err();
    let PluginLoadError::UnknownId { nearest, .. } = &err else {
        panic!("expected an unknown id, got {err}");
    };
    assert_eq!(nearest[0], "fixture.regulator.pd", "{err}");
    assert!(
        err.to_string()
            .contains("did you mean `fixture.regulator.pd`"),
        "{err}"
    );
}

#[test]
fn a_foreign_library_beside_the_executable_is_skipped_and_named_when_an_id_is_missing() {
    // The executable's own folder is a default folder: a foreign library there is no
    // error, but the error for an id nobody exports says it was skipped, and why.
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(system_libm(), dir.path().join("libm.so")).unwrap();
    let exe = dir.path().join("seahelm");
    let reg = Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).unwrap();
    let err = reg
        .new_regulator("seahelm.control.pid", &json!({}))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no regulator plugin `seahelm.control.pid`")
            && err.contains("files skipped as not loadable")
            && err.contains("libm.so")
            && err.contains("not a Seahelm plugin"),
        "{err}"
    );
}

#[test]
fn asking_for_the_wrong_kind_names_both_kinds() {
    let (_dir, reg) = fixtures();
    let err = reg
        .new_guidance("fixture.regulator.pd", &json!({}))
        .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("regulator plugin, not a guidance plugin"),
        "{text}"
    );
}

#[test]
fn an_out_of_range_parameter_is_named_with_its_unit_and_range() {
    let (_dir, reg) = fixtures();
    let err = reg
        .new_regulator("fixture.regulator.pd", &json!({"kp": -1}))
        .unwrap_err();
    assert!(
        matches!(err, PluginLoadError::InvalidParameter { .. }),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("fixture.regulator.pd") && text.contains("libseahelm_fixture_pd.so"),
        "{text}"
    );
    assert!(text.contains("`kp`") && text.contains("N·s/m"), "{text}");
    assert!(text.contains("[0.0, 10000.0]"), "{text}");
}

#[test]
fn an_unknown_parameter_suggests_the_right_name() {
    let (_dir, reg) = fixtures();
    let err = reg
        .new_regulator("fixture.regulator.pd", &json!({"max_force": 10}))
        .unwrap_err();
    assert!(
        err.to_string().contains("did you mean `max_force_n`"),
        "{err}"
    );
}

#[test]
fn the_plugins_own_rejection_is_passed_through() {
    // k_p = 0 and k_d = 1 are each in range; the plugin refuses the combination.
    let (_dir, reg) = fixtures();
    let err = reg
        .new_regulator("fixture.regulator.pd", &json!({"kp": 0, "kd": 1}))
        .unwrap_err();
    assert!(
        matches!(err, PluginLoadError::InvalidParameter { .. }),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("`kd`") && text.contains("must be 0 when `kp` is 0"),
        "{text}"
    );
}

#[test]
fn a_sha256_pin_is_checked_against_the_file() {
    let (dir, reg) = fixtures();
    let so = dir.path().join("libseahelm_fixture_pd.so");
    // An independent implementation, when the system has one.
    if let Ok(out) = std::process::Command::new("sha256sum").arg(&so).output() {
        let theirs = String::from_utf8_lossy(&out.stdout);
        assert_eq!(
            theirs.split_whitespace().next(),
            Some(sha256_hex(&so).unwrap().as_str())
        );
    }
    let good = sha256_hex(&so).unwrap();
    reg.verify_pin("fixture.regulator.pd", &good).unwrap();

    let mut wrong = good.clone().into_bytes();
    wrong[0] = if wrong[0] == b'0' { b'1' } else { b'0' };
    let wrong = String::from_utf8(wrong).unwrap();
    let err = reg.verify_pin("fixture.regulator.pd", &wrong).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, PluginLoadError::PinMismatch { .. }), "{text}");
    assert!(
        text.contains(&wrong) && text.contains(&good) && text.contains("libseahelm_fixture_pd.so"),
        "{text}"
    );
    assert!(seahelm::cli::Status::from(&err) as u8 == 2);
}

#[test]
fn a_missing_plugin_path_folder_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let err = refused(&dir.path().join("nope"));
    assert!(err.contains("nope"), "{err}");
}
