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
        self.seahelm_with(sub, &self.mission(), &[])
    }

    /// Runs `seahelm SUB MISSION EXTRA…` (the run's output in the scratch folder), and fails
    /// rather than waits if it does not finish: a command reading a FIFO must not block.
    fn seahelm_with(&self, sub: &str, mission: &Path, extra: &[&str]) -> (Option<i32>, String) {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_seahelm"));
        cmd.arg(sub).arg(mission).args(extra);
        if sub == "run" {
            cmd.arg("--out").arg(self.dir.path().join("out"));
        }
        let mut child = cmd
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("run seahelm");
        // A hang guard, not a timing requirement: a blocked read never returns at all.
        let mut waited = 0;
        while child.try_wait().expect("wait for seahelm").is_none() {
            if waited >= 600 {
                let _ = child.kill();
                panic!("seahelm {sub} {} did not finish in 60 s", mission.display());
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
            waited += 1;
        }
        let out = child.wait_with_output().expect("seahelm's output");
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
        self.refused_with(&self.mission(), &[], file, at, expect);
    }

    /// As [`Case::refused_at`], for `seahelm check|run MISSION EXTRA…`.
    fn refused_with(
        &self,
        mission: &Path,
        extra: &[&str],
        file: &Path,
        at: (u64, u64),
        expect: &str,
    ) {
        let check = self.seahelm_with("check", mission, extra);
        let run = self.seahelm_with("run", mission, extra);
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
    // Located at the value in `defaults.modes`, where it is written, not at the first
    // behaviour that flies it.
    let at = position(&mission, "vertical: track_following");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        (at.0, at.1 + "vertical: ".len() as u64),
        "is a Horizontal guidance mode, given for the Vertical plane",
    );
}

#[test]
fn a_misspelt_mode_in_defaults_is_refused_at_its_value_with_the_nearest_modes() {
    let mission = edit(
        &tutorial(),
        "horizontal: track_following",
        "horizontal: track_folowing",
    );
    let at = position(&mission, "horizontal: track_folowing");
    let c = Case::new(&mission, &autosub5());
    // The nearest horizontal modes, in the short form the mission used: one edit from
    // `track_following`, then `track_following_strafe` (8 edits).
    c.refused_at(
        &c.mission(),
        (at.0, at.1 + "horizontal: ".len() as u64),
        "no guidance plugin `seahelm.guidance.track_folowing` for the Horizontal plane on the \
         plugin search path (first flown by tree/triangle/leg 1 north); did you mean \
         `track_following`, `track_following_strafe`",
    );
}

#[test]
fn a_misspelt_vehicle_name_lists_the_nearest_vehicles_found() {
    let mission = edit(&tutorial(), "vehicle: autosub5", "vehicle: autosub6");
    let at = position(&mission, "autosub6");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(&c.mission(), at, "no vehicle `autosub6`: looked for ");
    let (_, first) = c.seahelm("check");
    assert!(first.ends_with("; did you mean `autosub5`?"), "{first}");
}

#[test]
fn a_misspelt_mode_of_one_behaviour_is_refused_at_that_behaviours_value() {
    let mission = edit(
        &tutorial(),
        "          name: leg 2 south-east\n",
        "          name: leg 2 south-east\n          modes: {vertical: flight_dept}\n",
    );
    let at = position(&mission, "flight_dept}");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        at,
        "no guidance plugin `seahelm.guidance.flight_dept` for the Vertical plane on the plugin \
         search path (first flown by tree/triangle/leg 2 south-east); did you mean \
         `flight_depth`",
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
    // The mission format's own range (one value, `MAX_ORIGIN_LAT_DEG`, for the parser, the
    // schema, REFERENCE.md and the simulator), so refused at parse time.
    c.refused_at(&c.mission(), at, "origin.lat");
    let (_, first) = c.seahelm("check");
    assert!(first.contains("[-89") && first.contains("89"), "{first}");
    // 89° itself is inside.
    let mission = edit(&tutorial(), "lat: 50.1667", "lat: 89.0");
    let c = Case::new(&mission, &autosub5());
    let (status, first) = c.seahelm("check");
    assert_eq!(status, Some(0), "{first}");
}

#[test]
fn a_dvl_whose_min_range_is_not_below_its_max_range_is_refused_at_min_range() {
    let vehicle = edit(&autosub5(), "min_range_m: 0.5", "min_range_m: 200.0");
    let at = position(&vehicle, "min_range_m: 200.0");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(
        &c.vehicle(),
        at,
        "`sensors.dvl.min_range_m` must be less than max_range_m (175 m), got 200 m",
    );
    // Left at its default (0.5 m), above a max_range_m of 0.3 m: at the DVL's entry.
    let vehicle = edit(&autosub5(), "    min_range_m: 0.5\n", "");
    let vehicle = edit(&vehicle, "max_range_m: 175.0", "max_range_m: 0.3");
    let at = position(&vehicle, "dvl:");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(
        &c.vehicle(),
        at,
        "`sensors.dvl.min_range_m` must be less than max_range_m (0.3 m), got 0.5 m",
    );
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
    // A misspelt name gets the nearest plugins the chain runs, in the form it was written.
    let mission =
        with_faults("    - {at: 2 min, fault: {plugin_fault: {plugin: track_folowing}}}\n");
    let at = position(&mission, "{at: 2 min");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        at,
        "plugin fault for `track_folowing`, which this vehicle and mission do not use; did you \
         mean `track_following`",
    );
    // The same entry naming a guidance mode the mission flies is accepted.
    let mission =
        with_faults("    - {at: 2 min, fault: {plugin_fault: {plugin: track_following}}}\n");
    let c = Case::new(&mission, &autosub5());
    let (status, first) = c.seahelm("check");
    assert_eq!(status, Some(0), "{first}");
}

