//! Health checks (Sec. 4: "basic health checks at each time step"). Each check turns the
//! tick's inputs into "bad" or "good", with
//! - a debounce: it trips only after being bad continuously for `debounce` seconds;
//! - hysteresis: numeric checks trip beyond `limit` but stay tripped until back by
//!   `hysteresis` (max depth: trips at d̂ > limit, bad while d̂ > limit − hysteresis; min
//!   altitude: trips at ĥ < limit, bad while ĥ < limit + hysteresis), and any tripped check
//!   clears only after `clear_after` seconds of good;
//! - escalation: while still tripped `escalate_after` seconds after its countermeasure, it
//!   moves to the next one (warn → skip → abort → emergency).
//!
//! Choices: a missing altitude (no bottom lock) is not a min-altitude violation — far from
//! the seabed the DVL loses lock, as on ALR4M130; a depth-sensor jump latches (after an
//! offset the sensor is untrusted for the rest of the mission); a NaN reading flagged valid
//! is a fault at once.

use super::conditions::actuators_available;
use super::events::Logs;
use super::HelmInputs;
use abi_stable::std_types::ROption;
use seahelm_common::events::{CheckId, Countermeasure, Event};
use seahelm_mission::plan::{Action, CheckKind, HealthCheck, NavSourceName};

/// Run state of one check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckState {
    pub tripped: bool,
    /// Countermeasure level in force while tripped.
    pub level: Action,
    bad_since: f64,
    good_since: f64,
    level_since: f64,
    // Depth-sensor tracking.
    last_valid_t: f64,
    last_value: f64,
    same_since: f64,
    seen: bool,
    jumped: bool,
}

impl CheckState {
    fn new(action: Action) -> Self {
        CheckState {
            tripped: false,
            level: action,
            bad_since: f64::NAN,
            good_since: f64::NAN,
            level_since: 0.0,
            last_valid_t: f64::NAN,
            last_value: f64::NAN,
            same_since: f64::NAN,
            seen: false,
            jumped: false,
        }
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Health {
    pub checks: Vec<HealthCheck>,
    pub state: Vec<CheckState>,
}

fn next(a: Action) -> Action {
    match a {
        Action::Warn => Action::Skip,
        Action::Skip => Action::Abort,
        Action::Abort | Action::Emergency => Action::Emergency,
    }
}

/// The countermeasure of a check's action, as its events name it.
fn countermeasure(a: Action) -> Countermeasure {
    match a {
        Action::Warn => Countermeasure::Warn,
        Action::Skip => Countermeasure::Skip,
        Action::Abort => Countermeasure::Abort,
        Action::Emergency => Countermeasure::Emergency,
    }
}

/// Whether the check's condition is bad on this tick (tracking sensor history as it goes).
fn bad(c: &HealthCheck, s: &mut CheckState, inp: &HelmInputs, t_start: f64) -> bool {
    let t = inp.t;
    match &c.kind {
        CheckKind::MaxDepth {
            limit_m,
            hysteresis_m,
        } => {
            let limit = if s.tripped {
                limit_m - hysteresis_m
            } else {
                *limit_m
            };
            inp.nav.depth_m() > limit
        }
        CheckKind::MinAltitude {
            limit_m,
            hysteresis_m,
        } => match inp.nav.altitude_m {
            ROption::RSome(h) => {
                h < if s.tripped {
                    limit_m + hysteresis_m
                } else {
                    *limit_m
                }
            }
            ROption::RNone => false,
        },
        CheckKind::DepthSensor {
            stale_after_s,
            frozen_after_s,
            max_jump_m,
        } => {
            let r = inp.depth_sensor_m;
            let mut nan = false;
            if inp.depth_sensor_valid {
                if r.is_finite() {
                    if s.seen {
                        if let Some(j) = max_jump_m {
                            if (r - s.last_value).abs() > *j {
                                s.jumped = true;
                            }
                        }
                        if r.to_bits() != s.last_value.to_bits() {
                            s.same_since = t;
                        }
                    } else {
                        s.same_since = t;
                    }
                    s.seen = true;
                    s.last_value = r;
                    s.last_valid_t = t;
                } else {
                    nan = true;
                }
            }
            let since_valid = if s.last_valid_t.is_nan() {
                t - t_start
            } else {
                t - s.last_valid_t
            };
            let valid_now = inp.depth_sensor_valid && r.is_finite();
            let stale = !valid_now && since_valid >= *stale_after_s;
            let frozen = frozen_after_s.is_some_and(|f| s.seen && t - s.same_since >= f);
            nan || stale || frozen || s.jumped
        }
        CheckKind::Navigation { allowed } => !allowed.contains(&NavSourceName::of(inp.nav.source)),
        CheckKind::Actuators { mask } => !actuators_available::all_available(inp, *mask),
        CheckKind::Plugin => inp.plugin_faulted,
        CheckKind::MissionTimeout { limit_s } => t - t_start > *limit_s,
        CheckKind::Geofence { polygon } => {
            !seahelm_gnc::zones::point_in_polygon(inp.nav.ne_m(), polygon)
        }
        CheckKind::Leak => inp.leak,
        CheckKind::Link { silent_after_s } => inp.vehicle_silent_s > *silent_after_s,
    }
}

impl Health {
    pub fn new(checks: &[HealthCheck]) -> Self {
        Health {
            state: checks.iter().map(|c| CheckState::new(c.action)).collect(),
            checks: checks.to_vec(),
        }
    }

    /// Runs every check once; returns the strongest countermeasure that became due on this
    /// tick (a trip or an escalation), if any.
    pub fn update(&mut self, inp: &HelmInputs, t_start: f64, logs: &mut Logs) -> Option<Action> {
        let t = inp.t;
        let mut due: Option<Action> = None;
        for (i, (c, s)) in self.checks.iter().zip(self.state.iter_mut()).enumerate() {
            let is_bad = bad(c, s, inp, t_start);
            let mut fire = None;
            if !s.tripped {
                if is_bad {
                    if s.bad_since.is_nan() {
                        s.bad_since = t;
                    }
                    if t - s.bad_since >= c.debounce_s {
                        s.tripped = true;
                        s.level = c.action;
                        s.level_since = t;
                        s.good_since = f64::NAN;
                        logs.event(
                            t,
                            Event::HealthTripped {
                                check: CheckId(i as u32),
                                countermeasure: countermeasure(s.level),
                            },
                        );
                        fire = Some(s.level);
                    }
                } else {
                    s.bad_since = f64::NAN;
                }
            } else if is_bad {
                s.good_since = f64::NAN;
                if let Some(e) = c.escalate_after_s {
                    if t - s.level_since >= e && s.level != Action::Emergency {
                        s.level = next(s.level);
                        s.level_since = t;
                        logs.event(
                            t,
                            Event::HealthEscalated {
                                check: CheckId(i as u32),
                                countermeasure: countermeasure(s.level),
                            },
                        );
                        fire = Some(s.level);
                    }
                }
            } else {
                if s.good_since.is_nan() {
                    s.good_since = t;
                }
                if t - s.good_since >= c.clear_after_s {
                    s.tripped = false;
                    s.bad_since = f64::NAN;
                    s.level = c.action;
                    logs.event(
                        t,
                        Event::HealthCleared {
                            check: CheckId(i as u32),
                        },
                    );
                }
            }
            if let Some(a) = fire {
                if a == Action::Warn {
                    logs.event(
                        t,
                        Event::Warning {
                            check: CheckId(i as u32),
                        },
                    );
                }
                due = Some(due.map_or(a, |d| d.max(a)));
            }
        }
        due
    }
}
