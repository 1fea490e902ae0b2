//! Building the tick chain for a vehicle and a mission from the plugin registry.
//!
//! Where parameters come from, in order (later wins):
//! 1. the plugin's own defaults;
//! 2. the vehicle file's slot for that plugin (guidance mode, regulator, allocation,
//!    avoidance), or, for effectors, the vehicle's effector model resolved to the standard
//!    models' parameter names;
//! 3. for avoidance strategies, the mission's `avoidance.no_go_zones` as the JSON parameter
//!    `no_go_zones`, for the plugins that declare it; the mission's `avoidance.strategies`
//!    are built after the vehicle's `avoidance` list, in order;
//! 4. the mission's guidance settings, for the modes that declare them, **only where the
//!    mission states them**: `look_ahead` becomes `look_ahead_m`; `integral_cross_track`
//!    switches the integral cross-track gain of (9) (`integral_gain_per_s`) off (0) or on
//!    (the vehicle's gain, or [`DEFAULT_K_ICT`] when it gives none). A setting the mission
//!    leaves out leaves the parameter to 2, then 1.
//!
//! A fallback is built by the same rule from its **own** slot, `fallback: {plugin, params}`
//! (its defaults where `params` is absent), never from the primary's parameters; the
//! mission-level settings of 3 and 4 reach it as they reach any plugin that declares them.

use crate::{AllocationConfig, Chain, ChainParts, EffectorSlot, Slot};
use seahelm_common::events::SlotId;
use seahelm_common::plugin_slot::Isolation;
use seahelm_common::plugin_slot::{Fallback, Params, PluginSlot};
use seahelm_common::spans::{Keyed, Location};
use seahelm_host::{PluginLoadError, Registry};
use seahelm_mission::plan::Plan;
use seahelm_plugin_api::{EffectorGeometry, PluginKind, PluginRole, MAX_EFFECTORS};
use seahelm_vehicle::{EffectorPhysics, Vehicle};
use serde_json::{json, Map, Value};

/// k_ICT of (9) used when a mission enables the integral term and the vehicle names no gain,
/// 1/s. On Autosub5 with a 50 m look-ahead it takes a 0.3 m/s cross current's 13 m offset
/// down to under 0.5 m within the first kilometre of a track (tests/tests/closed_loop.rs).
pub const DEFAULT_K_ICT: f64 = 0.005;

fn declares(registry: &Registry, id: &str, param: &str) -> bool {
    registry
        .get(id)
        .is_some_and(|d| d.params.iter().any(|p| p.name == param))
}

/// Parameters of guidance mode `id` for this vehicle and mission.
pub fn mode_params(vehicle: &Vehicle, plan: &Plan, registry: &Registry, id: &str) -> Value {
    let g = &vehicle.spec.guidance;
    let own = [&g.frontal, &g.vertical, &g.horizontal]
        .into_iter()
        .find(|s| s.plugin == id)
        .map(|s| (*s.params).clone())
        .unwrap_or_default();
    with_mission_settings(plan, registry, id, own)
}

/// `own` (a slot's or a fallback's parameters) with the mission's guidance settings for
/// mode `id`.
fn with_mission_settings(
    plan: &Plan,
    registry: &Registry,
    id: &str,
    mut p: Map<String, Value>,
) -> Value {
    if let Some(l) = plan.guidance.look_ahead_m {
        if declares(registry, id, "look_ahead_m") {
            p.insert("look_ahead_m".into(), json!(l));
        }
    }
    if let Some(on) = plan.guidance.integral_cross_track {
        if declares(registry, id, "integral_gain_per_s") {
            let given = p
                .get("integral_gain_per_s")
                .and_then(Value::as_f64)
                .unwrap_or(0.0);
            let k = match (on, given > 0.0) {
                (false, _) => 0.0,
                (true, true) => given,
                (true, false) => DEFAULT_K_ICT,
            };
            p.insert("integral_gain_per_s".into(), json!(k));
        }
    }
    Value::Object(p)
}