// Every input is bounded: a value, a file or a count that passes the parser cannot make a
// command allocate without limit, run without end or block.

#[test]
fn a_sensor_latency_of_a_billion_seconds_is_refused_at_the_value() {
    // Each sensor keeps latency / 1 ms samples of history: 1e9 s asked for 112 TB.
    let vehicle = edit(&autosub5(), "latency_s: 2.0", "latency_s: 1.0e9");
    let at = position(&vehicle, "latency_s: 1.0e9");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(
        &c.vehicle(),
        at,
        "`sensors.usbl.latency_s` must be in [0, 10] s, got 1000000000",
    );
}

#[test]
fn a_vehicle_file_that_is_a_device_is_refused_before_reading() {
    let c = Case::new(&tutorial(), &autosub5());
    c.refused_with(
        &c.mission(),
        &["--vehicle", "/dev/zero"],
        Path::new("/dev/zero"),
        (1, 1),
        "it is a character device, not a regular file; a vehicle file must be a regular file",
    );
}

#[test]
fn a_vehicle_file_over_its_size_cap_is_refused() {
    let c = Case::new(&tutorial(), &autosub5());
    // Valid YAML to the end (one long comment), one byte over 1 MiB.
    let big = autosub5() + "#" + &"x".repeat(1024 * 1024 - autosub5().len()) + "\n";
    let path = c.dir.path().join("big.yaml");
    std::fs::write(&path, big).unwrap();
    c.refused_with(
        &c.mission(),
        &["--vehicle", path.to_str().unwrap()],
        &path,
        (1, 1),
        "larger than the 1 MiB a vehicle file may be",
    );
}

#[test]
fn a_seabed_grid_that_is_a_device_is_refused_at_its_file_name() {
    let mission = edit(
        &tutorial(),
        "    flat: {depth: 80 m}",
        "    grid: {file: /dev/zero}",
    );
    let at = position(&mission, "/dev/zero");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        at,
        "/dev/zero: it is a character device, not a regular file; a seabed grid must be",
    );
}

#[test]
fn a_mission_that_is_a_fifo_is_refused_without_blocking() {
    let c = Case::new(&tutorial(), &autosub5());
    let fifo = c.dir.path().join("m.fifo");
    let name = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: `name` is a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
    c.refused_with(
        &fifo,
        &[],
        &fifo,
        (1, 1),
        "it is a FIFO (named pipe), not a regular file",
    );
}

#[test]
fn a_simulation_longer_than_thirty_days_or_of_no_time_is_refused() {
    for (time, range) in [("1000 h", "3600000 s"), ("0 s", "0 s")] {
        let mission = edit(&tutorial(), "max_time: 1 h", &format!("max_time: {time}"));
        let at = position(&mission, &format!("max_time: {time}"));
        let at = (at.0, at.1 + "max_time: ".len() as u64);
        let c = Case::new(&mission, &autosub5());
        c.refused_at(
            &c.mission(),
            at,
            &format!("simulation.max_time (s) = {range} is out of range [1 s, 2592000 s]"),
        );
    }
}

#[test]
fn a_speed_of_zero_is_refused_at_the_speed() {
    let mission = edit(&tutorial(), "speed: 1.1 m/s", "speed: 0 m/s");
    let at = position(&mission, "0 m/s");
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        at,
        "defaults.speed (m/s) = 0 m/s is out of range [0.05 m/s, 10 m/s]",
    );
}

/// A geofence health check with `n` vertices on a circle of 5 km round the origin.
fn geofence(n: usize) -> String {
    let mut s = String::from("  - check:\n      geofence:\n        polygon:\n");
    for k in 0..n {
        let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        s += &format!(
            "          - {{north: {:.3} m, east: {:.3} m}}\n",
            5000.0 * a.cos(),
            5000.0 * a.sin()
        );
    }
    s + "    action: abort\n"
}

/// The tutorial with `fences` added to its health checks.
fn with_geofences(fences: &[String]) -> String {
    edit(&tutorial(), "tree:\n", &(fences.concat() + "tree:\n"))
}

