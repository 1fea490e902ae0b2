//! Logging through the binary (issue 5, item 3): `-v`/`-q` set the level, `RUST_LOG` wins over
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
    assert!(err.contains("seahelm::plugins::registry"), "{err}");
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
        .env("RUST_LOG", "seahelm::plugins::registry=debug")
        .output()
        .expect("seahelm runs");
    let err = common::stderr(&env);
    let (debug, _) = levels(&err);
    assert!(debug >= 7, "RUST_LOG wins over -q:\n{err}");
    assert!(
        err.lines()
            .filter(|l| l.contains(" DEBUG "))
            .all(|l| l.contains("seahelm::plugins::registry")),
        "RUST_LOG's target filter applies:\n{err}"
    );
}
