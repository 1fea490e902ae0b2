//! Actuator fault detection, isolation and classification (FDI) in the executive, and the
//! compensation of a stuck actuator's force: the "active management of actuator faults"
//! the paper names as future work (Sec. 6), on top of the availability ε_i of Sec. 4.5.
//!
//! **Detection.** Every control tick, for each actuator i still healthy, a reference model
//! of the healthy actuator (the vehicle file's lag T, rate limit ρ and bounds) is advanced
//! on the command the executive sent over the last period,
//!
//! ```text
//! u̇_ref = clamp((clamp(u_cmd, u_min, u_max) − u_ref)/T, −ρ, ρ),   u_ref ∈ [u_min, u_max]
//! ```
//!
//! discretised exactly for the lag (u += (u_cmd − u)(1 − e^(−h/T))) then rate-clamped, in
//! sub-steps h ≤ [`MODEL_STEP_S`]. The residual r_i = u_measured − u_ref is compared with a
//! threshold r̄_i = `threshold_fraction`·(u_max − u_min); |r_i| > r̄_i continuously for
//! `debounce_s` isolates the actuator. Because the model saturates and rate-limits as the
//! actuator does, a healthy actuator slewing at its rate limit or parked on a bound leaves
//! only the feedback noise in r_i (σ ≪ r̄_i), so neither raises an alarm; scattered samples
//! over the threshold cannot isolate either (the debounce needs every tick of `debounce_s`
//! over it, and one tick under resets it).
//!
//! **Isolation.** Latched: ε_i = 0 for the rest of the run, so the TCM (18) and the
//! allocation are rebuilt over the others.
//!
//! **Health reports.** An effector with its own health monitor (`sensors.actuator_health`
//! of the vehicle file: a thruster driver's fault flag, a fin servo's alarm) that reports
//! itself failed is isolated on that tick, without a residual: the availability update of
//! Sec. 4.5 "identified by the actuator's internal health system". A dead actuator at
//! neutral, which no residual can see until it is commanded away from neutral, is known
//! as soon as its monitor says so. The residual detection stays for the failures no
//! monitor reports (a monitor that is itself frozen or silent, a vehicle without one).
//!
//! **Classification.** From the last [`WINDOW`] measured positions (1 s at the 10 Hz control
//! rate): an isolated actuator whose measured positions span at most r̄_i/2 is holding
//! still, at û_i = the mean of its measured positions since it stopped moving (the noise
//! averages out as 1/√N). At its neutral input (|û_i − u_0| ≤ r̄_i/2, u_0 = 0 clamped into
//! the bounds) it produces no force: **dead** (a thruster that spun down). Elsewhere it is
//! **stuck at û_i** and still produces f_i = h(û_i) at the current flow. Otherwise it is
//! **unresponsive** (moving, but not as commanded) until it stops.
//!
//! **Compensation** ([`fixed_wrench`]): a stuck actuator's wrench τ_f = Σ t_i·h_i(û_i) (t_i
//! the TCM column (17), h_i the effector model (16) at the current flow speed, the same
//! plugin the allocation inverts) is subtracted from the demand before allocating:
//! the healthy effectors are asked for τ_d − τ_f, so that together with the stuck one the
//! vehicle gets τ_d. The ABI's `AllocationProblem` (frozen) has no field for a known fixed
//! force, so the subtraction is done here, on `demand`.
//!
//! Units: inputs u in rad (control surfaces) or rad/s (thrusters), as the vehicle's
//! effectors; time in s. The tick path allocates nothing (fixed-size arrays); a change of
//! diagnosis is an [`Event::ActuatorFault`] with the numbers, printed at the edge.

use super::chain::EffectorSlot;
pub use seahelm_common::events::Diagnosis;
use seahelm_common::events::{Event, EventLog};
use seahelm_common::readings::ActuatorHealth;
use seahelm_plugin_api::{FlowState, MAX_EFFECTORS};
pub use seahelm_vehicle::actuator::{ActuatorModel, MODEL_STEP_S};
use seahelm_vehicle::{Effector, FaultDetectionSpec};

