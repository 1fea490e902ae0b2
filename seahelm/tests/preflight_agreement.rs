//! One verdict from `seahelm check` and `seahelm run` over a seeded corpus of mutants.
//!
//! A mutator derives missions and vehicle files from the shipped ones (`missions/**.yaml`,
//! `vehicles/*.yaml`) and the malformed corpus (`seahelm/tests/malformed/`): numbers replaced
//! by edge values, lines deleted or duplicated, identifiers swapped, units changed, fault,
//! seabed and abort snippets inserted. For every mutant, `check`'s verdict (the pre-launch
//! function [`seahelm::run::preflight`]) and everything `run` does up to its first tick
//! ([`seahelm::run::prepare`]: load, check, build the simulator, the chain and the flight)
//! must agree: both accept, or both refuse with the same first error location, and every
//! refusal is located (`line:column` ≥ 1). No mutant may panic. Accepted mutants are also
//! flown for a few ticks.
//!
//! The normal suite runs a small slice (200 mutants, seed 1). The big run is
//! `SEAHELM_FUZZ_MUTANTS=20000 SEAHELM_FUZZ_SEED=1 cargo test --release -p seahelm --test
//! preflight_agreement -- --ignored --nocapture` (docs/TESTING.md); the same seed gives the
//! same mutants.

use seahelm::host::{Registry, SearchPath};
use seahelm::run::{preflight, prepare, RunError, RunOptions, Step};
use seahelm_common::rng::Rng;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn yaml_files(dir: &Path, recurse: bool, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() && recurse {
            yaml_files(&p, true, out);
        } else if p.extension().is_some_and(|x| x == "yaml") {
            out.push(p);
        }
    }
}

/// The seed corpus: (name, text) of missions, malformed missions and vehicles, in a fixed
/// order.
struct Corpus {
    missions: Vec<(String, String)>,
    malformed: Vec<(String, String)>,
    vehicles: Vec<(String, String)>,
}

fn corpus() -> Corpus {
    let mut missions = Vec::new();
    yaml_files(&root().join("missions"), true, &mut missions);
    let mut malformed = Vec::new();
    yaml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/malformed"),
        false,
        &mut malformed,
    );
    let mut vehicles = Vec::new();
    yaml_files(&root().join("vehicles"), false, &mut vehicles);
    let read = |p: &PathBuf| {
        (
            p.file_stem().unwrap().to_string_lossy().to_string(),
            std::fs::read_to_string(p).unwrap(),
        )
    };
    Corpus {
        missions: missions.iter().map(read).collect(),
        malformed: malformed.iter().map(read).collect(),
        vehicles: vehicles.iter().map(read).collect(),
    }
}

/// Values a number may be replaced by (as YAML text, `{}` is the original number).
const NUMBERS: &[&str] = &[
    "0", "-1", "2", "12", "89.5", "-90.5", "1e9", "-1e9", ".nan", ".inf", "-.inf", "0.5", "7000",
    "2100", "-{}", "{}0", "{}000", "{}.5",
];

/// Identifiers a word may be replaced by.
const WORDS: &[&str] = &[
    "track_following",
    "track_following_strafe",
    "flight_depth",
    "hover_depth",
    "frontal_disabled",
    "heading_hold",
    "integral_los",
    "seahelm.guidance.nowhere",
    "seahelm.regulator.pid_velocity",
    "autosub5",
    "ah1",
    "alr",
    "remus100",
    "depth",
    "dvl",
    "gps",
    "usbl",
    "abort",
    "emergency",
    "surface",
    "seabed.csv",
];

