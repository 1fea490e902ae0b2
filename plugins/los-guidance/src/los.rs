//! What the two LOS modes share: the track bookkeeping, the S = D fallback, the heading-rate
//! limit and the outputs. Each mode supplies only its correction law.

use crate::track::{track_error, HeadingLimiter, TrackError};
use seahelm_gnc::angle::wrap_pi;
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;

/// The correction a LOS variant adds to plain LOS, and its internal state.
pub trait Correction {
    /// Heading demand before rate limiting, rad, from the track error and look-ahead Δ (m).
    fn heading(&self, e: &TrackError, look_ahead_m: f64) -> f64;
    /// Advances the internal state by dt (explicit Euler), after `heading` was evaluated.
    fn integrate(&mut self, e: &TrackError, look_ahead_m: f64, dt_s: f64);
    /// Forgets the state: it belongs to one track.
    fn reset(&mut self);
}

/// A LOS guidance mode for the horizontal plane.
#[derive(Debug, Clone)]
pub struct LosMode<C> {
    pub look_ahead_m: f64,
    pub limiter: HeadingLimiter,
    pub correction: C,
    /// The track the correction state belongs to, as (S, D).
    track: Option<([f64; 2], [f64; 2])>,
}

impl<C: Correction> LosMode<C> {
    pub fn new(look_ahead_m: f64, max_heading_rate_degps: f64, correction: C) -> LosMode<C> {
        LosMode {
            look_ahead_m,
            limiter: HeadingLimiter::new(max_heading_rate_degps.to_radians()),
            correction,
            track: None,
        }
    }

    /// Forgets all state, the heading limiter included, as the plugin contract requires:
    /// after a reset the same inputs give the same outputs. The first demand after a reset
    /// starts from the vehicle's own heading. Waypoint switches do not need a reset: the
    /// mode sees the track change itself, clears its correction and keeps the limiter, so
    /// the heading demand stays within its rate bound across the switch.
    pub fn reset(&mut self) {
        self.correction.reset();
        self.track = None;
        self.limiter = HeadingLimiter::new(self.limiter.max_rate_radps);
    }

    pub fn step(
        &mut self,
        input: &GuidanceInput,
        out: &mut PlaneOutput,
    ) -> Result<(), PluginError> {
        check(input)?;
        let goal = &input.goal;
        let (s, d) = (goal.start_ne_m, goal.destination_ne_m);
        // The host resets a mode only when it becomes active, not on a track change: the
        // change is caught here, so that an integral never carries over to another track.
        if self.track != Some((s, d)) {
            self.reset();
            self.track = Some((s, d));
        }
        let p = input.nav.ne_m();
        let psi = input.nav.euler_rad[2];
        let to_go = (d[0] - p[0]).hypot(d[1] - p[1]);
        let bearing = |q: [f64; 2]| (q[1] - p[1]).atan2(q[0] - p[0]);
        let (target, cross) = match track_error(s, d, p) {
            // The ends of the track, as the paper's (10) clamps the track-following target:
            // once the look-ahead point would lie past D the mode steers straight at D (and
            // turns back to it after an overshoot, instead of flying on along the extended
            // line); while it would lie behind S it steers at S. The correction is held.
            Some(e) if e.along_track_m + self.look_ahead_m > e.length_m => {
                (bearing(d), ROption::RSome(e.cross_track_m))
            }
            Some(e) if e.along_track_m + self.look_ahead_m < 0.0 => {
                (bearing(s), ROption::RSome(e.cross_track_m))
            }
            Some(e) => {
                let t = self.correction.heading(&e, self.look_ahead_m);
                self.correction.integrate(&e, self.look_ahead_m, input.dt_s);
                (t, ROption::RSome(e.cross_track_m))
            }
            // S = D: no track, so plain LOS towards D with the correction held (neither
            // used nor integrated), and no cross-track error to report. At D itself the
            // bearing is undefined and the last demand is held.
            None if to_go > 1e-9 => (bearing(d), ROption::RNone),
            None => (self.limiter.last().unwrap_or(psi), ROption::RNone),
        };
        let psi_d = self.limiter.step(wrap_pi(target), psi, input.dt_s);
        *out = PlaneOutput::INACTIVE;
        out.setpoints.linear[0] = Setpoint::active(goal.cruise_speed_mps);
        out.setpoints.angular[2] = Setpoint::active(psi_d);
        out.feedback.range_to_go_m = ROption::RSome(to_go);
        out.feedback.cross_track_m = cross;
        Ok(())
    }
}

/// Rejects inputs that would poison the state; the message names the field.
fn check(input: &GuidanceInput) -> Result<(), PluginError> {
    let bad = |what: &str, v: f64| {
        Err(PluginError::invalid_input(format!(
            "guidance input: {what} = {v} is not finite"
        )))
    };
    if !(input.dt_s > 0.0 && input.dt_s.is_finite()) {
        return Err(PluginError::invalid_input(format!(
            "guidance input: dt_s = {} s must be finite and > 0",
            input.dt_s
        )));
    }
    let g = &input.goal;
    for (what, v) in [
        ("nav.position_ned_m[0]", input.nav.position_ned_m[0]),
        ("nav.position_ned_m[1]", input.nav.position_ned_m[1]),
        ("nav.euler_rad[2]", input.nav.euler_rad[2]),
        ("goal.start_ne_m[0]", g.start_ne_m[0]),
        ("goal.start_ne_m[1]", g.start_ne_m[1]),
        ("goal.destination_ne_m[0]", g.destination_ne_m[0]),
        ("goal.destination_ne_m[1]", g.destination_ne_m[1]),
        ("goal.cruise_speed_mps", g.cruise_speed_mps),
    ] {
        if !v.is_finite() {
            return bad(what, v);
        }
    }
    Ok(())
}
