//! The pre-launch checks: everything about a mission, its vehicle and the plugins that can be
//! known before the first tick. `seahelm check` prints what they find; `seahelm run` refuses
//! to fly when they find anything, with the same messages.
//!
//! Checked here, against the loaded vehicle model and the plugin registry:
//! - every guidance mode exists and serves the plane it is given for, in the mission and in
//!   the vehicle file's `guidance:` slots (a slot that could never be used is an error, not
//!   silently ignored);
//! - no depth (a behaviour's own, a profile's `lower`, `defaults.depth`) is beyond the
//!   vehicle's `depth_rating_m`;
//! - `hover`, `hold_position` and `track_following_strafe` have sway authority: the
//!   vehicle's E_DOF selects Y (`dof_selected[1]`);
//! - every waypoint lies inside every geofence;
//! - the abort branch brings the vehicle to the surface;
//! - the chain builds: every plugin the vehicle and the mission name exists and accepts its
//!   parameters.
//!
//! The mission's `simulation:` section (its world and its faults, plugin faults included) is
//! the simulator's to check, not the flight's.
//!
//! Every error names the file, line and column where the bad value is written.

use seahelm_host::Registry;
use seahelm_mission::plan::{BehaviourKind, CheckKind, PlanKind, PlanNode, Plane};
use seahelm_mission::{Mission, MissionError};
use seahelm_plugin_api::PluginRole;
use seahelm_vehicle::{Vehicle, VehicleError};
use serde_saphyr::Location;
use std::path::Path;

/// The codes of the pre-launch checks' errors (`seahelm check --json`), one per check.
pub mod codes {
    /// No guidance plugin of that id on the search path.
    pub const UNKNOWN_MODE: &str = "preflight.unknown_mode";
    /// A guidance mode given for a plane it does not serve.
    pub const WRONG_PLANE: &str = "preflight.wrong_plane";
    /// A depth beyond the vehicle's rating.
    pub const TOO_DEEP: &str = "preflight.too_deep";
    /// Station keeping or strafe on a vehicle without sway authority.
    pub const NO_SWAY: &str = "preflight.no_sway_authority";
    /// A waypoint outside a geofence.
    pub const OUTSIDE_GEOFENCE: &str = "preflight.outside_geofence";
    /// The abort branch never reaches the surface.
    pub const NO_SURFACE: &str = "preflight.abort_never_surfaces";
}

/// The plane a guidance plugin serves, or `None` when the registry has no such guidance
/// plugin.
pub fn plane_of(registry: &Registry, id: &str) -> Option<Plane> {
    match registry.get(id).map(|d| d.role) {
        Some(PluginRole::GuidanceFrontal) => Some(Plane::Frontal),
        Some(PluginRole::GuidanceVertical) => Some(Plane::Vertical),
        Some(PluginRole::GuidanceHorizontal) => Some(Plane::Horizontal),
        _ => None,
    }
}

/// A vehicle-file error as a located error in the `FILE:L:C: error: …` form.
pub fn vehicle_error(e: &VehicleError) -> MissionError {
    let (file, line, column, message) = e.parts();
    MissionError {
        file: Path::new(file).to_path_buf(),
        line,
        column,
        message,
        code: e.code(),
        width: 0,
        source_text: None,
    }
}

fn walk<'a>(n: &'a PlanNode, out: &mut Vec<&'a PlanNode>) {
    out.push(n);
    for c in &n.children {
        walk(c, out);
    }
}

