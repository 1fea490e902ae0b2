//! How a mission error looks: the `FILE:L:C: error: message` line, then the source with the
//! offending span underlined by `^` as wide as the span (else the token); in colour only when
//! stderr is a terminal and `NO_COLOR` is not set.

mod common;

use std::path::{Path, PathBuf};

/// The tutorial mission with the unit of `defaults.depth` written wrong on line 13 and
/// `pitch_min`'s unit dropped on line 16, in `dir`.
fn broken(dir: &Path, edit: (&str, &str)) -> PathBuf {
    let text = std::fs::read_to_string(common::root().join("missions/tutorial/three-legs.yaml"))
        .expect("the tutorial mission");
    let p = dir.join("broken.yaml");
    std::fs::write(&p, text.replace(edit.0, edit.1)).expect("a scratch file");
    p
}

/// The column at which the underline starts, and its width, on the snippet line after the
/// source line `source` (both as printed, the gutter included).
fn underline(stderr: &str, source: &str) -> (usize, usize) {
    let lines: Vec<&str> = stderr.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.ends_with(source))
        .unwrap_or_else(|| panic!("no source line `{source}` in:\n{stderr}"));
    let marks = lines[at + 1];
    let start = marks
        .chars()
        .position(|c| c == '^')
        .unwrap_or_else(|| panic!("no underline in:\n{stderr}"));
    let width = marks.chars().skip(start).take_while(|&c| c == '^').count();
    // The same column of the source line, in characters.
    let src_start = lines[at].chars().count() - source.chars().count();
    (start - src_start, width)
}

#[test]
fn the_span_is_underlined_as_wide_as_it_is() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let vehicles = common::root().join("vehicles").display().to_string();
    let check = |file: &Path| {
        let o = common::seahelm(&[
            "check",
            "--vehicle-dir",
            &vehicles,
            &file.display().to_string(),
        ]);
        assert_eq!(o.status.code(), Some(2));
        common::stderr(&o)
    };
    // A scalar: `-15` at column 14, three characters.
    let f = broken(dir.path(), ("  pitch_min: -15 deg", "  pitch_min: -15"));
    let err = check(&f);
    assert!(
        err.starts_with(&format!(
            "{}:16:14: error: angle `-15` needs a unit",
            f.display()
        )),
        "{err}"
    );
    assert!(!err.contains('\u{1b}'), "no escape codes in a pipe:\n{err}");
    assert_eq!(underline(&err, "  pitch_min: -15"), (13, 3), "{err}");
    // A quantity the pre-launch check refuses: its whole node, `7000 m`, from column 10.
    let f = broken(dir.path(), ("\n  depth: 30 m", "\n  depth: 7000 m"));
    let err = check(&f);
    assert!(
        err.starts_with(&format!("{}:13:10: error: ", f.display())),
        "{err}"
    );
    assert_eq!(underline(&err, "  depth: 7000 m"), (9, 6), "{err}");
    // An unknown key: the key, to the end of its token.
    let f = broken(dir.path(), ("\nauthor:", "\nautor:"));
    let err = check(&f);
    assert!(
        err.starts_with(&format!("{}:8:1: error: ", f.display())),
        "{err}"
    );
    assert_eq!(underline(&err, "autor: Seahelm tutorial"), (0, 5), "{err}");
}

/// Runs `seahelm check FILE` with stderr on a pseudo-terminal; what it printed there.
fn check_on_a_terminal(file: &Path, no_color: bool) -> String {
    let vehicles = common::root().join("vehicles").display().to_string();
    let mut cmd = common::seahelm_cmd(&[
        "check",
        "--vehicle-dir",
        &vehicles,
        &file.display().to_string(),
    ]);
    cmd.env_remove("NO_COLOR");
    if no_color {
        cmd.env("NO_COLOR", "1");
    }
    let (status, text) = common::stderr_on_a_terminal(cmd);
    assert_eq!(status.code(), Some(2));
    text
}

#[test]
fn colour_only_on_a_terminal_and_never_with_no_color() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let f = broken(dir.path(), ("  pitch_min: -15 deg", "  pitch_min: -15"));
    let first = format!(
        "{}:16:14: error: angle `-15` needs a unit, for example \"15 deg\", \"-30 deg\", \"0.2 rad\"",
        f.display()
    );

    let coloured = check_on_a_terminal(&f, false);
    assert!(
        coloured.contains('\u{1b}'),
        "colour on a terminal:\n{coloured}"
    );
    assert!(
        coloured.contains("\u{1b}[1;31merror:\u{1b}[0m"),
        "`error:` in bold red:\n{coloured}"
    );
    let text = common::without_escapes(&coloured);
    assert_eq!(
        text.lines().next(),
        Some(first.as_str()),
        "the same first line"
    );
    assert_eq!(underline(&text, "  pitch_min: -15"), (13, 3), "{text}");

    let uncoloured = check_on_a_terminal(&f, true);
    assert!(
        !uncoloured.contains('\u{1b}'),
        "NO_COLOR turns colour off:\n{uncoloured}"
    );
    assert_eq!(uncoloured, text, "the same text, without the colour");
}

