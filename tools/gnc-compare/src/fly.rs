//! One scenario × variant: the mission and vehicle files with the patches applied, flown
//! in-process through the real `.so` plugins by [`seahelm::run::Flight`], and the
//! comparison figures of `seahelm::run::metrics::comparison` taken from each tick's report.

use crate::config::{Loaded, Scenario, Variant};
use crate::patch::{apply, Patch};
use seahelm::events::{Event, TimedEvent};
use seahelm::host::Registry;
use seahelm::mission::Mission;
use seahelm::run::metrics::comparison::{
    Activity, HeldDepth, NoGoClearance, SaturatedAllocation, SettledCrossTrack,
};
use seahelm::run::metrics::SteadyPitch;
use seahelm::run::Step;
use seahelm::vehicle::Vehicle;
use serde_json::Value;
use std::path::Path;

/// Time after each track change before cross-track samples count, s.
pub const CROSS_TRACK_SETTLE_S: f64 = 60.0;
/// |d̄| at which a depth target counts as reached, m.
pub const DEPTH_REACHED_M: f64 = 1.0;

/// The figures of one row of the flight table.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    pub outcome: &'static str,
    /// Why a run did not complete: the first health check tripped, or the time limit, as
    /// the event's kind and the start of its detail (`health_tripped: geofence`).
    pub reason: Option<String>,
    pub sim_time_s: f64,
    pub cross_track_rms_m: Option<f64>,
    pub cross_track_max_m: Option<f64>,
    pub depth_rms_m: Option<f64>,
    /// Mean θ_d − θ̂ over the steady ticks, deg: [ascending, descending]
    /// ([`SteadyPitch`], the figure of `summary.json`).
    pub steady_pitch_deg: [Option<f64>; 2],
    /// Closest true approach to a no-go zone, m, and whether a zone was entered; `None`
    /// when the mission declares none.
    pub no_go: Option<(bool, f64)>,
    /// Σ|Δu| / range per actuator, full strokes, with the actuator names.
    pub activity: Vec<(String, f64)>,
    pub saturated_fraction: f64,
    pub saturated_error: f64,
    /// The plugin in each slot, as `role=id`.
    pub plugins: Vec<String>,
}

/// Why a row could not be flown.
#[derive(Debug, Clone)]
pub struct FlyError(pub String);

fn yaml_value(path: &Path) -> Result<Value, FlyError> {
    // A mission or a vehicle file, under the larger (the mission's) cap.
    let text = seahelm::input::read_text(path, seahelm::input::MISSION)
        .map_err(|e| FlyError(format!("{}: cannot read: {e}", path.display())))?;
    serde_saphyr::from_str::<Value>(&text)
        .map_err(|e| FlyError(format!("{}: {}", path.display(), e.without_snippet())))
}

/// Applies `patches` (from `what` of the configuration) to the document at `path`, as JSON
/// text: JSON is YAML, so the executive's own parsers read it.
fn patched(
    cfg: &Loaded,
    path: &Path,
    patches: &[&Patch],
    what: &str,
) -> Result<Option<String>, FlyError> {
    if patches.is_empty() {
        return Ok(None);
    }
    let mut doc = yaml_value(path)?;
    for p in patches {
        apply(&mut doc, p).map_err(|e| {
            FlyError(
                cfg.error_at(
                    &format!("path: {}", p.path),
                    format!("{what}: patch on {}: {e}", path.display()),
                )
                .to_string(),
            )
        })?;
    }
    serde_json::to_string_pretty(&doc)
        .map(Some)
        .map_err(|e| FlyError(format!("{}: {e}", path.display())))
}

/// The mission and vehicle of `scenario` under `variant`.
pub fn load(
    cfg: &Loaded,
    scenario: &Scenario,
    variant: &Variant,
) -> Result<(Mission, Vehicle), FlyError> {
    let what = format!("scenario `{}`, variant `{}`", scenario.name, variant.name);
    let mission_path = cfg.resolve(&scenario.mission);
    let mission_patches: Vec<&Patch> = scenario
        .mission_patches
        .iter()
        .chain(&variant.mission)
        .collect();
    let mission = match patched(cfg, &mission_path, &mission_patches, &what)? {
        Some(text) => Mission::from_str(&text, &mission_path),
        None => Mission::load(&mission_path),
    }
    .map_err(|e| FlyError(format!("{what}: {}", e.render())))?;
    let vehicle_path = match &scenario.vehicle {
        Some(v) => cfg.resolve(v),
        None => mission
            .vehicle_path(&[])
            .map_err(|e| FlyError(format!("{what}: {}", e.render())))?,
    };
    let vehicle_patches: Vec<&Patch> = variant.vehicle.iter().collect();
    let vehicle = match patched(cfg, &vehicle_path, &vehicle_patches, &what)? {
        Some(text) => {
            let origin = format!(
                "{} (patched by variant `{}`)",
                vehicle_path.display(),
                variant.name
            );
            Vehicle::from_yaml(&text, &origin).map(|mut v| {
                v.path = Some(vehicle_path.clone());
                v
            })
        }
        None => Vehicle::load(&vehicle_path),
    }
    .map_err(|e| FlyError(format!("{what}: {e}")))?;
    Ok((mission, vehicle))
}