/// Parameters of an effector's model plugin. The standard models get the physics the
/// simulator uses, so the allocation side and the plant see the same h(u); a third party's
/// model gets the vehicle file's `params` as written.
/// Why a chain could not be built from a vehicle and a plan (always bad input).
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error("{0}")]
    Plugin(#[from] PluginLoadError),
    #[error("{0}")]
    Config(String),
    /// An effector model's call at construction (its input bounds) faulted.
    #[error("{0}")]
    Fault(#[from] seahelm_host::Fault),
    /// A scheduled plugin fault names no plugin of this chain.
    #[error("simulation: plugin fault for `{0}`, which this vehicle and mission do not use")]
    UnusedFault(String),
    /// `error`, about the slot written at `place`.
    #[error("{error}")]
    At {
        place: Place,
        error: Box<BuildError>,
    },
}

/// Where in the files the slot an error is about is written (or the parameter of it the
/// error names), as the parsed vehicle file and mission keep it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    Vehicle(Location),
    Mission(Location),
}

/// Where one slot is written, to place an error about it: an error naming a parameter is
/// at that parameter's key, else at `params:`, else at the slot; any other at the slot (its
/// key in its section, or its item in a list).
struct Written<'a> {
    file: fn(Location) -> Place,
    at: Location,
    params_at: Option<Location>,
    params: Option<&'a Params>,
}

impl<'a> Written<'a> {
    /// A plugin slot written at `at`.
    fn slot(file: fn(Location) -> Place, at: Location, s: &'a Keyed<PluginSlot>) -> Written<'a> {
        Written {
            file,
            at,
            params_at: s.key("params"),
            params: Some(&s.params),
        }
    }

    /// The fallback of slot `s` (written at `at`), at its `fallback:` key.
    fn fallback(
        file: fn(Location) -> Place,
        at: Location,
        s: &Keyed<PluginSlot>,
        fb: &'a Fallback,
    ) -> Written<'a> {
        Written {
            file,
            at: s.key_or("fallback", at),
            params_at: fb.params_at,
            params: Some(&fb.params),
        }
    }

    fn place(&self, parameter: Option<&str>) -> Place {
        let at = parameter
            .and_then(|p| self.params.and_then(|ps| ps.key(p)).or(self.params_at))
            .unwrap_or(self.at);
        (self.file)(at)
    }
}

/// `e` about the slot written at `w` (the innermost place is kept).
fn at<'w>(w: &'w Written<'_>) -> impl Fn(BuildError) -> BuildError + 'w {
    move |e| match e {
        e @ BuildError::At { .. } => e,
        e => BuildError::At {
            place: w.place(None),
            error: Box::new(e),
        },
    }
}

/// [`at`] for a registry call's error, at the parameter it names when it names one.
fn at_plugin<'w>(w: &'w Written<'_>) -> impl Fn(PluginLoadError) -> BuildError + 'w {
    move |e| {
        let parameter = match &e {
            PluginLoadError::InvalidParameter { parameter, .. } => parameter.as_deref(),
            _ => None,
        };
        BuildError::At {
            place: w.place(parameter),
            error: Box::new(BuildError::Plugin(e)),
        }
    }
}

impl BuildError {
    /// The stable machine code of this kind of error (`seahelm check --json`): a plugin's
    /// own code for a plugin error.
    pub fn code(&self) -> &'static str {
        match self {
            BuildError::Plugin(e) => e.code(),
            BuildError::Config(_) => "chain.config",
            BuildError::Fault(_) => "chain.effector_fault",
            BuildError::UnusedFault(_) => "simulation.unused_fault",
            BuildError::At { error, .. } => error.code(),
        }
    }

    /// The slot the error is about, where it is known.
    pub fn place(&self) -> Option<&Place> {
        match self {
            BuildError::At { place, .. } => Some(place),
            _ => None,
        }
    }
}

/// A simulated plugin fault: from `at_s`, s, on, every call of each slot whose primary plugin
/// is `plugin` fails as a fault of that plugin would (`FaultCause::Injected`): the slot's
/// fallback takes over, or the stage fails. Plain data, supplied by whoever builds the chain
/// ([`chain_with_faults`]): the simulation, from the mission's `simulation: faults`. A flight
/// neither makes nor sees them, and a real vehicle's chain has none.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledFault {
    /// A plugin id, or its last dotted word (`track_following` for
    /// `seahelm.guidance.track_following`).
    pub plugin: String,
    /// Mission time, s.
    pub at_s: f64,
}

