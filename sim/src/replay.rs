//! Open-loop replay: a vehicle driven by a table of actuator commands, with no executive,
//! through the same [`Simulator`] a simulated flight uses (its plant, its actuator law and
//! the effector models `seahelm_gnc::effector` that the effector plugins also use). This is
//! how a vehicle file is checked against a sea-trial log or a reference model
//! (`seahelm replay`, docs/VEHICLES.md).
//!
//! Commands file (CSV, comma-separated, a header row then one row per time):
//! - column `t`, s, strictly increasing, finite;
//! - one column per effector, named as in the vehicle file, in the effector's command unit
//!   (thrusters rad/s, control surfaces rad), within the effector's bounds; an effector
//!   without a column is commanded 0 (its neutral input);
//! - each row's commands are held until the next row's `t`; the replay starts at the first
//!   row's `t` and ends at the last row's.
//!
//! The actuators start at the first row's commands (so that a replay can start from a
//! steady state, as a log does); later rows go through the actuator law (lag, rate limit).
//! The vehicle starts where [`Initial`] says: by default at rest, level, at the origin,
//! heading north, at the surface. Still water, no seabed within 10 km, no faults.
//!
//! Trajectory: one row every `interval_s` (and at the last command time), with the truth
//! of the simulator — NED position, ZYX Euler angles, body velocity and rates.

use crate::{Environment, Simulator};
use seahelm_plugin_api::MAX_EFFECTORS;
use seahelm_vehicle::Vehicle;
use std::fmt::Write as _;

/// The longest replay, s (48 h, as the longest telemetry a run writes).
pub const MAX_DURATION_S: f64 = 48.0 * 3600.0;
/// The largest physics step of a replay, s (the simulator's default step).
pub const PHYSICS_DT_S: f64 = crate::DEFAULT_DT_S;
/// The trajectory's columns, in order.
pub const TRAJECTORY_HEADER: &str =
    "t,north_m,east_m,depth_m,roll_rad,pitch_rad,yaw_rad,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps";

/// A located problem in the commands file: 1-based line and column (column 0: the whole line).
#[derive(Debug, Clone, PartialEq)]
pub struct CommandsError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl CommandsError {
    fn at(line: usize, column: usize, message: impl Into<String>) -> CommandsError {
        CommandsError {
            line,
            column,
            message: message.into(),
        }
    }
}

/// The parsed commands: times and, per row, one command per effector in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Commands {
    pub t: Vec<f64>,
    pub rows: Vec<[f64; MAX_EFFECTORS]>,
}

/// One field of a line with the 1-based column it starts at.
fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in line.char_indices() {
        if c == ',' {
            out.push((start, &line[start..i]));
            start = i + 1;
        }
    }
    out.push((start, &line[start..]));
    // columns are counted in characters, and at the first non-blank of the field
    out.into_iter()
        .map(|(b, f)| {
            let lead = f.len() - f.trim_start().len();
            (line[..b + lead].chars().count() + 1, f.trim())
        })
        .collect()
}

