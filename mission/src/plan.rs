//! The expanded mission: subtrees inlined, parameters substituted, lawnmowers turned into
//! tracks, defaults merged, positions converted to {n} (north, east metres) and every value in
//! SI units. The helm is built from this; nothing here needs the YAML any more.

pub use super::spec::{Action, NavSourceName, OnTimeout, RecommendationPolicy};
use seahelm_plugin_api::Constraints;
use serde_saphyr::Location;

/// Indices into [`Plan::modes`], the table of guidance-mode plugin ids built at load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ModeIds {
    pub frontal: u16,
    pub vertical: u16,
    pub horizontal: u16,
}

impl ModeIds {
    /// The mode table indices in plane order [frontal, vertical, horizontal], as the chain's
    /// `ChainInput::modes` takes them.
    pub fn indices(&self) -> [usize; 3] {
        [
            self.frontal as usize,
            self.vertical as usize,
            self.horizontal as usize,
        ]
    }
}

/// The guidance plane a mode serves (Sec. 4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    Frontal,
    Vertical,
    Horizontal,
}

/// One expanded node.
#[derive(Debug, Clone)]
pub struct PlanNode {
    /// Full path of the node in the expanded tree, e.g. `tree/survey/leg 3`.
    pub path: String,
    /// The node's kind as the mission writes it, its YAML key (`subtree` for a call,
    /// `track` for a lawnmower's legs and turns).
    pub key: &'static str,
    pub kind: PlanKind,
    pub children: Vec<PlanNode>,
    /// Where the node was written (for a subtree's nodes: inside the subtree definition).
    pub at: Location,
}

#[derive(Debug, Clone, PartialEq)]
pub enum PlanKind {
    Sequence,
    MemorySequence,
    Fallback,
    ReactiveSequence,
    ReactiveFallback,
    Parallel {
        success_threshold: u32,
        failure_threshold: u32,
    },
    Timeout {
        after_s: f64,
    },
    Retry {
        times: u32,
    },
    Repeat {
        times: u32,
    },
    Invert,
    ForceSuccess,
    ForceFailure,
    Condition(Condition),
    Behaviour(Behaviour),
}

/// Conditions: SUCCESS when true, FAILURE when false; never RUNNING.
#[derive(Debug, Clone, PartialEq)]
pub enum Condition {
    /// min ≤ depth ≤ max, m.
    Depth { min_m: f64, max_m: f64 },
    /// min ≤ altitude ≤ max, m; FAILURE without bottom lock.
    Altitude { min_m: f64, max_m: f64 },
    /// Horizontal position inside the polygon (vertices north, east in m).
    InsidePolygon { points: Vec<[f64; 2]> },
    /// Horizontal distance to `point` ≤ `max_m`.
    DistanceFrom { point: [f64; 2], max_m: f64 },
    /// at_least ≤ mission time < less_than, s.
    Elapsed { at_least_s: f64, less_than_s: f64 },
    /// The navigation source is one of these.
    NavSource { any_of: Vec<NavSourceName> },
    /// GPS fix age ≤ max, s.
    GpsFixAge { max_s: f64 },
    /// All listed effectors available.
    ActuatorsAvailable { indices: Vec<u8> },
}

/// The bit mask of effector `indices` (vehicle-file order, each below
/// `seahelm_plugin_api::MAX_EFFECTORS`, as the expander checks): bit i for effector i.
pub fn effector_mask(indices: &[u8]) -> u16 {
    indices.iter().fold(0, |m, &i| m | (1 << (i & 15)))
}

/// A behaviour leaf: what it flies, its goal parameters and its constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Behaviour {
    pub kind: BehaviourKind,
    /// Target depth d_des, m (for profile: unused, see `BehaviourKind::Profile`).
    pub depth_m: f64,
    /// Where the deepest depth this behaviour flies is written (its own `depth`, a profile's
    /// `lower`, or `defaults.depth`); unknown for a built-in default.
    pub depth_at: Location,
    pub speed_mps: f64,
    pub heading_rad: Option<f64>,
    pub roll_rad: f64,
    /// Timeout, tolerances, pitch and heave limits, minimum altitude.
    pub constraints: Constraints,
    pub on_timeout: OnTimeout,
    pub modes: ModeIds,
}

