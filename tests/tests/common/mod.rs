//! Shared helpers for the workspace tests: building the fixture plugins, finding the
//! `seahelm` binary, and scratch folders.
//!
//! Fixture plugins (tests/fixtures/*) are separate workspaces. They are built here, by the
//! tests themselves, with
//! `cargo build --manifest-path tests/fixtures/NAME/Cargo.toml --target-dir target/fixtures`,
//! so a fresh clone needs no extra step, and their `.so` files land in `target/fixtures`,
//! where the default plugin search path never looks.

#![allow(dead_code)] // each test file uses a different subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;

/// The workspace root (the parent of the `tests` crate).
pub fn root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .expect("the tests crate sits in the workspace root")
        .to_path_buf()
}

/// Folder the fixtures are built into.
pub fn fixtures_target() -> PathBuf {
    root().join("target").join("fixtures")
}

static BUILT: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Builds fixture `name` (a folder of tests/fixtures) once per test process and returns the
/// path of its `.so`. The lock serialises builds between the threads of one test binary;
/// cargo's own lock on the target folder serialises them between processes.
pub fn fixture(name: &str) -> PathBuf {
    let mut built = BUILT.lock().unwrap_or_else(|p| p.into_inner());
    let manifest = root().join("tests/fixtures").join(name).join("Cargo.toml");
    let lib = lib_name(&manifest);
    let so = fixtures_target().join("debug").join(&lib);
    if !built.iter().any(|b| b == name) {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let out = Command::new(cargo)
            .arg("build")
            .arg("--quiet")
            .arg("--manifest-path")
            .arg(&manifest)
            .arg("--target-dir")
            .arg(fixtures_target())
            .output()
            .expect("cargo can be run");
        assert!(
            out.status.success(),
            "building fixture {name} failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            so.is_file(),
            "fixture {name} built but {} is missing",
            so.display()
        );
        built.push(name.to_string());
    }
    so
}

/// `lib<crate_name>.so` from the `name = "..."` line of a fixture manifest.
fn lib_name(manifest: &Path) -> String {
    let text = std::fs::read_to_string(manifest).expect("fixture manifest is readable");
    let name = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("name = \""))
        .and_then(|r| r.strip_suffix('"'))
        .expect("fixture manifest has a package name");
    format!("lib{}.so", name.replace('-', "_"))
}

/// A fresh scratch folder (mode 0700, removed on drop) holding copies of `files`.
pub fn folder_with(files: &[&Path]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temp folder can be made");
    for f in files {
        std::fs::copy(f, dir.path().join(f.file_name().expect("a file name")))
            .expect("the fixture can be copied");
    }
    dir
}

/// The `seahelm` binary built beside this test (target/<profile>/seahelm).
pub fn seahelm_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows its own path");
    // target/<profile>/deps/<test> → target/<profile>/seahelm
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("the test executable is in target/<profile>/deps");
    let bin = profile_dir.join("seahelm");
    assert!(
        bin.is_file(),
        "{} is missing: build it first, as the README says \
         (`cargo build --release --workspace && cargo test --release --workspace`)",
        bin.display()
    );
    bin
}

/// Runs `seahelm ARGS` with no `SEAHELM_PLUGIN_PATH` and no `RUST_LOG` from the caller.
pub fn seahelm(args: &[&str]) -> Output {
    seahelm_cmd(args).output().expect("seahelm runs")
}

pub fn seahelm_cmd(args: &[&str]) -> Command {
    let mut c = Command::new(seahelm_bin());
    c.args(args)
        .env_remove("SEAHELM_PLUGIN_PATH")
        .env_remove("RUST_LOG");
    c
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `--plugin-path DIR` as two arguments.
pub fn plugin_path(dir: &Path) -> [String; 2] {
    ["--plugin-path".to_string(), dir.display().to_string()]
}

/// Event kinds that mean a behaviour ran out of time: its own `timeout` of (1)
/// (`behaviour_timeout`, which counts as success unless `on_timeout: failure`, so the
/// mission's outcome alone does not show it) and a `timeout` decorator halting its child.
/// Taken from the events' own names, not copied.
pub fn timeout_kinds() -> [&'static str; 2] {
    use seahelm::events::{EndStatus, Event, NodeId};
    let node = NodeId(0);
    [
        Event::BehaviourTimeout {
            node,
            counted_as: EndStatus::Success,
        }
        .kind(),
        Event::TimeoutExpired { node, after_s: 0.0 }.kind(),
    ]
}

/// `(kind, detail)` of every event in `events` that says a behaviour timed out.
pub fn timeouts<'a>(events: impl IntoIterator<Item = (&'a str, &'a str)>) -> Vec<String> {
    let kinds = timeout_kinds();
    events
        .into_iter()
        .filter(|(k, _)| kinds.contains(k))
        .map(|(k, d)| format!("{k}: {d}"))
        .collect()
}