/// Every pre-launch error of `mission` flown by `vehicle` with the plugins of `registry`, in
/// the order they are found (the mission tree before the abort branch, checks of one node in
/// the order listed in the module documentation). Empty when the mission may fly.
pub fn check(mission: &Mission, vehicle: &Vehicle, registry: &Registry) -> Vec<MissionError> {
    let m = mission;
    let vpath = vehicle
        .path
        .as_deref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| vehicle.spec.name.clone());
    let mut errors = Vec::new();
    let err = |at: Location, code: &'static str, msg: String| {
        MissionError::new(&m.file, at, msg)
            .with_code(code)
            .with_source(&m.source)
    };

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
    let rating = vehicle.spec.dimensions.depth_rating_m;
    let sway_authority = vehicle.dof_selected[1];
    for n in &nodes {
        let PlanKind::Behaviour(b) = &n.kind else {
            continue;
        };
        // Guidance modes: exist, and serve the plane they are given for.
        for (idx, plane) in [
            (b.modes.frontal, Plane::Frontal),
            (b.modes.vertical, Plane::Vertical),
            (b.modes.horizontal, Plane::Horizontal),
        ] {
            let id = &m.plan.modes[idx as usize];
            if bad_mode[idx as usize] {
                continue;
            }
            // A mode is reported where it is first written (`defaults.modes` for the
            // mission's own triplet), once, whichever behaviour flies it first.
            let at = match m.plan.mode_at.get(idx as usize) {
                Some(at) if at.line() > 0 => *at,
                _ => n.at,
            };
            match plane_of(registry, id) {
                None => {
                    bad_mode[idx as usize] = true;
                    errors.push(err(
                        at,
                        codes::UNKNOWN_MODE,
                        format!(
                            "no guidance plugin `{id}` for the {plane:?} plane on the plugin search path (first \
                             flown by {}){}",
                            n.path,
                            mode_suggestions(registry, id, plane)
                        ),
                    ));
                }
                Some(p) if p != plane => {
                    bad_mode[idx as usize] = true;
                    errors.push(err(
                        at,
                        codes::WRONG_PLANE,
                        format!(
                            "`{id}` is a {p:?} guidance mode, given for the {plane:?} plane (first \
                             flown by {}){}",
                            n.path,
                            mode_suggestions(registry, id, plane)
                        ),
                    ));
                }
                _ => {}
            }
        }
        // Depths within the vehicle's rating.
        let deepest = match b.kind {
            BehaviourKind::Profile { lower_m, .. } => lower_m,
            _ => b.depth_m,
        };
        if deepest > rating {
            let at = if b.depth_at.line() > 0 {
                b.depth_at
            } else {
                n.at
            };
            errors.push(err(
                at,
                codes::TOO_DEEP,
                format!(
                    "{}: depth {deepest} m is beyond the vehicle's rating of {rating} m ({vpath})",
                    n.path
                ),
            ));
        }
        // Strafe and hovering need sway authority.
        let strafe = m.plan.modes[b.modes.horizontal as usize].ends_with("track_following_strafe");
        let station_keeping = matches!(b.kind, BehaviourKind::Hover { .. });
        if station_keeping && !sway_authority {
            errors.push(err(
                n.at,
                codes::NO_SWAY,
                format!(
                    "{}: hover and hold_position need a strafe-capable vehicle, and no effector of {vpath} pushes sideways (its e_dof does not select Y)",
                    n.path
                ),
            ));
        } else if strafe && !sway_authority {
            errors.push(err(
                n.at,
                codes::NO_SWAY,
                format!(
                    "{}: track_following_strafe needs sway authority, and no effector of {vpath} pushes sideways (its e_dof does not select Y)",
                    n.path
                ),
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
                        codes::OUTSIDE_GEOFENCE,
                        format!(
                            "{}: waypoint (north {:.1} m, east {:.1} m) is outside the geofence",
                            n.path, p[0], p[1]
                        ),
                    ));
                }
            }
        }
    }
    // A reachable abort path: the abort branch must bring the vehicle to the surface.
    let mut abort_nodes = Vec::new();
    walk(&m.plan.abort, &mut abort_nodes);
    let surfaces = abort_nodes.iter().any(|n| match &n.kind {
        PlanKind::Behaviour(b) => {
            matches!(b.kind, BehaviourKind::Surface { .. })
                || (b.depth_m == 0.0 && !matches!(b.kind, BehaviourKind::Profile { .. }))
        }
        _ => false,
    });
    if !surfaces {
        errors.push(err(
            m.plan.abort.at,
            codes::NO_SURFACE,
            "the abort branch never brings the vehicle to the surface (add a `surface` behaviour)"
                .into(),
        ));
    }
    // The vehicle's guidance slots (and their fallbacks) each name a guidance mode of their
    // plane: the slot is where that mode's parameters come from whenever a mission selects
    // it. A slot naming no plugin, or a mode of another plane, could never be used, and its
    // parameters would be dropped without a word.
    let g = &vehicle.spec.guidance;
    for (slot, plane, name) in [
        (&g.frontal, Plane::Frontal, "frontal"),
        (&g.vertical, Plane::Vertical, "vertical"),
        (&g.horizontal, Plane::Horizontal, "horizontal"),
    ] {
        let ids = std::iter::once((&slot.plugin, slot.plugin_at))
            .chain(slot.fallback.as_ref().map(|f| (&f.plugin, f.plugin_at)));
        for (id, at) in ids {
            let (code, message) = match plane_of(registry, id) {
                None => (
                    codes::UNKNOWN_MODE,
                    format!(
                        "guidance.{name}: no guidance plugin `{id}` on the plugin search path; \
                     this slot could never be used{}",
                        plane_ids_suggestion(registry, id, plane)
                    ),
                ),
                Some(p) if p != plane => (
                    codes::WRONG_PLANE,
                    format!(
                        "guidance.{name}: `{id}` is a {p:?} guidance mode; this {plane:?} slot \
                     could never be used{}",
                        plane_ids_suggestion(registry, id, plane)
                    ),
                ),
                Some(_) => continue,
            };
            errors.push(
                in_vehicle(vehicle, at, code, &message)
                    .unwrap_or_else(|| unplaced(m, code, &message)),
            );
        }
    }
    // The chain: every plugin exists and accepts its parameters. Only when the modes are
    // known, so that a misspelt mode is reported once, where it is used.
    if errors.is_empty() {
        if let Err(e) = seahelm_chain::build::chain(vehicle, &m.plan, registry) {
            errors.push(chain_error(m, vehicle, &e));
        }
    }
    errors
}