impl ScheduledFault {
    /// Whether this fault hits the slot `role` whose primary plugin is `primary_id`: any slot
    /// but an effector model's, by the primary's id or its last dotted word.
    pub fn hits(&self, role: &str, primary_id: &str) -> bool {
        !role.starts_with("effector.")
            && (primary_id == self.plugin || primary_id.rsplit('.').next() == Some(&self.plugin))
    }

    /// Whether this fault hits a slot of the chain whose plugins are `placed`
    /// ([`placements`]), that is, whether [`chain_with_faults`] accepts it.
    pub fn hits_any(&self, placed: &[PlacedPlugin]) -> bool {
        placed
            .iter()
            .any(|p| !p.fallback && self.hits(&p.role, &p.id))
    }
}

/// Arms `fault` in `slot` if it hits it; 1 when it did.
fn arm<B>(slot: &mut Slot<B>, fault: &ScheduledFault) -> usize {
    if fault.hits(&slot.role, slot.primary_id()) {
        slot.schedule_fault(fault.at_s);
        1
    } else {
        0
    }
}

/// Arms `fault` in every slot of `p` it hits; how many.
fn schedule(p: &mut ChainParts, fault: &ScheduledFault) -> usize {
    p.modes.iter_mut().map(|s| arm(s, fault)).sum::<usize>()
        + arm(&mut p.velocity, fault)
        + arm(&mut p.orientation, fault)
        + p.reactive.iter_mut().map(|s| arm(s, fault)).sum::<usize>()
        + p.deliberative
            .iter_mut()
            .map(|s| arm(s, fault))
            .sum::<usize>()
        + arm(&mut p.allocator, fault)
        + p.effectors
            .iter_mut()
            .map(|e| arm(&mut e.model, fault))
            .sum::<usize>()
}

fn effector_params(e: &seahelm_vehicle::Effector, spec_params: &Map<String, Value>) -> Value {
    let standard = e.model_id == seahelm_vehicle::THRUSTER_MODEL
        || e.model_id == seahelm_vehicle::CONTROL_SURFACE_MODEL;
    if !standard {
        return Value::Object(spec_params.clone());
    }
    let [lo, hi] = e.bounds;
    match e.physics {
        EffectorPhysics::Thruster(t) => {
            json!({ "k": t.k, "dead_zone": t.dead_zone, "input_min": lo, "input_max": hi })
        }
        EffectorPhysics::ControlSurface(c) => json!({
            "area_m2": c.area, "lift_slope_per_rad": c.lift_slope, "min_speed_mps": c.min_speed,
            "input_min": lo, "input_max": hi,
        }),
    }
}

/// Parameters of avoidance strategy `id` in slot `s`: the slot's own, plus the mission's
/// no-go zones as `no_go_zones` when the plugin declares that parameter and the slot does not
/// set it (a slot's own zones win, for a vehicle that carries a permanent exclusion area).
pub fn avoidance_params(plan: &Plan, registry: &Registry, id: &str, s: &PluginSlot) -> Value {
    let mut p = (*s.params).clone();
    if declares(registry, id, "no_go_zones") && !p.contains_key("no_go_zones") {
        p.insert(
            "no_go_zones".into(),
            seahelm_mission::plan::NoGoZone::to_param(&plan.no_go_zones),
        );
    }
    Value::Object(p)
}

fn slot_params(s: &PluginSlot) -> Value {
    Value::Object((*s.params).clone())
}

/// Where plugin `id` runs: as its slot's `isolation` says, else the registry's default
/// (in-process for the standard catalogue, a host process for any other file).
pub fn placement(registry: &Registry, chosen: Option<Isolation>, id: &str) -> Isolation {
    chosen.unwrap_or_else(|| registry.default_placement(id))
}

/// One plugin instance of the chain and where it runs, in the order the chain is built.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlacedPlugin {
    /// The slot: "guidance.horizontal", "regulator.velocity", "effector.propeller", …
    pub role: String,
    pub id: String,
    /// Whether this is the slot's fallback.
    pub fallback: bool,
    pub placement: Isolation,
}