/// Asserts that no behaviour of the run whose `summary.json` is `summary` timed out. Every
/// test that flies a whole mission calls this: a leg that times out still lets the mission
/// complete, so only the events show that it never reached its goal.
pub fn assert_no_timeouts(summary: &serde_json::Value, what: &str) {
    let events = summary["events"]
        .as_array()
        .unwrap_or_else(|| panic!("{what}: summary.json has no events list: {summary}"));
    let found = timeouts(events.iter().map(|e| {
        (
            e["kind"].as_str().unwrap_or(""),
            e["detail"].as_str().unwrap_or(""),
        )
    }));
    assert!(
        found.is_empty(),
        "{what}: behaviours timed out instead of reaching their goals:\n{}",
        found.join("\n")
    );
}

/// [`assert_no_timeouts`] for a flight driven in process ([`seahelm::run::Flight`]), on the
/// events its step callback received.
pub fn assert_no_timeout_events(
    flight: &seahelm::run::Flight,
    events: &[seahelm::events::TimedEvent],
    what: &str,
) {
    use seahelm::events::Event;
    let found: Vec<String> = events
        .iter()
        .filter(|e| {
            matches!(
                e.event,
                Event::BehaviourTimeout { .. } | Event::TimeoutExpired { .. }
            )
        })
        .map(|e| {
            let r = flight.record(e);
            format!("{}: {}", r.kind, r.detail)
        })
        .collect();
    assert!(
        found.is_empty(),
        "{what}: behaviours timed out instead of reaching their goals:\n{}",
        found.join("\n")
    );
}

/// A run's `telemetry.csv`: column name → values (NaN where empty), plus the behaviour name
/// of each row.
pub struct Table {
    pub cols: std::collections::HashMap<String, Vec<f64>>,
    pub behaviour: Vec<String>,
}

impl Table {
    pub fn read(csv_path: &Path) -> Table {
        let mut rd = csv::Reader::from_path(csv_path)
            .unwrap_or_else(|e| panic!("{}: {e}", csv_path.display()));
        let headers: Vec<String> = rd
            .headers()
            .expect("a header")
            .iter()
            .map(str::to_string)
            .collect();
        let b = headers
            .iter()
            .position(|h| h == "helm.behaviour")
            .expect("a helm.behaviour column");
        let mut cols: std::collections::HashMap<String, Vec<f64>> =
            headers.iter().map(|h| (h.clone(), Vec::new())).collect();
        let mut behaviour = Vec::new();
        for r in rd.records() {
            let r = r.expect("a complete row");
            for (h, cell) in headers.iter().zip(r.iter()) {
                if let Some(c) = cols.get_mut(h) {
                    c.push(cell.parse().unwrap_or(f64::NAN));
                }
            }
            behaviour.push(r[b].to_string());
        }
        Table { cols, behaviour }
    }