/// Measured positions kept for the classification (one per control tick).
pub const WINDOW: usize = 10;

/// Detector settings (from the vehicle file's `fault_detection`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdiConfig {
    pub enabled: bool,
    pub compensate_stuck: bool,
    /// r̄ / (u_max − u_min).
    pub threshold_fraction: f64,
    /// s.
    pub debounce_s: f64,
}

impl From<&FaultDetectionSpec> for FdiConfig {
    fn from(s: &FaultDetectionSpec) -> FdiConfig {
        FdiConfig {
            enabled: s.enabled,
            compensate_stuck: s.compensate_stuck,
            threshold_fraction: s.threshold_fraction,
            debounce_s: s.debounce_s,
        }
    }
}

impl Default for FdiConfig {
    fn default() -> Self {
        FdiConfig::from(&FaultDetectionSpec::default())
    }
}

/// The detector of one actuator.
#[derive(Debug, Clone, Copy)]
pub struct Channel {
    pub model: ActuatorModel,
    /// r̄, rad or rad/s.
    pub threshold: f64,
    /// u_ref.
    pub reference: f64,
    /// Last residual r = u_measured − u_ref.
    pub residual: f64,
    /// How long |r| has been over r̄, s.
    pub over_s: f64,
    pub diagnosis: Diagnosis,
    /// Time of isolation, s (NaN while healthy).
    pub isolated_at_s: f64,
    /// Isolated on the effector's health monitor's report (not by the residual).
    pub reported: bool,
    window: [f64; WINDOW],
    window_len: usize,
    window_head: usize,
    /// Running sum and count of measured positions since the actuator stopped moving.
    still_sum: f64,
    still_n: u64,
}

impl Channel {
    pub fn new(model: ActuatorModel, cfg: &FdiConfig) -> Channel {
        Channel {
            model,
            threshold: cfg.threshold_fraction * model.range(),
            reference: f64::NAN,
            residual: 0.0,
            over_s: 0.0,
            diagnosis: Diagnosis::Healthy,
            isolated_at_s: f64::NAN,
            reported: false,
            window: [0.0; WINDOW],
            window_len: 0,
            window_head: 0,
            still_sum: 0.0,
            still_n: 0,
        }
    }

    pub fn isolated(&self) -> bool {
        self.diagnosis != Diagnosis::Healthy
    }

    /// One control tick: `measured` now, after `cmd` was applied for `dt` s (`cmd` NaN on
    /// the first tick, which only initialises the model at the measurement), and what the
    /// effector's health monitor says. A reported failure isolates at once; otherwise the
    /// residual decides, when `cfg.enabled`. Returns true when the diagnosis changed class
    /// (healthy → isolated, unresponsive → dead, or a stuck estimate moving by more than
    /// r̄/2).
    pub fn update(
        &mut self,
        t: f64,
        measured: f64,
        cmd: f64,
        dt: f64,
        cfg: &FdiConfig,
        report: ActuatorHealth,
    ) -> bool {
        let failed = report == ActuatorHealth::Failed;
        if !measured.is_finite() {
            // No position to compare or classify by; timers hold. A reported failure still
            // isolates: the monitor does not need the feedback.
            if failed && !self.isolated() {
                self.isolate(t);
                self.diagnosis = Diagnosis::Unresponsive;
                return true;
            }
            return false;
        }
        self.window[self.window_head] = measured;
        self.window_head = (self.window_head + 1) % WINDOW;
        self.window_len = (self.window_len + 1).min(WINDOW);
        if !self.isolated() {
            if failed {
                self.isolate(t);
            } else {
                if !cfg.enabled {
                    return false;
                }
                if !self.reference.is_finite() {
                    self.reference = measured.clamp(self.model.bounds[0], self.model.bounds[1]);
                    return false;
                }
                self.reference = self.model.advance(self.reference, cmd, dt);
                self.residual = measured - self.reference;
                if self.residual.abs() > self.threshold {
                    self.over_s += dt;
                } else {
                    self.over_s = 0.0;
                }
                if self.over_s < cfg.debounce_s - 1e-9 {
                    return false;
                }
                self.isolated_at_s = t;
            }
        }
        let before = self.diagnosis;
        self.diagnosis = self.classify();
        match (before, self.diagnosis) {
            (Diagnosis::Stuck(a), Diagnosis::Stuck(b)) => (a - b).abs() > self.threshold / 2.0,
            (a, b) => std::mem::discriminant(&a) != std::mem::discriminant(&b),
        }
    }