/// Flies one row and computes its figures.
pub fn fly(
    mission: &Mission,
    vehicle: &Vehicle,
    registry: &Registry,
    seed: u64,
) -> Result<Figures, FlyError> {
    let mut flight = seahelm::run::simulated(mission, vehicle, registry, seed)
        .map_err(|e| FlyError(format!("{}: {e}", mission.file.display())))?;
    let mut xt = SettledCrossTrack::new(CROSS_TRACK_SETTLE_S);
    let mut depth = HeldDepth::new(DEPTH_REACHED_M);
    let mut pitch = SteadyPitch::default();
    let mut no_go = NoGoClearance::new(
        mission
            .plan
            .no_go_zones
            .iter()
            .map(|z| z.polygon.clone())
            .collect(),
    );
    let bounds: Vec<[f64; 2]> = vehicle.effectors.iter().map(|e| e.bounds).collect();
    let mut activity = Activity::new(&bounds);
    let mut alloc = SaturatedAllocation::new(vehicle.dof_selected);
    let mut reason: Option<String> = None;
    let outcome = loop {
        let mut why: Option<TimedEvent> = None;
        let step = flight.step(
            &mut |e| {
                let stops = matches!(
                    e.event,
                    Event::HealthTripped { .. }
                        | Event::TimeLimit { .. }
                        | Event::EmergencyNotSurfaced { .. }
                );
                if stops && why.is_none() {
                    why = Some(e);
                }
            },
            &mut |_| {},
        );
        if let (Some(e), None) = (why, &reason) {
            let detail = flight.record(&e).detail;
            let head = detail.split(':').next().unwrap_or("");
            reason = Some(format!("{} at {:.0} s", head, e.t));
        }
        let r = match step {
            Step::Finished(o) => break o,
            Step::Flying(r) => r,
        };
        let c = &r.chain;
        let live = !r.emergency;
        let horizontal = c.setpoints.linear[0].active || c.setpoints.angular[2].active;
        let g = &c.goal;
        xt.add(
            r.t,
            [
                g.start_ne_m[0],
                g.start_ne_m[1],
                g.destination_ne_m[0],
                g.destination_ne_m[1],
            ],
            c.feedback
                .cross_track_m
                .into_option()
                .filter(|_| horizontal && live),
        );
        depth.add(
            r.helm.goal.target_depth_m,
            c.feedback.depth_error_m.into_option().filter(|_| live),
        );
        let theta = c.setpoints.angular[1];
        pitch.add(
            r.t,
            (theta.active && live).then_some((theta.value, r.nav.euler_rad[1])),
        );
        no_go.add([r.truth.position_ned_m[0], r.truth.position_ned_m[1]]);
        activity.add(&c.commands, &r.available, r.emergency);
        alloc.add(
            c.demand.as_array(),
            c.allocated.as_array(),
            c.allocation.saturated,
            r.emergency,
        );
    };
    let some = |n: u64, x: f64| (n > 0).then_some(x);
    Ok(Figures {
        outcome: outcome.name(),
        reason: (outcome != seahelm::helm::Outcome::Completed)
            .then_some(reason)
            .flatten(),
        sim_time_s: flight.time(),
        cross_track_rms_m: some(xt.samples(), xt.rms_m()),
        cross_track_max_m: some(xt.samples(), xt.max_m()),
        depth_rms_m: some(depth.samples(), depth.rms_m()),
        no_go: no_go.result(),
        steady_pitch_deg: {
            let f = pitch.figures();
            [f.ascent_deg, f.descent_deg]
        },
        activity: vehicle
            .effectors
            .iter()
            .map(|e| e.name.clone())
            .zip(activity.per_actuator().iter().copied())
            .collect(),
        saturated_fraction: alloc.saturated_fraction(),
        saturated_error: alloc.mean_error(),
        plugins: flight
            .chain()
            .plugins()
            .into_iter()
            .map(|(role, id)| format!("{role}={id}"))
            .collect(),
    })
}