/// Where every plugin instance of the chain for `vehicle` flying `plan` runs, without
/// constructing anything (for `seahelm check`).
pub fn placements(vehicle: &Vehicle, plan: &Plan, registry: &Registry) -> Vec<PlacedPlugin> {
    let mut out = Vec::new();
    let mut push = |role: &str, id: &str, fallback: bool, chosen: Option<Isolation>| {
        out.push(PlacedPlugin {
            role: role.to_string(),
            id: id.to_string(),
            fallback,
            placement: placement(registry, chosen, id),
        })
    };
    let g = &vehicle.spec.guidance;
    for id in &plan.modes {
        let role = match registry.get(id).map(|d| d.role) {
            Some(PluginRole::GuidanceFrontal) => "guidance.frontal",
            Some(PluginRole::GuidanceVertical) => "guidance.vertical",
            Some(PluginRole::GuidanceHorizontal) => "guidance.horizontal",
            _ => "guidance",
        };
        let slot = [&g.frontal, &g.vertical, &g.horizontal]
            .into_iter()
            .find(|s| &s.plugin == id);
        let chosen = slot.and_then(|s| s.isolation);
        push(role, id, false, chosen);
        if let Some(fb) = slot.and_then(|s| s.fallback.as_ref()) {
            push(role, &fb.plugin, true, chosen);
        }
    }
    let regs = &vehicle.spec.regulators;
    for (role, s) in [
        ("regulator.velocity", &regs.velocity),
        ("regulator.orientation", &regs.orientation),
    ] {
        push(role, &s.plugin, false, s.isolation);
        if let Some(fb) = &s.fallback {
            push(role, &fb.plugin, true, s.isolation);
        }
    }
    for s in vehicle
        .spec
        .avoidance
        .iter()
        .chain(&plan.avoidance_strategies)
    {
        let role = if registry
            .get(&s.plugin)
            .is_some_and(|d| d.role == PluginRole::AvoidanceDeliberative)
        {
            "avoidance.deliberative"
        } else {
            "avoidance.reactive"
        };
        push(role, &s.plugin, false, s.isolation);
        if let Some(fb) = &s.fallback {
            push(role, &fb.plugin, true, s.isolation);
        }
    }
    let a = &vehicle.spec.allocation;
    push("allocation", &a.plugin, false, a.isolation);
    if let Some(fb) = &a.fallback {
        push("allocation", &fb.plugin, true, a.isolation);
    }
    for (e, spec) in vehicle.effectors.iter().zip(&vehicle.spec.effectors) {
        push(
            &format!("effector.{}", e.name),
            &e.model_id,
            false,
            spec.isolation,
        );
    }
    out
}

/// The chain for `vehicle` flying `plan`, every plugin constructed and checked.
pub fn chain(vehicle: &Vehicle, plan: &Plan, registry: &Registry) -> Result<Chain, BuildError> {
    chain_with_faults(vehicle, plan, registry, &[])
}

/// [`chain`], with simulated plugin faults: each of `faults` must hit a slot
/// ([`ScheduledFault::hits`]); several faults on one slot fire at the earliest time.
pub fn chain_with_faults(
    vehicle: &Vehicle,
    plan: &Plan,
    registry: &Registry,
    faults: &[ScheduledFault],
) -> Result<Chain, BuildError> {
    let mut p = parts(vehicle, plan, registry)?;
    for f in faults {
        if schedule(&mut p, f) == 0 {
            return Err(BuildError::UnusedFault(f.plugin.clone()));
        }
    }
    Ok(Chain::new(p))
}