/// Parses a commands file (see the module doc) for `vehicle`.
pub fn parse_commands(text: &str, vehicle: &Vehicle) -> Result<Commands, CommandsError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((hline, header)) = lines.next() else {
        return Err(CommandsError::at(
            1,
            1,
            "the commands file is empty: expected a header row `t,EFFECTOR,…`",
        ));
    };
    let names: Vec<&str> = vehicle.effectors.iter().map(|e| e.name.as_str()).collect();
    let head = fields(header);
    let mut t_col = None;
    // column index in the file → effector index
    let mut map: Vec<Option<usize>> = Vec::with_capacity(head.len());
    for (k, &(col, name)) in head.iter().enumerate() {
        if name == "t" {
            if t_col.is_some() {
                return Err(CommandsError::at(hline, col, "column `t` appears twice"));
            }
            t_col = Some(k);
            map.push(None);
            continue;
        }
        let Some(i) = names.iter().position(|n| *n == name) else {
            return Err(CommandsError::at(
                hline,
                col,
                format!(
                    "unknown column `{name}`: expected `t` or an effector of {} ({})",
                    vehicle.spec.name,
                    names.join(", ")
                ),
            ));
        };
        if map.contains(&Some(i)) {
            return Err(CommandsError::at(
                hline,
                col,
                format!("column `{name}` appears twice"),
            ));
        }
        map.push(Some(i));
    }
    let Some(t_col) = t_col else {
        return Err(CommandsError::at(
            hline,
            1,
            "no column `t`: the header must name the time column `t` (s)",
        ));
    };
    let mut out = Commands {
        t: Vec::new(),
        rows: Vec::new(),
    };
    for (ln, line) in lines {
        let f = fields(line);
        if f.len() != head.len() {
            return Err(CommandsError::at(
                ln,
                f.get(head.len()).map_or(line.chars().count() + 1, |x| x.0),
                format!(
                    "{} fields, but the header has {} columns",
                    f.len(),
                    head.len()
                ),
            ));
        }
        let mut row = [0.0; MAX_EFFECTORS];
        let mut t = 0.0;
        for (k, &(col, s)) in f.iter().enumerate() {
            let x: f64 = s
                .parse()
                .map_err(|_| CommandsError::at(ln, col, format!("`{s}` is not a number")))?;
            if !x.is_finite() {
                return Err(CommandsError::at(
                    ln,
                    col,
                    format!("`{s}`: commands and times must be finite numbers"),
                ));
            }
            if k == t_col {
                t = x;
                continue;
            }
            if let Some(i) = map[k] {
                let e = &vehicle.effectors[i];
                let [lo, hi] = e.bounds;
                if !(lo..=hi).contains(&x) {
                    let unit = if e.is_thruster() { "rad/s" } else { "rad" };
                    return Err(CommandsError::at(
                        ln,
                        col,
                        format!(
                            "{} = {x} {unit} is outside its bounds [{lo:.4}, {hi:.4}] {unit}",
                            e.name
                        ),
                    ));
                }
                row[i] = x;
            }
        }
        let tc = f[t_col].0;
        if let Some(&prev) = out.t.last() {
            if t <= prev {
                return Err(CommandsError::at(
                    ln,
                    tc,
                    format!("t = {t} s does not increase (the row before is at {prev} s)"),
                ));
            }
            if t - out.t[0] > MAX_DURATION_S {
                return Err(CommandsError::at(
                    ln,
                    tc,
                    format!("a replay lasts at most {MAX_DURATION_S} s (48 h)"),
                ));
            }
        }
        out.t.push(t);
        out.rows.push(row);
    }
    if out.t.len() < 2 {
        return Err(CommandsError::at(
            hline,
            1,
            "at least two rows are needed: the start and the end of the replay",
        ));
    }
    Ok(out)
}

/// Where the replay starts: η = [north, east, depth m, roll, pitch, yaw rad] and
/// ν = [u, v, w m/s, p, q, r rad/s], body frame (SNAME).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Initial {
    pub eta: [f64; 6],
    pub nu: [f64; 6],
}

impl Initial {
    /// The keys of [`Initial::parse`], with the index into [η; ν] and the factor to SI.
    pub const KEYS: [(&'static str, usize, f64); 12] = [
        ("north_m", 0, 1.0),
        ("east_m", 1, 1.0),
        ("depth_m", 2, 1.0),
        ("roll_deg", 3, std::f64::consts::PI / 180.0),
        ("pitch_deg", 4, std::f64::consts::PI / 180.0),
        ("heading_deg", 5, std::f64::consts::PI / 180.0),
        ("u_mps", 6, 1.0),
        ("v_mps", 7, 1.0),
        ("w_mps", 8, 1.0),
        ("p_degps", 9, std::f64::consts::PI / 180.0),
        ("q_degps", 10, std::f64::consts::PI / 180.0),
        ("r_degps", 11, std::f64::consts::PI / 180.0),
    ];

    /// `KEY=VALUE[,KEY=VALUE…]` with the keys of [`Initial::KEYS`] (units in their names,
    /// angles in degrees); keys not given stay 0. E.g. `depth_m=20,heading_deg=90,u_mps=1.5`.
    pub fn parse(s: &str) -> Result<Initial, String> {
        let mut x = [0.0; 12];
        let mut seen = [false; 12];
        for item in s.split(',').map(str::trim).filter(|i| !i.is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| format!("`{item}`: expected KEY=VALUE"))?;
            let (k, v) = (k.trim(), v.trim());
            let Some(&(_, i, f)) = Initial::KEYS.iter().find(|(n, _, _)| *n == k) else {
                let keys: Vec<&str> = Initial::KEYS.iter().map(|k| k.0).collect();
                return Err(format!(
                    "unknown key `{k}`: expected one of {}",
                    keys.join(", ")
                ));
            };
            if seen[i] {
                return Err(format!("`{k}` is given twice"));
            }
            seen[i] = true;
            let n: f64 = v
                .parse()
                .ok()
                .filter(|n: &f64| n.is_finite())
                .ok_or_else(|| format!("`{k}={v}`: the value must be a finite number"))?;
            if i == 2 && n < 0.0 {
                return Err(format!("`{k}={v}`: depth must be ≥ 0 m (down is positive)"));
            }
            if i == 4 && n.abs() >= 90.0 {
                return Err(format!("`{k}={v}`: pitch must be within ±90°"));
            }
            x[i] = n * f;
        }
        let mut out = Initial::default();
        out.eta.copy_from_slice(&x[..6]);
        out.nu.copy_from_slice(&x[6..]);
        Ok(out)
    }
}