/// Snippets inserted at the end of a mission's `simulation:` section (or as one).
const SIM_SNIPPETS: &[&str] = &[
    "  faults:\n    - {at: 1 min, fault: {actuator_dead: {index: 12}}}\n",
    "  faults:\n    - {at: -5 s, fault: {leak: {}}}\n",
    "  faults:\n    - {at: 1 min, fault: {actuator_reduced: {index: 0, factor: 2}}}\n",
    "  faults:\n    - {at: 1 min, fault: {actuator_stuck: {index: 1, value: 40}}}\n",
    "  faults:\n    - {at: 1 min, fault: {sensor_dropout: {sensor: usbl}}}\n",
    "  faults:\n    - {at: 1 min, fault: {plugin_fault: {plugin: nowhere}}}\n",
    "  faults:\n    - {at: 1 min, fault: {plugin_fault: {plugin: track_following}}}\n",
    "  seabed:\n    grid: {file: seabed.csv}\n",
    "  seabed:\n    grid: {file: missing.csv}\n",
    "  current:\n    profile:\n      - {depth: 10 m, speed: 0.1 m/s, towards: 0 deg}\n      - {depth: 5 m, speed: 0.1 m/s, towards: 0 deg}\n",
];

const UNITS: &[(&str, &str)] = &[
    (" m", " km"),
    (" m/s", " kn"),
    (" deg", " rad"),
    (" s", " h"),
    (" min", " s"),
    (" m", ""),
];

/// One mutation of `text`, chosen by `rng`: the first of up to eight tries that changes it.
fn mutate(text: &str, rng: &mut Rng, is_mission: bool) -> String {
    let mut out = String::new();
    for _ in 0..8 {
        out = mutate_once(text, rng, is_mission);
        if out.trim_end() != text.trim_end() {
            break;
        }
    }
    out
}

fn mutate_once(text: &str, rng: &mut Rng, is_mission: bool) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let pick = |rng: &mut Rng, n: usize| (rng.next_u64() % n.max(1) as u64) as usize;
    // Lines with content (not blank, not a whole-line comment).
    let content: Vec<usize> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(i, _)| i)
        .collect();
    if content.is_empty() {
        return format!("{text}\n");
    }
    let i = content[pick(rng, content.len())];
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let op = pick(rng, if is_mission { 7 } else { 5 });
    match op {
        // A number replaced by an edge value.
        0 | 1 => {
            let numbers = number_spans(&out[i]);
            if let Some(&(s, e)) = numbers.get(pick(rng, numbers.len().max(1))) {
                let orig = out[i][s..e].to_string();
                let with = NUMBERS[pick(rng, NUMBERS.len())].replace("{}", &orig);
                out[i].replace_range(s..e, &with);
            } else {
                out.remove(i);
            }
        }
        // A line deleted.
        2 => {
            out.remove(i);
        }
        // A line duplicated.
        3 => {
            let l = out[i].clone();
            out.insert(i, l);
        }
        // A word replaced by another identifier.
        4 => {
            let words = word_spans(&out[i]);
            if let Some(&(s, e)) = words.get(pick(rng, words.len().max(1))) {
                out[i].replace_range(s..e, WORDS[pick(rng, WORDS.len())]);
            }
        }
        // A unit changed.
        5 => {
            let (from, to) = UNITS[pick(rng, UNITS.len())];
            if let Some(k) = out[i].find(from) {
                out[i].replace_range(k..k + from.len(), to);
            }
        }
        // A simulation snippet or an abort branch added.
        _ => {
            let mut t = out.join("\n");
            let k = pick(rng, SIM_SNIPPETS.len() + 2);
            if k == SIM_SNIPPETS.len() {
                t.push_str("\nabort:\n  dive: {depth: 40 m}\n");
            } else if k == SIM_SNIPPETS.len() + 1 {
                t.push_str("\nabort:\n  hold_position: {duration: 1 min}\n");
            } else if let Some(at) = t.find("\nsimulation:\n") {
                t.insert_str(at + "\nsimulation:\n".len(), SIM_SNIPPETS[k]);
            } else {
                t.push_str("\nsimulation:\n");
                t.push_str(SIM_SNIPPETS[k]);
            }
            return t;
        }
    }
    let mut t = out.join("\n");
    t.push('\n');
    t
}

/// Byte spans of the numbers on a line (outside a trailing comment).
fn number_spans(line: &str) -> Vec<(usize, usize)> {
    let code = line.split(" #").next().unwrap_or(line);
    let b = code.as_bytes();
    let mut v = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let after_ident = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_ident {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e') {
                i += 1;
            }
            v.push((s, i));
        } else {
            i += 1;
        }
    }
    v
}