/// Every slot of the chain, constructed and checked.
fn parts(vehicle: &Vehicle, plan: &Plan, registry: &Registry) -> Result<ChainParts, BuildError> {
    let pins = &vehicle.spec.plugin_pins;
    for (id, hex) in pins {
        let written = Written {
            file: Place::Vehicle,
            at: pins.key_or(id, Location::UNKNOWN),
            params_at: None,
            params: None,
        };
        registry.verify_pin(id, hex).map_err(at_plugin(&written))?;
    }
    let mut modes = Vec::with_capacity(plan.modes.len());
    for id in &plan.modes {
        let role = registry.get(id).map(|d| d.role);
        let plane = match role {
            Some(PluginRole::GuidanceFrontal) => "guidance.frontal",
            Some(PluginRole::GuidanceVertical) => "guidance.vertical",
            Some(PluginRole::GuidanceHorizontal) => "guidance.horizontal",
            _ => "guidance",
        };
        let g = &vehicle.spec.guidance;
        let own = [
            (&g.frontal, "frontal"),
            (&g.vertical, "vertical"),
            (&g.horizontal, "horizontal"),
        ]
        .into_iter()
        .find(|(s, _)| &s.plugin == id)
        .map(|(s, key)| {
            let at = g.key_or(key, vehicle.spec.key_or("guidance", Location::UNKNOWN));
            (s, at)
        });
        // The vehicle's slot for this mode, when it has one, else where the mission first
        // names it.
        let written = own.map_or_else(
            || Written {
                file: Place::Mission,
                at: plan
                    .mode_at
                    .get(modes.len())
                    .copied()
                    .unwrap_or(Location::UNKNOWN),
                params_at: None,
                params: None,
            },
            |(s, at)| Written::slot(Place::Vehicle, at, s),
        );
        let here = at_plugin(&written);
        let own_at = own.map(|(_, at)| at);
        let own = own.map(|(s, _)| s);
        let chosen = own.and_then(|s| s.isolation);
        let m = registry
            .new_guidance_placed(
                id,
                &mode_params(vehicle, plan, registry, id),
                placement(registry, chosen, id),
            )
            .map_err(here)?;
        let mut slot = Slot::new(SlotId::Mode(modes.len()), plane, id.clone(), m);
        if let (Some(s), Some(slot_at), Some(fb)) =
            (own, own_at, own.and_then(|s| s.fallback.as_ref()))
        {
            let fid = &fb.plugin;
            let fb_place = Written::fallback(Place::Vehicle, slot_at, s, fb);
            if registry.get(fid).map(|d| d.role) != role {
                return Err(at(&fb_place)(BuildError::Config(format!(
                    "{}: guidance fallback `{fid}` of `{id}` must serve the same plane",
                    vehicle.spec.name
                ))));
            }
            let p = with_mission_settings(plan, registry, fid, (*fb.params).clone());
            let f = registry
                .new_guidance_placed(fid, &p, placement(registry, chosen, fid))
                .map_err(at_plugin(&fb_place))?;
            slot = slot.with_fallback(fid.clone(), f);
        }
        modes.push(slot);
    }
    let regs = &vehicle.spec.regulators;
    let regulators_at = vehicle.spec.key_or("regulators", Location::UNKNOWN);
    let regulator = |slot: SlotId, role: &str, s: &Keyed<PluginSlot>| -> Result<_, BuildError> {
        let slot_at = regs.key_or(role.trim_start_matches("regulator."), regulators_at);
        let place = Written::slot(Place::Vehicle, slot_at, s);
        let mut slot = Slot::new(
            slot,
            role,
            s.plugin.clone(),
            registry
                .new_regulator_placed(
                    &s.plugin,
                    &slot_params(s),
                    placement(registry, s.isolation, &s.plugin),
                )
                .map_err(at_plugin(&place))?,
        );
        if let Some(fb) = &s.fallback {
            let p = placement(registry, s.isolation, &fb.plugin);
            let f = registry
                .new_regulator_placed(&fb.plugin, &Value::Object((*fb.params).clone()), p)
                .map_err(at_plugin(&Written::fallback(
                    Place::Vehicle,
                    slot_at,
                    s,
                    fb,
                )))?;
            slot = slot.with_fallback(fb.plugin.clone(), f);
        }
        Ok(slot)
    };
    let velocity = regulator(
        SlotId::VelocityRegulator,
        "regulator.velocity",
        &regs.velocity,
    )?;
    let orientation = regulator(
        SlotId::OrientationRegulator,
        "regulator.orientation",
        &regs.orientation,
    )?;

    let mut reactive = Vec::new();
    let mut deliberative = Vec::new();
    let files = std::iter::repeat_n(
        Place::Vehicle as fn(Location) -> Place,
        vehicle.spec.avoidance.len(),
    )
    .chain(std::iter::repeat_n(
        Place::Mission as fn(Location) -> Place,
        plan.avoidance_strategies.len(),
    ));
    for (s, file) in vehicle
        .spec
        .avoidance
        .iter()
        .chain(&plan.avoidance_strategies)
        .zip(files)
    {
        let place = Written::slot(file, s.at, s);
        let inst = registry
            .new_avoidance_placed(
                &s.plugin,
                &avoidance_params(plan, registry, &s.plugin, s),
                placement(registry, s.isolation, &s.plugin),
            )
            .map_err(at_plugin(&place))?;
        let deliberate = registry
            .get(&s.plugin)
            .is_some_and(|d| d.role == PluginRole::AvoidanceDeliberative);
        let role = if deliberate {
            "avoidance.deliberative"
        } else {
            "avoidance.reactive"
        };
        let id = if deliberate {
            SlotId::Deliberative(deliberative.len())
        } else {
            SlotId::Reactive(reactive.len())
        };
        let mut slot = Slot::new(id, role, s.plugin.clone(), inst);
        if let Some(fb) = &s.fallback {
            let own = PluginSlot {
                plugin: fb.plugin.clone(),
                plugin_at: fb.plugin_at,
                params: fb.params.clone(),
                fallback: None,
                isolation: None,
            };
            let p = avoidance_params(plan, registry, &fb.plugin, &own);
            let at = placement(registry, s.isolation, &fb.plugin);
            let f = registry
                .new_avoidance_placed(&fb.plugin, &p, at)
                .map_err(at_plugin(&Written::fallback(file, s.at, s, fb)))?;
            slot = slot.with_fallback(fb.plugin.clone(), f);
        }
        if deliberate {
            deliberative.push(slot);
        } else {
            reactive.push(slot);
        }
    }

    let a = &vehicle.spec.allocation;
    let allocation_at = vehicle.spec.key_or("allocation", Location::UNKNOWN);
    let place = Written::slot(Place::Vehicle, allocation_at, a);
    let mut allocator = Slot::new(
        SlotId::Allocation,
        "allocation",
        a.plugin.clone(),
        registry
            .new_allocator_placed(
                &a.plugin,
                &slot_params(a),
                placement(registry, a.isolation, &a.plugin),
            )
            .map_err(at_plugin(&place))?,
    );
    if let Some(fb) = &a.fallback {
        let p = placement(registry, a.isolation, &fb.plugin);
        let f = registry
            .new_allocator_placed(&fb.plugin, &Value::Object((*fb.params).clone()), p)
            .map_err(at_plugin(&Written::fallback(
                Place::Vehicle,
                allocation_at,
                a,
                fb,
            )))?;
        allocator = allocator.with_fallback(fb.plugin.clone(), f);
    }

    if vehicle.effectors.len() > MAX_EFFECTORS {
        return Err(BuildError::Config(format!(
            "{}: {} effectors, at most {MAX_EFFECTORS} are supported",
            vehicle.spec.name,
            vehicle.effectors.len()
        )));
    }
    let mut effectors = Vec::with_capacity(vehicle.effectors.len());
    let mut weights = [1.0; MAX_EFFECTORS];
    for (i, (e, spec)) in vehicle
        .effectors
        .iter()
        .zip(&vehicle.spec.effectors)
        .enumerate()
    {
        let place = Written {
            file: Place::Vehicle,
            at: spec.at,
            params_at: spec.key("params"),
            params: Some(&spec.params),
        };
        if registry.get(&e.model_id).map(|d| d.kind) != Some(PluginKind::Effector) {
            // Let the registry produce its "unknown id / wrong kind" error.
            registry
                .new_effector(&e.model_id, &Value::Null)
                .map_err(at_plugin(&place))?;
        }
        let mut model = registry
            .new_effector_placed(
                &e.model_id,
                &effector_params(e, &spec.params),
                placement(registry, spec.isolation, &e.model_id),
            )
            .map_err(at_plugin(&place))?;
        let [input_min, input_max] = model
            .input_bounds()
            .map_err(|f| at(&place)(BuildError::Fault(f)))?;
        let geometry = EffectorGeometry {
            position_m: e.position_m,
            direction: e.direction,
            input_min,
            input_max,
        };
        weights[i] = e.weight;
        effectors.push(EffectorSlot {
            name: e.name.clone(),
            geometry,
            model: Slot::new(
                SlotId::Effector(i),
                format!("effector.{}", e.name),
                e.model_id.clone(),
                model,
            ),
        });
    }
    Ok(ChainParts {
        modes,
        velocity,
        orientation,
        reactive,
        deliberative,
        allocator,
        effectors,
        allocation: AllocationConfig {
            dof_selected: vehicle.dof_selected,
            weights,
            dof_priority: [1.0; 6],
            density_kgpm3: vehicle.spec.water_density_kgpm3,
        },
    })
}
