//! `seahelm check MISSION`: everything that can be checked before launch. The file is parsed
//! and expanded (schema, units, ranges, subtrees), then checked against the vehicle and the
//! plugins: depths within the vehicle's rating, waypoints inside the geofence, guidance modes
//! that exist, serve their plane and that the vehicle's effectors can serve (strafe needs sway
//! authority), and an abort branch that reaches the surface. Every error is printed as
//! `file:line:column: error: …`; any error gives exit status 2.

use super::{Cli, Status};
use crate::host::{Registry, SearchPath};
use crate::mission::plan::{BehaviourKind, CheckKind, PlanNode, Plane};
use crate::mission::{Mission, MissionError};
use crate::vehicle::Vehicle;
use seahelm_plugin_api::PluginRole;
use serde_saphyr::Location;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The mission file.
    pub mission: PathBuf,
    /// Vehicle file to use instead of the one the mission names.
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Extra folder holding `<name>.yaml` vehicle files, searched first (repeatable).
    #[arg(long = "vehicle-dir", value_name = "DIR")]
    pub vehicle_dirs: Vec<PathBuf>,
}

/// What `check` needs from a vehicle file. Read tolerantly (other keys are ignored) until
/// the vehicle model is wired in.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleFacts {
    pub path: PathBuf,
    /// `depth_rating_m` anywhere in the file.
    pub depth_rating_m: Option<f64>,
    /// Some effector has a force direction with a sway (body y) component.
    pub sway_authority: bool,
}

fn find_number(v: &serde_json::Value, key: &str) -> Option<f64> {
    match v {
        serde_json::Value::Object(m) => m
            .get(key)
            .and_then(|x| x.as_f64())
            .or_else(|| m.values().find_map(|x| find_number(x, key))),
        serde_json::Value::Array(a) => a.iter().find_map(|x| find_number(x, key)),
        _ => None,
    }
}

/// Whether any `direction: [x, y, z]` under `effectors` has |y| > 0.1 (sway authority).
/// One function, so that the vehicle model's own answer can replace it.
pub fn has_sway_authority(vehicle: &serde_json::Value) -> bool {
    fn dirs(v: &serde_json::Value, under_effectors: bool) -> bool {
        match v {
            serde_json::Value::Object(m) => m.iter().any(|(k, x)| {
                if under_effectors && k == "direction" {
                    x.as_array()
                        .and_then(|a| a.get(1))
                        .and_then(|y| y.as_f64())
                        .is_some_and(|y| y.abs() > 0.1)
                } else {
                    dirs(x, under_effectors || k == "effectors")
                }
            }),
            serde_json::Value::Array(a) => a.iter().any(|x| dirs(x, under_effectors)),
            _ => false,
        }
    }
    dirs(vehicle, false)
}

/// Reads the facts `check` needs from a vehicle file.
pub fn vehicle_facts(path: &Path) -> Result<VehicleFacts, MissionError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        MissionError::new(
            path,
            Location::UNKNOWN,
            format!("cannot read the vehicle file: {e}"),
        )
    })?;
    let mut budget = serde_saphyr::Budget::default();
    budget.max_depth = 64;
    let mut o = serde_saphyr::Options::default();
    o.budget = Some(budget);
    let v: serde_json::Value = serde_saphyr::from_str_with_options(&text, o).map_err(|e| {
        MissionError::new(
            path,
            e.location().unwrap_or(Location::UNKNOWN),
            e.without_snippet().to_string(),
        )
    })?;
    Ok(VehicleFacts {
        path: path.to_path_buf(),
        depth_rating_m: find_number(&v, "depth_rating_m"),
        sway_authority: has_sway_authority(&v),
    })
}

fn walk<'a>(n: &'a PlanNode, out: &mut Vec<&'a PlanNode>) {
    out.push(n);
    for c in &n.children {
        walk(c, out);
    }
}