#[derive(Debug, Clone, PartialEq)]
pub enum BehaviourKind {
    /// Track S→D; `from: None` means the previous destination if reached, else the position at
    /// start.
    Track {
        from: Option<[f64; 2]>,
        to: [f64; 2],
    },
    /// Profile along S→D between `upper_m` and `lower_m`, holding `hold_s` at each, with
    /// pitch limits forced to ±`pitch_rad` while changing depth (Sec. 5.2).
    Profile {
        from: Option<[f64; 2]>,
        to: [f64; 2],
        upper_m: f64,
        lower_m: f64,
        hold_s: f64,
        pitch_rad: f64,
    },
    /// Keep station at `at` (None: the position at start) for `duration_s`.
    Hover {
        at: Option<[f64; 2]>,
        duration_s: f64,
    },
    /// Change depth on the spot; completes on (2).
    Dive,
    /// Go to 0 m; completes on (2), then once at the surface on the first fix newer than the
    /// behaviour's start, at most [`SURFACE_FIX_MAX_AGE_S`] old, landing within
    /// [`SURFACE_FIX_CONVERGED_WITHIN_M`] of the estimate (or not fused at all), or when
    /// `await_fix_s` has passed at the surface without one. `await_fix_s` = 0: on (2) alone.
    Surface { await_fix_s: f64 },
    /// Wait at the surface for a fix newer than the behaviour's start and at most `max_age_s`
    /// old, landing within `converged_within_m`, m, of the estimate (or not fused at all).
    WaitGpsFix {
        max_age_s: f64,
        converged_within_m: f64,
    },
}

/// The age limit a `surface` puts on the fix it waits for, s (as `wait_gps_fix`'s default).
pub const SURFACE_FIX_MAX_AGE_S: f64 = 5.0;
/// How close to the estimate the fix a `surface` waits for must land, m (as
/// `wait_gps_fix`'s default).
pub const SURFACE_FIX_CONVERGED_WITHIN_M: f64 = 5.0;

/// A health check, ready to run.
#[derive(Debug, Clone, PartialEq)]
pub struct HealthCheck {
    pub name: String,
    pub kind: CheckKind,
    pub action: Action,
    pub debounce_s: f64,
    pub clear_after_s: f64,
    pub escalate_after_s: Option<f64>,
    pub at: Location,
}

impl HealthCheck {
    /// The `plugin` check the helm runs when a mission declares none: a slot of the chain
    /// with no working plugin left (its plugin faulted and no fallback took over) raises the
    /// emergency at once (no debounce). A vehicle never flies on without a stage of its chain.
    pub fn default_plugin() -> HealthCheck {
        use crate::fields::health as H;
        HealthCheck {
            name: "plugin (default)".to_string(),
            kind: CheckKind::Plugin,
            action: Action::Emergency,
            debounce_s: 0.0,
            clear_after_s: H::CLEAR_AFTER.default_value().unwrap_or(0.0),
            escalate_after_s: None,
            at: Location::UNKNOWN,
        }
    }