/// The guidance plugin ids of `plane` (all guidance ids when the plane has none).
fn guidance_ids(registry: &Registry, plane: Plane) -> Vec<&str> {
    let all: Vec<(&str, Plane)> = registry
        .catalogue()
        .into_iter()
        .filter_map(|d| plane_of(registry, &d.id).map(|p| (d.id.as_str(), p)))
        .collect();
    let of_plane: Vec<&str> = all
        .iter()
        .filter(|(_, p)| *p == plane)
        .map(|(id, _)| *id)
        .collect();
    if of_plane.is_empty() {
        all.into_iter().map(|(id, _)| id).collect()
    } else {
        of_plane
    }
}

/// "Did you mean" over the guidance modes of `plane`, for a mode the mission names. A mode
/// given by its short name (`seahelm.guidance.` is added to it) is compared with, and
/// suggested as, the short names of the standard modes.
fn mode_suggestions(registry: &Registry, id: &str, plane: Plane) -> String {
    const STANDARD: &str = "seahelm.guidance.";
    let ids = guidance_ids(registry, plane);
    match id.strip_prefix(STANDARD) {
        Some(short) => seahelm_common::suggest::did_you_mean(
            short,
            ids.iter().map(|c| c.strip_prefix(STANDARD).unwrap_or(c)),
        ),
        None => seahelm_common::suggest::did_you_mean(id, ids),
    }
}

/// "Did you mean" over the full ids of the guidance plugins of `plane`, for a vehicle slot.
fn plane_ids_suggestion(registry: &Registry, id: &str, plane: Plane) -> String {
    seahelm_common::suggest::did_you_mean(id, guidance_ids(registry, plane))
}

/// A chain-building error at the slot it is about (at the parameter it names, where that is
/// written), in the vehicle file or the mission, as the parsed files keep the places.
fn chain_error(m: &Mission, vehicle: &Vehicle, e: &seahelm_chain::BuildError) -> MissionError {
    use seahelm_chain::build::Place;
    let (code, message) = (e.code(), e.to_string());
    let located = match e.place() {
        Some(Place::Vehicle(at)) => in_vehicle(vehicle, *at, code, &message),
        Some(Place::Mission(at)) if at.line() > 0 => Some(MissionError {
            file: m.file.clone(),
            line: at.line(),
            column: at.column(),
            message: message.clone(),
            code,
            width: 0,
            source_text: Some(m.source.clone()),
        }),
        _ => None,
    };
    located.unwrap_or_else(|| unplaced(m, code, &message))
}

/// `message` at `at` in the vehicle file, as its parsed spec keeps the place; `None` for a
/// vehicle not read from a file or a place not known.
pub fn in_vehicle(
    vehicle: &Vehicle,
    at: seahelm_common::spans::Location,
    code: &'static str,
    message: &str,
) -> Option<MissionError> {
    let file = vehicle.path.as_ref().filter(|_| at.line() > 0)?;
    // The text is read again only to show the line under the message.
    let text = seahelm_input::read_text(file, seahelm_input::VEHICLE).ok();
    Some(MissionError {
        file: file.clone(),
        line: at.line(),
        column: at.column(),
        message: message.to_string(),
        code,
        width: 0,
        source_text: text.map(|t| t.as_str().into()),
    })
}

/// An error whose place neither file keeps (a vehicle built in code, not read from a
/// file): at the mission's `defaults.modes`, where the chain's modes are chosen.
fn unplaced(m: &Mission, code: &'static str, message: &str) -> MissionError {
    MissionError::new(&m.file, m.spec.defaults.modes.referenced, message)
        .with_code(code)
        .with_source(&m.source)
}

/// A plugin loader's error in the `FILE:L:C: error: …` form: a pin at the vehicle file's
/// `plugin_pins` entry for its id; any other at the plugin file (or folder) it is about, which
/// has no lines; else at the vehicle file.
pub fn registry_error(e: &seahelm_host::PluginLoadError, vehicle: &Vehicle) -> MissionError {
    let message = e.to_string();
    let pin = e
        .pinned_id()
        .and_then(|id| vehicle.spec.plugin_pins.key(id));
    if let Some(located) = pin.and_then(|at| in_vehicle(vehicle, at, e.code(), &message)) {
        return located;
    }
    let file = e
        .file()
        .map(Path::to_path_buf)
        .or_else(|| vehicle.path.clone())
        .unwrap_or_default();
    MissionError {
        file,
        line: 0,
        column: 0,
        message,
        code: e.code(),
        width: 0,
        source_text: None,
    }
}