    pub fn col(&self, name: &str) -> &[f64] {
        self.cols
            .get(name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    /// The simulator's cross-track error on each row: its true position against the row's
    /// track S→D, m, with the sign of `guidance.cross_track_m` (positive to starboard).
    pub fn true_cross_track(&self) -> Vec<f64> {
        let (n, e) = (self.col("truth.north_m"), self.col("truth.east_m"));
        let (sn, se) = (
            self.col("goal.start_north_m"),
            self.col("goal.start_east_m"),
        );
        let (dn, de) = (self.col("goal.dest_north_m"), self.col("goal.dest_east_m"));
        (0..n.len())
            .map(|i| {
                let (tn, te) = (dn[i] - sn[i], de[i] - se[i]);
                ((e[i] - se[i]) * tn - (n[i] - sn[i]) * te) / tn.hypot(te)
            })
            .collect()
    }

    /// Horizontal distance between the navigation's estimate and the truth on each row, m.
    pub fn position_error(&self) -> Vec<f64> {
        let (tn, te) = (self.col("truth.north_m"), self.col("truth.east_m"));
        let (nn, ne) = (
            self.col("navigation.north_m"),
            self.col("navigation.east_m"),
        );
        (0..tn.len())
            .map(|i| (nn[i] - tn[i]).hypot(ne[i] - te[i]))
            .collect()
    }

    /// The simulator's depth against the depth demand after reactive avoidance (6), m.
    pub fn true_depth_error(&self) -> Vec<f64> {
        let (demand, depth) = (self.col("goal.safe_depth_m"), self.col("truth.depth_m"));
        demand.iter().zip(depth).map(|(d, z)| d - z).collect()
    }
}

/// The largest |x| over `rows` of `v` (NaN rows, where a value is inactive, are skipped).
pub fn largest_abs(v: &[f64], rows: impl IntoIterator<Item = usize>) -> f64 {
    rows.into_iter()
        .map(|i| v[i].abs())
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

/// Runs `cmd` with its stderr on a pseudo-terminal of 160 columns (stdout discarded); its exit
/// status and what it printed on the terminal, with `\r\n` as `\n`.
pub fn stderr_on_a_terminal(mut cmd: Command) -> (std::process::ExitStatus, String) {
    use std::io::Read;
    use std::os::fd::{FromRawFd, OwnedFd};
    let (mut master, mut slave) = (-1, -1);
    let size = libc::winsize {
        ws_row: 40,
        ws_col: 160,
        ws_xpixel: 0,
        ws_ypixel: 0,
    };
    // SAFETY: openpty writes two descriptors into the integers passed; the name and termios
    // arguments may be null, the window size is read for the call only.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            &size,
        )
    };
    assert_eq!(rc, 0, "a pseudo-terminal can be opened");
    // SAFETY: both descriptors were just opened by openpty and are owned here alone.
    let (master, slave) = unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) };
    let mut child = cmd
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::from(slave))
        .spawn()
        .expect("the command starts");
    // Our copy of the slave must be closed for the master to end once the child has exited.
    drop(cmd);
    let mut master = std::fs::File::from(master);
    let mut text = Vec::new();
    let mut buf = [0u8; 4096];
    // Read while the child runs (a full terminal buffer would block it); EIO once it is gone.
    loop {
        match master.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => text.extend_from_slice(&buf[..n]),
        }
    }
    let status = child.wait().expect("the command ends");
    (status, String::from_utf8_lossy(&text).replace("\r\n", "\n"))
}

/// `text` without ANSI escape sequences (`ESC [ … letter`).
pub fn without_escapes(text: &str) -> String {
    let mut out = String::new();
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for d in chars.by_ref() {
                if d.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// `mission`'s text with its `vehicle:` line naming the file `vehicle` instead, so that a
/// variant of the mission flies from a scratch folder. Panics unless the text has exactly one
/// such line.
pub fn with_vehicle(mission: &str, vehicle: &Path) -> String {
    let lines: Vec<&str> = mission
        .lines()
        .filter(|l| l.starts_with("vehicle:"))
        .collect();
    assert_eq!(lines.len(), 1, "one `vehicle:` line in:\n{mission}");
    mission.replacen(lines[0], &format!("vehicle: {}", vehicle.display()), 1)
}

/// `mission`'s text with the shipped vehicle it names (`vehicle: NAME`) given by the absolute
/// path of `vehicles/NAME.yaml`.
pub fn with_shipped_vehicle(mission: &str) -> String {
    let name = mission
        .lines()
        .find_map(|l| l.strip_prefix("vehicle:"))
        .map(str::trim)
        .unwrap_or_else(|| panic!("no `vehicle:` line in:\n{mission}"));
    let file = root().join("vehicles").join(format!("{name}.yaml"));
    with_vehicle(mission, &file)
}

/// `seahelm run MISSION --out OUT EXTRA...`.
pub fn run_mission(mission: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        mission.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ];
    args.extend_from_slice(extra);
    seahelm(&args)
}