#[test]
fn a_polygon_of_more_than_256_vertices_is_refused_at_the_first_vertex_too_many() {
    // 256 vertices are accepted, 257 are not.
    let c = Case::new(&with_geofences(&[geofence(256)]), &autosub5());
    assert_eq!(c.seahelm("check").0, Some(0));
    let mission = with_geofences(&[geofence(257)]);
    let vertex_256 = mission
        .lines()
        .filter(|l| l.contains("- {north: "))
        .nth(4 + 256)
        .unwrap();
    // A vertex is located at its `{`, after the item's `- `.
    let at = position(&mission, vertex_256.trim_start());
    let at = (at.0, at.1 + 2);
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        at,
        "a polygon has at most 256 vertices, this one has 257",
    );
}

#[test]
fn polygons_of_more_than_1024_vertices_in_all_are_refused() {
    // The tutorial's own geofence has 4 vertices: 4 + 4 × 255 = 1024 pass, 4 + 4 × 256 do not.
    let c = Case::new(&with_geofences(&vec![geofence(255); 4]), &autosub5());
    assert_eq!(c.seahelm("check").0, Some(0));
    let mission = with_geofences(&vec![geofence(256); 4]);
    // The first vertex of the last geofence: where the count goes over.
    let first_of_last = mission
        .lines()
        .filter(|l| l.contains("- {north: 5000.000 m, east: 0.000 m}"))
        .count();
    assert_eq!(first_of_last, 4);
    let line = mission
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("- {north: 5000.000 m, east: 0.000 m}"))
        .nth(3)
        .unwrap()
        .0 as u64
        + 1;
    let c = Case::new(&mission, &autosub5());
    c.refused_at(
        &c.mission(),
        (line, 13),
        "have more than 1024 vertices in all",
    );
}

#[test]
fn a_vehicle_guidance_slot_naming_no_plugin_is_refused_at_its_id() {
    let vehicle = edit(
        &autosub5(),
        "plugin: seahelm.guidance.frontal_disabled",
        "plugin: seahelm.guidance.frontal.disabled",
    );
    let at = position(&vehicle, "seahelm.guidance.frontal.disabled");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(
        &c.vehicle(),
        at,
        "guidance.frontal: no guidance plugin `seahelm.guidance.frontal.disabled` on the plugin \
         search path; this slot could never be used; did you mean \
         `seahelm.guidance.frontal_disabled`",
    );
}

#[test]
fn a_vehicle_guidance_slot_of_another_plane_is_refused_at_its_id() {
    // The fallback of the horizontal slot names a vertical mode: it could never take over.
    let vehicle = edit(
        &autosub5(),
        "fallback: seahelm.guidance.integral_los",
        "fallback: seahelm.guidance.hover_depth",
    );
    let at = position(&vehicle, "seahelm.guidance.hover_depth");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(
        &c.vehicle(),
        at,
        "guidance.horizontal: `seahelm.guidance.hover_depth` is a Vertical guidance mode",
    );
}

/// A plugin file the loader refuses (world-writable, so anyone could replace its code) is an
/// error of `check` and `run` alike, and of `plugins`, printed `FILE: error: …` with the
/// plugin file first, like every other error.
#[test]
fn a_refused_plugin_file_is_an_error_that_starts_with_the_plugin_file() {
    use std::os::unix::fs::PermissionsExt;
    let c = Case::new(&tutorial(), &autosub5());
    let plugins = c.dir.path().join("plugins");
    std::fs::create_dir(&plugins).unwrap();
    let built =
        Path::new(env!("CARGO_BIN_EXE_seahelm")).with_file_name("libseahelm_los_guidance.so");
    let so = plugins.join("libseahelm_los_guidance.so");
    std::fs::copy(&built, &so).expect("the built LOS guidance plugin");
    std::fs::set_permissions(&so, std::fs::Permissions::from_mode(0o666)).unwrap();
    let path = plugins.display().to_string();
    let head = format!("{}: error: `{}` is refused: ", so.display(), so.display());
    let check = c.seahelm_with("check", &c.mission(), &["--plugin-path", &path]);
    let run = c.seahelm_with("run", &c.mission(), &["--plugin-path", &path]);
    assert_eq!(check.0, Some(2), "check: {}", check.1);
    assert_eq!(run.0, Some(2), "run: {}", run.1);
    assert_eq!(check.1, run.1, "check and run disagree");
    assert!(
        check.1.starts_with(&head),
        "expected `{head}…` in\n{}",
        check.1
    );
    assert!(
        check.1.contains("world-writable") || check.1.contains("writable"),
        "{}",
        check.1
    );
    let out = Command::new(env!("CARGO_BIN_EXE_seahelm"))
        .args(["plugins", "--plugin-path", &path])
        .output()
        .expect("seahelm plugins");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with(&head), "expected `{head}…` in\n{err}");
}

/// A parameter the plugin refuses is located at its key in the vehicle file, not at the
/// plugin's id above it.
#[test]
fn a_misspelt_plugin_parameter_is_refused_at_its_key_in_the_vehicle_file() {
    let vehicle = edit(
        &autosub5(),
        "integral_limit_m: 50.0 }",
        "integral_limt_m: 50.0 }",
    );
    let at = position(&vehicle, "integral_limt_m");
    let c = Case::new(&tutorial(), &vehicle);
    c.refused_at(
        &c.vehicle(),
        at,
        "unknown parameter `integral_limt_m`; did you mean `integral_limit_m`?",
    );
}
