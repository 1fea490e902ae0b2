//! Logging through the binary: `-v`/`-q` set the level, `RUST_LOG` wins over
//! both, logs go to stderr without terminal escape codes when stderr is not a terminal.
//! (Plugin log lines carrying the plugin id across the `.so` boundary: plugin_logging.rs.)

mod common;

fn levels(stderr: &str) -> (usize, usize) {
    let debug = stderr.lines().filter(|l| l.contains(" DEBUG ")).count();
    let info = stderr.lines().filter(|l| l.contains(" INFO ")).count();
    (debug, info)
}

#[test]
fn verbosity_flags_and_rust_log_choose_what_reaches_stderr() {
    // Loading the plugin folder logs one debug line per plugin file.
    let quiet_default = common::seahelm(&["plugins"]);
    assert_eq!(quiet_default.status.code(), Some(0));
    assert_eq!(
        levels(&common::stderr(&quiet_default)),
        (0, 0),
        "default is warn"
    );

    let vv = common::seahelm(&["-vv", "plugins"]);
    let err = common::stderr(&vv);
    let (debug, _) = levels(&err);
    assert!(
        debug >= 7,
        "-vv shows the debug lines of the 7 standard plugin files:\n{err}"
    );
    assert!(err.contains("seahelm_host::registry"), "{err}");
    assert!(
        !err.contains('\u{1b}'),
        "no ANSI escape codes in a pipe:\n{err}"
    );
    // Logs never go to stdout: the catalogue stays parseable.
    assert!(!common::stdout(&vv).contains(" DEBUG "));

    let q = common::seahelm_cmd(&["-q", "-vv", "plugins"])
        .output()
        .expect("seahelm runs");
    assert_eq!(levels(&common::stderr(&q)), (0, 0), "-q wins over -v");

    let env = common::seahelm_cmd(&["-q", "plugins"])
        .env("RUST_LOG", "seahelm_host::registry=debug")
        .output()
        .expect("seahelm runs");
    let err = common::stderr(&env);
    let (debug, _) = levels(&err);
    assert!(debug >= 7, "RUST_LOG wins over -q:\n{err}");
    assert!(
        err.lines()
            .filter(|l| l.contains(" DEBUG "))
            .all(|l| l.contains("seahelm_host::registry")),
        "RUST_LOG's target filter applies:\n{err}"
    );
}

/// A plugin's own log line, written inside its `.so`, reaches the binary's stderr with the
/// plugin id, at the plugin's level: the 1.0 fixture logs "constructed by a 1.0 plugin" at
/// info when `seahelm check` constructs it as the velocity regulator of a vehicle.
#[test]
fn a_plugin_log_line_reaches_stderr_with_the_plugin_id_through_the_binary() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plugins = common::folder_with(&[&common::fixture("old-minor-plugin")]);
    std::fs::create_dir(dir.path().join("vehicles")).expect("mkdir");
    let vehicle = std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml"))
        .expect("the Autosub5 file");
    let line = vehicle
        .lines()
        .position(|l| l.trim() == "plugin: seahelm.regulator.velocity_pid")
        .expect("Autosub5 flies velocity_pid");
    let mut lines: Vec<String> = vehicle.lines().map(str::to_string).collect();
    lines[line] = "    plugin: fixture.regulator.old_minor".to_string();
    assert!(lines[line + 1].trim_start().starts_with("params:"));
    lines[line + 1] = "    params: {}".to_string();
    std::fs::write(
        dir.path().join("vehicles/autosub5.yaml"),
        lines.join("\n") + "\n",
    )
    .expect("write the vehicle");
    std::fs::copy(
        common::root().join("missions/tutorial/three-legs.yaml"),
        dir.path().join("m.yaml"),
    )
    .expect("copy the mission");
    let path = plugins.path().to_str().expect("a UTF-8 path").to_string();
    let check = |extra: &[&str]| {
        let mut args: Vec<&str> = extra.to_vec();
        args.extend(["--plugin-path", path.as_str(), "check", "m.yaml"]);
        let o = common::seahelm_cmd(&args)
            .current_dir(dir.path())
            .output()
            .expect("seahelm runs");
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        common::stderr(&o)
    };
    let err = check(&["-v"]);
    let logged: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("constructed by a 1.0 plugin"))
        .collect();
    assert!(!logged.is_empty(), "{err}");
    for l in logged {
        assert!(l.contains(" INFO "), "{l}");
        assert!(l.contains("seahelm::plugin"), "{l}");
        assert!(l.contains("plugin=\"fixture.regulator.old_minor\""), "{l}");
    }
    // At the default level (warn) the info line is filtered out.
    assert!(!check(&[]).contains("constructed by a 1.0 plugin"));
}