    /// Isolated at `t` on the health monitor's report.
    fn isolate(&mut self, t: f64) {
        self.isolated_at_s = t;
        self.reported = true;
    }

    /// Dead, stuck at the running mean, or unresponsive, from the measured window.
    fn classify(&mut self) -> Diagnosis {
        let band = self.threshold / 2.0;
        let w = &self.window[..self.window_len];
        let (lo, hi) = w
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
        if self.window_len < WINDOW || hi - lo > band {
            self.still_n = 0;
            self.still_sum = 0.0;
            return Diagnosis::Unresponsive;
        }
        if self.still_n == 0 {
            self.still_sum = w.iter().sum();
            self.still_n = WINDOW as u64;
        } else {
            let newest = self.window[(self.window_head + WINDOW - 1) % WINDOW];
            self.still_sum += newest;
            self.still_n += 1;
        }
        let u = self.still_sum / self.still_n as f64;
        if (u - self.model.neutral()).abs() <= band {
            Diagnosis::Dead
        } else {
            Diagnosis::Stuck(u)
        }
    }
}

/// One entry of `actuator_faults` in `summary.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FaultReport {
    pub effector: String,
    /// Index in vehicle-file order.
    pub index: usize,
    /// `dead`, `stuck` or `unresponsive`.
    pub classification: &'static str,
    /// The estimated stuck input: degrees for a control surface, rad/s for a thruster
    /// (`null` unless stuck).
    pub value: Option<f64>,
    /// `deg` or `rad_s`.
    pub unit: &'static str,
    /// Mission time of the isolation, s.
    pub isolated_at_s: f64,
    /// Its force is subtracted from the demand (stuck, with `compensate_stuck`).
    pub compensated: bool,
    /// How it was found: `health_report` (its own monitor reported it) or `residual`.
    pub found_by: &'static str,
}

/// The FDI of one vehicle: one [`Channel`] per actuator.
#[derive(Debug, Clone)]
pub struct Fdi {
    pub config: FdiConfig,
    n: usize,
    channels: [Channel; MAX_EFFECTORS],
    thruster: [bool; MAX_EFFECTORS],
    names: Vec<String>,
    /// The commands sent at the last tick (NaN before the first).
    last_commands: [f64; MAX_EFFECTORS],
}

impl Fdi {
    pub fn new(effectors: &[Effector], config: FdiConfig) -> Fdi {
        let blank = Channel::new(ActuatorModel::NONE, &config);
        let mut channels = [blank; MAX_EFFECTORS];
        let mut thruster = [false; MAX_EFFECTORS];
        for (i, e) in effectors.iter().take(MAX_EFFECTORS).enumerate() {
            channels[i] = Channel::new(ActuatorModel::from_effector(e), &config);
            thruster[i] = e.is_thruster();
        }
        Fdi {
            config,
            n: effectors.len().min(MAX_EFFECTORS),
            channels,
            thruster,
            names: effectors.iter().map(|e| e.name.clone()).collect(),
            last_commands: [f64::NAN; MAX_EFFECTORS],
        }
    }

    /// One control tick at mission time `t`, with the measured positions now (after the
    /// last commands acted for `dt` s) and the effectors' health reports. A reported
    /// failure isolates whether or not the residual detection is enabled. Returns a bit
    /// mask of the actuators whose diagnosis changed (bit i: effector i); [`Fdi::event`]
    /// gives the event.
    pub fn update(
        &mut self,
        t: f64,
        measured: &[f64; MAX_EFFECTORS],
        reported: &[ActuatorHealth; MAX_EFFECTORS],
        dt: f64,
    ) -> u16 {
        let mut changed = 0u16;
        let cfg = self.config;
        let inputs = measured.iter().zip(&self.last_commands).zip(reported);
        for (i, (c, ((&m, &cmd), &report))) in
            self.channels[..self.n].iter_mut().zip(inputs).enumerate()
        {
            if c.update(t, m, cmd, dt, &cfg, report) {
                changed |= 1 << i;
            }
        }
        changed
    }