    /// The `link` check the helm runs when a mission declares none: a vehicle on the link
    /// silent for 1 s raises the emergency at once (no debounce).
    pub fn default_link() -> HealthCheck {
        use crate::fields::health as H;
        HealthCheck {
            name: "link (default)".to_string(),
            kind: CheckKind::Link {
                silent_after_s: crate::checks::link::SILENT_AFTER
                    .default_value()
                    .unwrap_or(1.0),
            },
            action: Action::Emergency,
            debounce_s: 0.0,
            clear_after_s: H::CLEAR_AFTER.default_value().unwrap_or(0.0),
            escalate_after_s: None,
            at: Location::UNKNOWN,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum CheckKind {
    MaxDepth {
        limit_m: f64,
        hysteresis_m: f64,
    },
    MinAltitude {
        limit_m: f64,
        hysteresis_m: f64,
    },
    DepthSensor {
        stale_after_s: f64,
        frozen_after_s: Option<f64>,
        max_jump_m: Option<f64>,
    },
    Navigation {
        allowed: Vec<NavSourceName>,
    },
    /// Bit i set: watch effector i.
    Actuators {
        mask: u16,
    },
    Plugin,
    MissionTimeout {
        limit_s: f64,
    },
    Geofence {
        polygon: Vec<[f64; 2]>,
    },
    Leak,
    /// Nothing from the vehicle over its link for longer than `silent_after_s`, s.
    Link {
        silent_after_s: f64,
    },
}

/// Settings `run::build` passes to guidance plugins (not per behaviour in the paper's missions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceSettings {
    /// Look-ahead l of (8), m; `None`: the mission does not state it, and the mode keeps
    /// its own parameter.
    pub look_ahead_m: Option<f64>,
    /// Integral cross-track term of (9) on or off; `None`: the mission does not state it.
    pub integral_cross_track: Option<bool>,
}

/// A no-go zone (Sec. 4.2): a simple polygon in the horizontal plane of {n}.
#[derive(Debug, Clone, PartialEq)]
pub struct NoGoZone {
    pub name: String,
    /// Vertices [north, east], m, in the order written.
    pub polygon: Vec<[f64; 2]>,
}

impl NoGoZone {
    /// The zones as the plugins' `no_go_zones` JSON parameter:
    /// `[{"name": .., "polygon": [[north_m, east_m], ..]}, ..]`.
    pub fn to_param(zones: &[NoGoZone]) -> serde_json::Value {
        serde_json::Value::Array(
            zones
                .iter()
                .map(|z| serde_json::json!({"name": z.name, "polygon": z.polygon}))
                .collect(),
        )
    }
}

/// The whole expanded mission.
#[derive(Debug, Clone)]
pub struct Plan {
    pub tree: PlanNode,
    pub abort: PlanNode,
    pub health: Vec<HealthCheck>,
    pub recommendation_policy: RecommendationPolicy,
    /// No-go zones of `avoidance.no_go_zones`, validated simple polygons in {n}.
    pub no_go_zones: Vec<NoGoZone>,
    /// Avoidance strategies the mission adds after the vehicle's (`avoidance.strategies`).
    pub avoidance_strategies:
        Vec<seahelm_common::spans::Keyed<seahelm_common::plugin_slot::PluginSlot>>,
    /// Guidance-mode plugin ids (`seahelm.guidance.*`); [`ModeIds`] index this table.
    pub modes: Vec<String>,
    /// Where each of [`Plan::modes`] is first written in the mission file (`defaults.modes`
    /// for the mission's own triplet): the place an error about that mode points at.
    pub mode_at: Vec<Location>,
    pub guidance: GuidanceSettings,
    /// Mission defaults as behaviours see them (used for detours and the default abort).
    pub default_behaviour: Behaviour,
}

impl Plan {
    /// Adds vehicle-level default health checks: each default whose kind of check the mission
    /// does not declare itself (the mission's own threshold wins).
    pub fn merge_health_defaults(&mut self, defaults: &[HealthCheck]) {
        for d in defaults {
            let same = |h: &HealthCheck| {
                std::mem::discriminant(&h.kind) == std::mem::discriminant(&d.kind)
            };
            if !self.health.iter().any(same) {
                self.health.push(d.clone());
            }
        }
    }

    /// Whether the mission declares a `plugin` health check (otherwise the helm runs
    /// [`HealthCheck::default_plugin`]).
    pub fn declares_plugin_check(&self) -> bool {
        self.health.iter().any(|h| h.kind == CheckKind::Plugin)
    }

    /// The health checks the helm runs: the mission's own, then
    /// [`HealthCheck::default_plugin`] when the mission declares no `plugin` check and
    /// [`HealthCheck::default_link`] when it declares no `link` check.
    pub fn effective_health(&self) -> Vec<HealthCheck> {
        let mut checks = self.health.clone();
        if !self.declares_plugin_check() {
            checks.push(HealthCheck::default_plugin());
        }
        if !self
            .health
            .iter()
            .any(|h| matches!(h.kind, CheckKind::Link { .. }))
        {
            checks.push(HealthCheck::default_link());
        }
        checks
    }

    /// The shortest `silent_after` of the `link` checks the helm runs, s: how long a vehicle
    /// on the link may be silent before the first of them trips.
    pub fn link_silent_after_s(&self) -> f64 {
        self.effective_health()
            .iter()
            .filter_map(|h| match h.kind {
                CheckKind::Link { silent_after_s } => Some(silent_after_s),
                _ => None,
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Every behaviour in the main tree and the abort branch, depth first.
    pub fn behaviours(&self) -> Vec<(&PlanNode, &Behaviour)> {
        fn walk<'a>(n: &'a PlanNode, out: &mut Vec<(&'a PlanNode, &'a Behaviour)>) {
            if let PlanKind::Behaviour(b) = &n.kind {
                out.push((n, b));
            }
            for c in &n.children {
                walk(c, out);
            }
        }
        let mut out = Vec::new();
        walk(&self.tree, &mut out);
        walk(&self.abort, &mut out);
        out
    }
}