/// Byte spans of identifier-like words in value position (after `: `).
fn word_spans(line: &str) -> Vec<(usize, usize)> {
    let code = line.split(" #").next().unwrap_or(line);
    let b = code.as_bytes();
    let mut v = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_alphabetic() && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                i += 1;
            }
            if code[..s].trim_end().ends_with(':') {
                v.push((s, i));
            }
        } else {
            i += 1;
        }
    }
    v
}

/// A verdict: accepted, or the first error's `file:line:column`.
#[derive(Debug, Clone, PartialEq)]
enum Verdict {
    Accept,
    Refuse { at: String, located: bool },
}

fn refusal(e: &seahelm::mission::MissionError, dir: &Path) -> Verdict {
    let file = e
        .file
        .strip_prefix(dir)
        .unwrap_or(&e.file)
        .display()
        .to_string();
    Verdict::Refuse {
        at: format!("{file}:{}:{}", e.line, e.column),
        located: e.line >= 1 && e.column >= 1,
    }
}

/// With `SEAHELM_FUZZ_KEEP=DIR`, a copy of the judged mutant's folder (`m.yaml`,
/// `seabed.csv`, `vehicles/`) in DIR, to look at it or give it to `seahelm check`.
fn keep(from: &Path) {
    let Some(to) = std::env::var_os("SEAHELM_FUZZ_KEEP") else {
        return;
    };
    let to = Path::new(&to);
    std::fs::create_dir_all(to.join("vehicles")).expect("SEAHELM_FUZZ_KEEP folder");
    for rel in ["m.yaml", "seabed.csv"] {
        std::fs::copy(from.join(rel), to.join(rel)).expect("copy the mutant");
    }
    for e in std::fs::read_dir(from.join("vehicles")).expect("the mutant's vehicles") {
        let e = e.expect("a vehicle file");
        std::fs::copy(e.path(), to.join("vehicles").join(e.file_name())).expect("copy");
    }
}

/// What went wrong with one mutant.
#[derive(Debug, Default)]
struct Tally {
    mutants: usize,
    accepted: usize,
    refused: usize,
    panics: Vec<String>,
    unlocated: Vec<String>,
    disagreements: Vec<String>,
}