/// Loads a mission and runs every check. `plane_of` says which plane a guidance plugin id
/// serves, or `None` when no such plugin exists.
pub fn check_mission(
    path: &Path,
    vehicle: Option<&Path>,
    vehicle_dirs: &[PathBuf],
    plane_of: &dyn Fn(&str) -> Option<Plane>,
) -> Result<(Mission, VehicleFacts), Vec<MissionError>> {
    let m = Mission::load(path).map_err(|e| vec![e])?;
    let vpath = match vehicle {
        Some(v) => v.to_path_buf(),
        None => m.vehicle_path(vehicle_dirs).map_err(|e| vec![e])?,
    };
    let facts = vehicle_facts(&vpath).map_err(|e| vec![e])?;
    let mut errors = Vec::new();
    let err =
        |at: Location, msg: String| MissionError::new(&m.file, at, msg).with_source(&m.source);

    // Guidance modes: exist, and serve the plane they are given for.
    let mut bad_mode = vec![false; m.plan.modes.len()];
    let mut nodes = Vec::new();
    walk(&m.plan.tree, &mut nodes);
    walk(&m.plan.abort, &mut nodes);
    let geofences: Vec<&Vec<[f64; 2]>> = m
        .plan
        .health
        .iter()
        .filter_map(|h| match &h.kind {
            CheckKind::Geofence { polygon } => Some(polygon),
            _ => None,
        })
        .collect();
    for n in &nodes {
        let crate::mission::plan::PlanKind::Behaviour(b) = &n.kind else {
            continue;
        };
        for (idx, plane) in [
            (b.modes.frontal, Plane::Frontal),
            (b.modes.vertical, Plane::Vertical),
            (b.modes.horizontal, Plane::Horizontal),
        ] {
            let id = &m.plan.modes[idx as usize];
            if bad_mode[idx as usize] {
                continue;
            }
            match plane_of(id) {
                None => {
                    bad_mode[idx as usize] = true;
                    errors.push(err(
                        n.at,
                        format!("no guidance plugin `{id}` (used by {})", n.path),
                    ));
                }
                Some(p) if p != plane => {
                    bad_mode[idx as usize] = true;
                    errors.push(err(n.at, format!("`{id}` is a {p:?} guidance mode, given for the {plane:?} plane (in {})", n.path)));
                }
                _ => {}
            }
        }
        // Depths within the vehicle's rating.
        let deepest = match b.kind {
            BehaviourKind::Profile { lower_m, .. } => lower_m,
            _ => b.depth_m,
        };
        match facts.depth_rating_m {
            Some(r) if deepest > r => errors.push(err(
                n.at,
                format!(
                    "{}: depth {deepest} m is beyond the vehicle's rating of {r} m ({})",
                    n.path,
                    facts.path.display()
                ),
            )),
            _ => {}
        }
        // Strafe and hovering need sway authority.
        let strafe = m.plan.modes[b.modes.horizontal as usize].ends_with("track_following_strafe");
        let station_keeping = matches!(b.kind, BehaviourKind::Hover { .. });
        if station_keeping && !facts.sway_authority {
            errors.push(err(
                n.at,
                format!("{}: hover and hold_position need a strafe-capable vehicle, and no effector of {} pushes sideways", n.path, facts.path.display()),
            ));
        } else if strafe && !facts.sway_authority {
            errors.push(err(
                n.at,
                format!("{}: track_following_strafe needs sway authority, and no effector of {} pushes sideways", n.path, facts.path.display()),
            ));
        }
        // Waypoints inside every geofence.
        let points: Vec<[f64; 2]> = match &b.kind {
            BehaviourKind::Track { from, to } | BehaviourKind::Profile { from, to, .. } => {
                from.iter().copied().chain(std::iter::once(*to)).collect()
            }
            BehaviourKind::Hover { at: Some(p), .. } => vec![*p],
            _ => vec![],
        };
        for g in &geofences {
            for p in &points {
                if !seahelm_gnc::zones::point_in_polygon(*p, g) {
                    errors.push(err(
                        n.at,
                        format!(
                            "{}: waypoint (north {:.1} m, east {:.1} m) is outside the geofence",
                            n.path, p[0], p[1]
                        ),
                    ));
                }
            }
        }
    }
    if facts.depth_rating_m.is_none() {
        errors.push(MissionError::new(
            &facts.path,
            Location::UNKNOWN,
            "the vehicle file gives no depth_rating_m",
        ));
    }
    // A reachable abort path: the abort branch must bring the vehicle to the surface.
    let mut abort_nodes = Vec::new();
    walk(&m.plan.abort, &mut abort_nodes);
    let surfaces = abort_nodes.iter().any(|n| match &n.kind {
        crate::mission::plan::PlanKind::Behaviour(b) => {
            matches!(b.kind, BehaviourKind::Surface)
                || (b.depth_m == 0.0 && !matches!(b.kind, BehaviourKind::Profile { .. }))
        }
        _ => false,
    });
    if !surfaces {
        errors.push(err(
            m.plan.abort.at,
            "the abort branch never brings the vehicle to the surface (add a `surface` behaviour)"
                .into(),
        ));
    }
    if errors.is_empty() {
        Ok((m, facts))
    } else {
        Err(errors)
    }
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    // Guidance-mode planes come from the plugins' own self-description when the registry
    // loads; a registry error is itself a configuration error.
    let registry = match Registry::load(&SearchPath::standard(&cli.plugin_path)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return Status::BadInput;
        }
    };
    let plane_of = |id: &str| match registry.get(id).map(|d| d.role) {
        Some(PluginRole::GuidanceFrontal) => Some(Plane::Frontal),
        Some(PluginRole::GuidanceVertical) => Some(Plane::Vertical),
        Some(PluginRole::GuidanceHorizontal) => Some(Plane::Horizontal),
        _ => None,
    };
    match check_mission(
        &args.mission,
        args.vehicle.as_deref(),
        &args.vehicle_dirs,
        &plane_of,
    ) {
        Ok((m, facts)) => {
            // The plugins exist and accept their parameters: build the whole chain as
            // `seahelm run` would, without flying it.
            let built = Vehicle::load(&facts.path)
                .map_err(|e| e.to_string())
                .and_then(|v| {
                    crate::run::build::chain(&v, &m.plan, &registry)
                        .map(|_| crate::run::build::placements(&v, &m.plan, &registry))
                        .map_err(|e| e.to_string())
                });
            let placed = match built {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("{}: error: {e}", args.mission.display());
                    return Status::BadInput;
                }
            };
            super::print_stdout(&format!(
                "{}: mission {} on {} is ready: {} behaviours, {} health checks, every plugin constructed",
                args.mission.display(),
                m.spec.name,
                shown(&facts.path).display(),
                m.plan.behaviours().len(),
                m.plan.health.len()
            ));
            // Where each plugin instance runs, one line each (docs/PLUGIN_API.md, "Isolation").
            for p in &placed {
                let fallback = if p.fallback { " (fallback)" } else { "" };
                super::print_stdout(&format!(
                    "  {}: {}{fallback} runs {}",
                    p.role,
                    p.id,
                    match p.placement {
                        seahelm_host::Placement::InProcess => "in-process",
                        seahelm_host::Placement::Process => "isolated (host process)",
                    }
                ));
            }
            Status::Success
        }
        Err(errors) => {
            for e in &errors {
                eprint!("{}", e.render());
            }
            eprintln!("{}: {} error(s)", args.mission.display(), errors.len());
            Status::BadInput
        }
    }
}

/// `path` relative to the working folder when it lies below it (what the operator typed is
/// usually relative too), else as it is.
fn shown(path: &std::path::Path) -> std::path::PathBuf {
    std::env::current_dir()
        .ok()
        .and_then(|cwd| {
            path.strip_prefix(&cwd)
                .ok()
                .map(std::path::Path::to_path_buf)
        })
        .unwrap_or_else(|| path.to_path_buf())
}