/// Replays `commands` on `vehicle` from `initial` and returns the trajectory CSV text
/// ([`TRAJECTORY_HEADER`], one row every `interval_s` s from the first command time, and one
/// at the last). Physics steps are at most [`PHYSICS_DT_S`] and end exactly on every command
/// change and every output row.
pub fn replay(
    vehicle: &Vehicle,
    commands: &Commands,
    initial: &Initial,
    interval_s: f64,
) -> Result<String, crate::SimError> {
    let mut sim = Simulator::new(vehicle, Environment::still_water(), Vec::new(), 1)?;
    sim.set_state(initial.eta, initial.nu);
    let n = vehicle.effectors.len().min(MAX_EFFECTORS);
    sim.set_actuator_positions(&commands.rows[0][..n]);
    let t0 = commands.t[0];
    let t_end = *commands.t.last().unwrap_or(&t0);
    let mut out = String::with_capacity(((t_end - t0) / interval_s) as usize * 120 + 200);
    out.push_str(TRAJECTORY_HEADER);
    out.push('\n');
    let write = |out: &mut String, t: f64, sim: &Simulator| {
        let tr = sim.truth();
        let p = tr.position_ned_m;
        let e = tr.euler_rad;
        let v = tr.velocity_body_mps;
        let w = tr.angular_velocity_body_radps;
        let _ = write!(out, "{}", round9(t));
        for x in p.iter().chain(&e).chain(&v).chain(&w) {
            let _ = write!(out, ",{x:.6}");
        }
        out.push('\n');
    };
    write(&mut out, t0, &sim);
    // Output instants are counted (k·interval), not accumulated, so that a long replay does
    // not drift off its grid.
    let mut k: u64 = 1;
    let mut row = 0;
    let mut t = t0;
    while t < t_end - 1e-9 {
        let next_out = (t0 + k as f64 * interval_s).min(t_end);
        while row + 1 < commands.t.len() && commands.t[row + 1] <= t + 1e-9 {
            row += 1;
        }
        let next_cmd = commands.t.get(row + 1).copied().unwrap_or(t_end);
        let stop = next_out.min(next_cmd);
        let span = stop - t;
        let steps = (span / PHYSICS_DT_S - 1e-9).ceil().max(1.0);
        let dt = span / steps;
        for _ in 0..steps as usize {
            sim.step(&commands.rows[row][..n], dt);
        }
        t = stop;
        if (t - next_out).abs() < 1e-9 {
            write(&mut out, t, &sim);
            k += 1;
        }
    }
    Ok(out)
}