/// `seahelm check` of the tutorial on `vehicle` (a variant of Autosub5's file): the first line
/// of stderr, `FILE:L:C: error: …`, split into the location and the message.
fn first_error(vehicle: &Path) -> (String, String) {
    let mission = common::root().join("missions/tutorial/three-legs.yaml");
    let o = common::seahelm(&[
        "check",
        mission.to_str().unwrap(),
        "--vehicle",
        vehicle.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    let first = err.lines().next().unwrap_or_default().to_string();
    let (at, message) = first
        .split_once(": error: ")
        .unwrap_or_else(|| panic!("no located error: {err}"));
    (at.to_string(), message.to_string())
}

/// A plugin parameter refused while the chain is built is located in the slot it belongs to,
/// even where the same plugin id and parameter name are written in an earlier slot: the
/// second of two no-go strategies, and a regulator's fallback below its primary.
#[test]
fn a_refused_parameter_is_located_in_its_own_slot_not_the_first_with_its_id() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let autosub5 =
        std::fs::read_to_string(common::root().join("vehicles/autosub5.yaml")).expect("vehicle");
    let variant = |name: &str, from: &str, to: &str| {
        assert_eq!(autosub5.matches(from).count(), 1, "{from}");
        let p = dir.path().join(name);
        std::fs::write(&p, autosub5.replace(from, to)).expect("a scratch file");
        p
    };
    let line_of = |p: &Path, needle: &str| {
        let text = std::fs::read_to_string(p).unwrap();
        let (i, l) = text
            .lines()
            .enumerate()
            .find(|(_, l)| l.contains(needle))
            .unwrap_or_else(|| panic!("{needle}"));
        (
            i + 1,
            l.find("margin_m").or_else(|| l.find("kp")).unwrap() + 1,
        )
    };
    let strategies = variant(
        "strategies.yaml",
        "avoidance:\n  - plugin: seahelm.avoidance.min_altitude\n",
        "avoidance:\n  - plugin: seahelm.avoidance.min_altitude\n  \
         - plugin: seahelm.avoidance.no_go_zones\n    params: {look_ahead_m: 300, margin_m: 30}\n  \
         - plugin: seahelm.avoidance.no_go_zones\n    params: {look_ahead_m: 300, margin_m: -30}\n",
    );
    let (at, message) = first_error(&strategies);
    let (line, column) = line_of(&strategies, "margin_m: -30");
    assert_eq!(
        at,
        format!("{}:{line}:{column}", strategies.display()),
        "{message}"
    );
    assert!(message.contains("parameter `margin_m`"), "{message}");

    // The plugin's own refusal names the parameter in its text only: the error is at the
    // fallback's entry, not at the primary's `kp` above it.
    let fallback = variant(
        "fallback.yaml",
        "integral_limit_m: [20.0, 0.0, 0.0] }   # surge PI; sway, heave inactive (Sec. 5.1)\n",
        "integral_limit_m: [20.0, 0.0, 0.0] }   # surge PI; sway, heave inactive (Sec. 5.1)\n    \
         fallback: {plugin: seahelm.regulator.velocity_pid, params: {kp: [-1.0, 0.0, 0.0]}}\n",
    );
    let (at, message) = first_error(&fallback);
    let text = std::fs::read_to_string(&fallback).unwrap();
    let line = 1 + text
        .lines()
        .position(|l| {
            l.trim_start()
                .starts_with("fallback: {plugin: seahelm.regulator")
        })
        .unwrap();
    assert_eq!(at, format!("{}:{line}:5", fallback.display()), "{message}");
    assert!(message.contains("parameter `kp`"), "{message}");
}

/// A strategy the mission adds is located in the mission as the parser kept it: a refused
/// parameter at its key, an unknown plugin at the strategy's item.
#[test]
fn a_mission_strategy_is_refused_at_its_parameter_or_its_item() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let text = std::fs::read_to_string(common::root().join("missions/avoidance/no-go-detour.yaml"))
        .expect("the detour mission");
    let vehicles = common::root().join("vehicles").display().to_string();
    for (from, to, needle, column) in [
        (
            "params: {margin_m: 60}",
            "params: {margin_m: -60}",
            "margin_m: -60",
            16,
        ),
        (
            "- plugin: seahelm.avoidance.visibility_graph",
            "- plugin: seahelm.avoidance.visibility_grap",
            "- plugin: seahelm.avoidance.visibility_grap",
            7,
        ),
    ] {
        assert_eq!(text.matches(from).count(), 1, "{from}");
        let changed = text.replace(from, to);
        let p = dir.path().join("m.yaml");
        std::fs::write(&p, &changed).expect("a scratch file");
        let o = common::seahelm(&["check", "--vehicle-dir", &vehicles, p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
        let line = 1 + changed.lines().position(|l| l.contains(needle)).unwrap();
        let head = format!("{}:{line}:{column}: error: ", p.display());
        let err = common::stderr(&o);
        assert!(err.starts_with(&head), "expected `{head}…` in\n{err}");
    }
}