    /// Records the commands sent this tick (they act until the next update).
    pub fn commanded(&mut self, commands: &[f64; MAX_EFFECTORS]) {
        self.last_commands = *commands;
    }

    /// Availability ε_i (Sec. 4.5): false once isolated, and beyond the vehicle's effectors.
    pub fn available(&self) -> [bool; MAX_EFFECTORS] {
        let mut out = [false; MAX_EFFECTORS];
        for (o, c) in out.iter_mut().zip(&self.channels[..self.n]) {
            *o = !c.isolated();
        }
        out
    }

    /// The input at which each isolated, stuck actuator is held, for [`fixed_wrench`]; NaN
    /// for the others, and for all when compensation is off.
    pub fn fixed_inputs(&self) -> [f64; MAX_EFFECTORS] {
        let mut out = [f64::NAN; MAX_EFFECTORS];
        if self.config.compensate_stuck {
            for (o, c) in out.iter_mut().zip(&self.channels[..self.n]) {
                if let Diagnosis::Stuck(u) = c.diagnosis {
                    *o = u;
                }
            }
        }
        out
    }

    /// The [`Event::ActuatorFault`] of effector i: its diagnosis, the time of its isolation
    /// and its last residual.
    pub fn event(&self, i: usize) -> Event {
        let c = &self.channels[i];
        Event::ActuatorFault {
            effector: i,
            isolated_at_s: c.isolated_at_s,
            diagnosis: c.diagnosis,
            residual: c.residual,
            thruster: self.thruster[i],
            compensated: self.config.compensate_stuck,
            reported: c.reported,
        }
    }

    fn display(&self, i: usize, u: f64) -> f64 {
        if self.thruster[i] {
            u
        } else {
            u.to_degrees()
        }
    }

    /// The isolated actuators, for `summary.json`.
    pub fn report(&self) -> Vec<FaultReport> {
        (0..self.n)
            .filter(|&i| self.channels[i].isolated())
            .map(|i| {
                let c = &self.channels[i];
                let value = match c.diagnosis {
                    Diagnosis::Stuck(u) => Some(self.display(i, u)),
                    _ => None,
                };
                FaultReport {
                    effector: self.names.get(i).cloned().unwrap_or_default(),
                    index: i,
                    classification: c.diagnosis.name(),
                    value,
                    unit: if self.thruster[i] { "rad_s" } else { "deg" },
                    isolated_at_s: c.isolated_at_s,
                    compensated: value.is_some() && self.config.compensate_stuck,
                    found_by: if c.reported {
                        "health_report"
                    } else {
                        "residual"
                    },
                }
            })
            .collect()
    }
}

/// τ_f = Σ t_i·h_i(u_i, flow) over the effectors with a finite `fixed_inputs[i]` (the
/// wrench of the stuck actuators, [X, Y, Z, K, M, N] in {b}, N and N·m), through each
/// effector's own model plugin. A model that fails contributes nothing.
pub fn fixed_wrench(
    effectors: &mut [EffectorSlot],
    tcm_columns: &[[f64; 6]; MAX_EFFECTORS],
    fixed_inputs: &[f64; MAX_EFFECTORS],
    flow: &FlowState,
    t: f64,
    events: &mut EventLog,
) -> [f64; 6] {
    let mut w = [0.0; 6];
    for (i, e) in effectors.iter_mut().enumerate().take(MAX_EFFECTORS) {
        let u = fixed_inputs[i];
        if !u.is_finite() {
            continue;
        }
        let f = e.model.call(t, events, |b| b.force(u, flow)).unwrap_or(0.0);
        for (a, c) in w.iter_mut().zip(tcm_columns[i]) {
            *a += c * f;
        }
    }
    w
}