/// t printed without float noise (0.30000000000000004 → 0.3).
fn round9(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;

    fn remus() -> Vehicle {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../vehicles/remus100.yaml");
        Vehicle::load(path).expect("the shipped REMUS 100 loads")
    }

    fn err(text: &str) -> CommandsError {
        parse_commands(text, &remus()).expect_err("the file is refused")
    }

    #[test]
    fn commands_are_parsed_by_name_and_missing_effectors_are_neutral() {
        let c = parse_commands(
            "t, rudder ,propeller\n0,0.1,100\n\n2.5,-0.1,50\r\n",
            &remus(),
        )
        .unwrap();
        assert_eq!(c.t, vec![0.0, 2.5]);
        assert_eq!(&c.rows[0][..3], &[100.0, 0.1, 0.0]);
        assert_eq!(&c.rows[1][..3], &[50.0, -0.1, 0.0]);
    }

    #[test]
    fn bad_commands_files_are_refused_at_their_line_and_column() {
        let e = err("t,propeller,flap\n0,1,2\n1,1,2\n");
        assert_eq!((e.line, e.column), (1, 13));
        assert!(e.message.contains("unknown column `flap`"), "{}", e.message);
        assert!(e.message.contains("propeller, rudder, stern_planes"));
        let e = err("propeller,rudder\n1,0\n2,0\n");
        assert_eq!((e.line, e.column), (1, 1));
        assert!(e.message.contains("no column `t`"));
        let e = err("t,propeller\n0,1\n1,1\n1,2\n");
        assert_eq!((e.line, e.column), (4, 1));
        assert!(e.message.contains("does not increase"));
        let e = err("t,propeller\n0,1\n1, NaN\n");
        assert_eq!((e.line, e.column), (3, 4));
        assert!(e.message.contains("finite"));
        let e = err("t,propeller\n0,1\n1,inf\n");
        assert_eq!((e.line, e.column), (3, 3));
        let e = err("t,propeller\n0,1,3\n1,1\n");
        assert_eq!((e.line, e.column), (2, 5));
        assert!(e.message.contains("3 fields, but the header has 2"));
        let e = err("t,propeller\n0\n");
        assert_eq!((e.line, e.column), (2, 2));
        let e = err("t,rudder\n0,10\n1,0\n");
        assert_eq!((e.line, e.column), (2, 3));
        assert!(e.message.contains("outside its bounds"), "{}", e.message);
        let e = err("t,propeller\n0,x\n");
        assert!(e.message.contains("`x` is not a number"));
        let e = err("t,propeller\n0,1\n");
        assert!(e.message.contains("at least two rows"));
        let e = err("t,t\n0,1\n");
        assert!(e.message.contains("twice"));
        assert_eq!(err("").line, 1);
    }

    #[test]
    fn initial_state_keys_carry_their_units() {
        let i = Initial::parse("depth_m=20, heading_deg=90,u_mps=1.5,q_degps=-1").unwrap();
        assert_eq!(i.eta[2], 20.0);
        assert!((i.eta[5] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(i.nu[0], 1.5);
        assert!((i.nu[4] + 1f64.to_radians()).abs() < 1e-15);
        assert!(Initial::parse("depth=3")
            .unwrap_err()
            .contains("unknown key `depth`"));
        assert!(Initial::parse("depth_m=-1").is_err());
        assert!(Initial::parse("u_mps=nan").is_err());
        assert!(Initial::parse("u_mps=1,u_mps=2")
            .unwrap_err()
            .contains("twice"));
        assert_eq!(Initial::parse("").unwrap(), Initial::default());
    }

    #[test]
    fn a_coasting_vehicle_decelerates_as_its_surge_equation_says() {
        // Propeller off from 1 m/s at 10 m: the replay's rows are the simulator's truth at
        // 0.1 s steps; after 0.1 s the surge speed is within a hair of the Euler step of
        // (m + X_u̇)·u̇ = −X_u·u − X_uu·u², at the rows the interval asks for.
        let v = remus();
        let c = parse_commands("t,propeller\n0,0\n0.25,0\n", &v).unwrap();
        let init = Initial::parse("depth_m=10,u_mps=1").unwrap();
        let csv = replay(&v, &c, &init, 0.1).unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(csv.lines().next(), Some(TRAJECTORY_HEADER));
        let ts: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(ts, vec![0.0, 0.1, 0.2, 0.25]);
        let s = &v.spec;
        let m = s.mass.mass_kg + s.added_mass.diagonal[0];
        // between the quadratic drag alone and quadratic plus the whole linear term (which
        // may fade with speed)
        let slowest = 1.0 - 0.1 * (s.damping.quadratic[0] + s.damping.linear[0]) / m;
        let fastest = 1.0 - 0.1 * s.damping.quadratic[0] / m;
        let u = rows[1][7];
        assert!(
            u > slowest - 2e-4 && u < fastest + 2e-4,
            "{u} not in [{slowest}, {fastest}]"
        );
        assert!(
            rows[3][1] > 0.2 && rows[3][1] < 0.25,
            "north {}",
            rows[3][1]
        );
    }
}
