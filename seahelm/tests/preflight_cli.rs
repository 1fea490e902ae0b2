//! `seahelm check` and `seahelm run` give one verdict, through the real binary: each mission
//! or vehicle below is refused by both with exit status 2 and the same first line,
//! `FILE:L:C: error: …` at the start of the line, located where the bad value is written.
//! Each is derived from a shipped mission and a shipped vehicle file, changed in one place.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// `text` with `from` replaced by `to`, which must occur exactly once.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur once; the shipped file changed shape, update this test"
    );
    text.replacen(from, to, 1)
}

/// The 1-based line and column of the one occurrence of `needle` in `text`.
fn position(text: &str, needle: &str) -> (u64, u64) {
    assert_eq!(
        text.matches(needle).count(),
        1,
        "`{needle}` must occur once"
    );
    let at = text.find(needle).unwrap();
    let before = &text[..at];
    let line = before.matches('\n').count() as u64 + 1;
    let col = before.rsplit('\n').next().unwrap().chars().count() as u64 + 1;
    (line, col)
}

/// A scratch folder holding a mission (`m.yaml`) and `vehicles/autosub5.yaml`.
struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    fn new(mission: &str, vehicle: &str) -> Case {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::create_dir(dir.path().join("vehicles")).unwrap();
        std::fs::write(dir.path().join("m.yaml"), mission).unwrap();
        std::fs::write(dir.path().join("vehicles/autosub5.yaml"), vehicle).unwrap();
        Case { dir }
    }

    fn mission(&self) -> PathBuf {
        self.dir.path().join("m.yaml")
    }

    fn vehicle(&self) -> PathBuf {
        self.dir.path().join("vehicles/autosub5.yaml")
    }

    /// Runs `seahelm SUB m.yaml`; (exit status, first line of stderr).
    fn seahelm(&self, sub: &str) -> (Option<i32>, String) {
        let out = Command::new(env!("CARGO_BIN_EXE_seahelm"))
            .arg(sub)
            .arg(self.mission())
            .output()
            .expect("run seahelm");
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(!err.contains("panicked"), "{sub}: panic\n{err}");
        (
            out.status.code(),
            err.lines().next().unwrap_or("").to_string(),
        )
    }

    /// Both `check` and `run` exit 2 with the same first line, which starts with
    /// `file:line:column: error:` and contains `expect`.
    fn refused_at(&self, file: &Path, at: (u64, u64), expect: &str) {
        let check = self.seahelm("check");
        let run = self.seahelm("run");
        assert_eq!(check.0, Some(2), "check: {}", check.1);
        assert_eq!(run.0, Some(2), "run: {}", run.1);
        assert_eq!(check.1, run.1, "check and run disagree");
        let head = format!("{}:{}:{}: error: ", file.display(), at.0, at.1);
        assert!(
            check.1.starts_with(&head),
            "expected `{head}…` at the start of\n{}",
            check.1
        );
        assert!(
            check.1.contains(expect),
            "expected `{expect}` in\n{}",
            check.1
        );
    }
}

fn tutorial() -> String {
    read("missions/tutorial/three-legs.yaml")
}

fn autosub5() -> String {
    read("vehicles/autosub5.yaml")
}

#[test]
fn a_track_below_the_depth_rating_is_refused_at_its_depth() {
    // A 1500 m-rated Autosub5 (its 2000 m and 6000 m variants exist, Sec. 2.1).
    let vehicle = edit(&autosub5(), "depth_rating_m: 6000", "depth_rating_m: 1500");
    let mission = edit(
        &tutorial(),
        "          to: {north: 300 m, east: 0 m}\n",
        "          to: {north: 300 m, east: 0 m}\n          depth: 2100 m\n",
    );
    let mission = edit(
        &mission,
        "limit: 60 m, hysteresis",
        "limit: 2200 m, hysteresis",
    );
    let at = position(&mission, "2100 m");
    let c = Case::new(&mission, &vehicle);
    c.refused_at(&c.mission(), at, "beyond the vehicle's rating of 1500 m");
}

#[test]
fn an_abort_branch_that_never_surfaces_is_refused() {
    let mission = tutorial() + "abort:\n  dive: {name: sink, depth: 40 m}\n";
    let at = position(&mission, "dive: {name: sink");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), at, "never brings the vehicle to the surface");
}