/// Builds and judges `n` mutants from `seed`.
/// `only`: judge that one mutant (still generating every one before it).
fn judge(n: usize, seed: u64, only: Option<usize>) -> Tally {
    let corpus = corpus();
    let registry = Registry::load(&SearchPath::standard(&[])).expect("the standard plugins");
    let mut rng = Rng::new(seed, 0xF022);
    let mut tally = Tally::default();
    let grid = "0,-5000,5000\n-5000,80,80\n5000,80,80\n";
    for k in 0..n {
        let pick = |rng: &mut Rng, n: usize| (rng.next_u64() % n as u64) as usize;
        // Seven in ten from the shipped missions, the rest from the malformed corpus.
        let from = if pick(&mut rng, 10) < 7 {
            &corpus.missions
        } else {
            &corpus.malformed
        };
        let (mname, mtext) = &from[pick(&mut rng, from.len())];
        let dir = tempfile::tempdir().expect("temp dir");
        let vdir = dir.path().join("vehicles");
        std::fs::create_dir(&vdir).unwrap();
        std::fs::write(dir.path().join("seabed.csv"), grid).unwrap();
        // Mutate the mission, or one vehicle (once or twice).
        let times = 1 + pick(&mut rng, 2);
        let mut mission = mtext.clone();
        let target = pick(&mut rng, 10);
        let mut vehicles = corpus.vehicles.clone();
        for _ in 0..times {
            if target < 7 {
                mission = mutate(&mission, &mut rng, true);
            } else {
                let v = pick(&mut rng, vehicles.len());
                vehicles[v].1 = mutate(&vehicles[v].1, &mut rng, false);
            }
        }
        for (name, text) in &vehicles {
            std::fs::write(vdir.join(format!("{name}.yaml")), text).unwrap();
        }
        if only.is_some_and(|o| o != k) {
            continue;
        }
        let mpath = dir.path().join("m.yaml");
        std::fs::write(&mpath, &mission).unwrap();
        if only.is_some() {
            keep(dir.path());
        }
        let label = format!("mutant {k} (seed {seed}) of {mname}");
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let check = match preflight(&mpath, None, &[], &registry) {
                Ok(_) => Verdict::Accept,
                Err(errors) => refusal(&errors[0], dir.path()),
            };
            let mut opts = RunOptions::new(&mpath);
            opts.seed = 1;
            let run = match prepare(&opts, &registry) {
                Ok((_, mut flight)) => {
                    // A few ticks: an accepted mutant flies.
                    for _ in 0..20 {
                        if let Step::Finished(_) = flight.step(&mut |_| {}, &mut |_| {}) {
                            break;
                        }
                    }
                    Verdict::Accept
                }
                Err(RunError::Preflight(errors)) => refusal(&errors[0], dir.path()),
                Err(RunError::Mission(e)) => refusal(&e, dir.path()),
                Err(e) => Verdict::Refuse {
                    at: format!("(unlocated) {e}"),
                    located: false,
                },
            };
            (check, run)
        }));
        tally.mutants += 1;
        match outcome {
            Err(_) => tally.panics.push(label),
            Ok((check, run)) => {
                if check != run {
                    tally
                        .disagreements
                        .push(format!("{label}: check {check:?}, run {run:?}"));
                }
                match check {
                    Verdict::Accept => tally.accepted += 1,
                    Verdict::Refuse { at, located } => {
                        tally.refused += 1;
                        if !located {
                            tally.unlocated.push(format!("{label}: {at}"));
                        }
                    }
                }
            }
        }
    }
    tally
}

fn report(t: &Tally) -> String {
    format!(
        "{} mutants: {} accepted, {} refused; {} panics, {} unlocated, {} disagreements\n{}",
        t.mutants,
        t.accepted,
        t.refused,
        t.panics.len(),
        t.unlocated.len(),
        t.disagreements.len(),
        t.panics
            .iter()
            .chain(&t.unlocated)
            .chain(&t.disagreements)
            .take(40)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    )
}

fn assert_clean(t: &Tally) {
    let r = report(t);
    println!("{r}");
    assert!(
        t.panics.is_empty() && t.unlocated.is_empty() && t.disagreements.is_empty(),
        "{r}"
    );
    // The mutator is productive: both verdicts occur (over any real number of mutants).
    assert!(t.mutants < 100 || (t.accepted > 0 && t.refused > 0), "{r}");
}

#[test]
fn check_and_run_agree_on_a_seeded_slice_of_mutants() {
    assert_clean(&judge(200, 1, None));
}

#[test]
fn the_mutator_is_deterministic() {
    let text = std::fs::read_to_string(root().join("missions/tutorial/three-legs.yaml")).unwrap();
    let run = |seed| {
        let mut rng = Rng::new(seed, 0xF022);
        (0..50)
            .map(|_| mutate(&text, &mut rng, true))
            .collect::<Vec<_>>()
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7), run(8));
    // Every mutant differs from its seed text.
    assert!(run(7).iter().all(|m| m.trim_end() != text.trim_end()));
}

/// The big run: `SEAHELM_FUZZ_MUTANTS` mutants (default 20000) from `SEAHELM_FUZZ_SEED`
/// (default 1); `SEAHELM_FUZZ_ONLY=K` judges mutant K alone, to reproduce it, and with
/// `SEAHELM_FUZZ_KEEP=DIR` leaves a copy of its files in DIR.
#[test]
#[ignore = "the big run: minutes; see docs/TESTING.md"]
fn check_and_run_agree_on_the_big_run() {
    let n = std::env::var("SEAHELM_FUZZ_MUTANTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    let seed = std::env::var("SEAHELM_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let only = std::env::var("SEAHELM_FUZZ_ONLY")
        .ok()
        .and_then(|s| s.parse().ok());
    assert_clean(&judge(n, seed, only));
}