#[test]
fn a_waypoint_outside_the_geofence_is_refused() {
    let mission = edit(
        &tutorial(),
        "to: {north: 300 m, east: 0 m}",
        "to: {north: 900 m, east: 0 m}",
    );
    let at = position(&mission, "- track:\n          name: leg 1 north");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), (at.0, at.1 + 2), "outside the geofence");
}

#[test]
fn a_guidance_mode_on_the_wrong_plane_is_refused() {
    let mission = edit(
        &tutorial(),
        "vertical: flight_depth",
        "vertical: track_following",
    );
    let at = position(&mission, "- track:\n          name: leg 1 north");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        (at.0, at.1 + 2),
        "is a Horizontal guidance mode, given for the Vertical plane",
    );
}

#[test]
fn a_vehicle_with_nan_is_refused_at_the_value() {
    let vehicle = edit(&autosub5(), "mass_kg: 2554.5", "mass_kg: .nan");
    let at = position(&vehicle, "mass_kg: .nan");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(&c.vehicle(), at, "mass.mass_kg");
}

/// The tutorial with `faults` injected into its `simulation:` section.
fn with_faults(faults: &str) -> String {
    edit(
        &tutorial(),
        "  max_time: 1 h\n",
        &format!("  max_time: 1 h\n  faults:\n{faults}"),
    )
}

#[test]
fn a_fault_on_a_missing_effector_is_refused_at_its_index() {
    let mission = with_faults("    - {at: 2 min, fault: {actuator_dead: {index: 12}}}\n");
    let at = position(&mission, "12}");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), at, "effector index 12 is out of range");
}

#[test]
fn a_negative_fault_time_is_refused_at_the_time() {
    let mission = with_faults("    - {at: -5 s, fault: {leak: {}}}\n");
    let at = position(&mission, "-5 s");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), at, "must be ≥ 0 s");
}

#[test]
fn a_fault_factor_above_one_is_refused_at_the_factor() {
    let mission =
        with_faults("    - {at: 1 min, fault: {actuator_reduced: {index: 0, factor: 2}}}\n");
    let at = position(&mission, "2}}}");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), at, "must be in [0, 1]");
}

#[test]
fn an_origin_near_the_pole_is_refused_at_the_latitude() {
    let mission = edit(&tutorial(), "lat: 50.1667", "lat: 89.5");
    let at = position(&mission, "89.5");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), at, "latitude must be within ±89°");
}

#[test]
fn a_missing_or_bad_seabed_grid_is_refused_at_its_file_name() {
    let mission = edit(
        &tutorial(),
        "    flat: {depth: 80 m}",
        "    grid: {file: seabed.csv}",
    );
    let at = position(&mission, "seabed.csv");
    let c = Case::new(&mission, &autosub5());
    // Missing.
    c.refused_at(&c.mission(), at, "seabed.grid.file");
    // Present but not a grid.
    std::fs::write(c.dir.path().join("seabed.csv"), "north\\east,0,x\n").unwrap();
    c.refused_at(&c.mission(), at, "is not a number");
    // A good grid: both accept (check says ready; run is not flown here).
    std::fs::write(
        c.dir.path().join("seabed.csv"),
        "0,-1000,1000\n-1000,80,80\n1000,80,80\n",
    )
    .unwrap();
    assert_eq!(c.seahelm("check").0, Some(0));
}

/// A plugin fault is the simulator's to check: it must name a plugin of a slot of the chain,
/// by id or by its last dotted word, and the effector models are not such slots (their
/// faults are the simulator's actuator faults). Refused at the fault's entry.
#[test]
fn a_plugin_fault_for_a_plugin_the_chain_does_not_run_is_refused_at_the_fault() {
    for plugin in ["nowhere", "thruster", "seahelm.effector.control_surface"] {
        let mission = with_faults(&format!(
            "    - {{at: 2 min, fault: {{plugin_fault: {{plugin: {plugin}}}}}}}\n"
        ));
        let at = position(&mission, "{at: 2 min");
        let c = Case::new(&mission, &autosub5());
        c.refused_at(
            &c.mission(),
            at,
            &format!(
                "simulation: plugin fault for `{plugin}`, which this vehicle and mission do not use"
            ),
        );
    }
    // The same entry naming a guidance mode the mission flies is accepted.
    let mission =
        with_faults("    - {at: 2 min, fault: {plugin_fault: {plugin: track_following}}}\n");
    let c = Case::new(&mission, &autosub5());
    let (status, first) = c.seahelm("check");
    assert_eq!(status, Some(0), "{first}");
}
