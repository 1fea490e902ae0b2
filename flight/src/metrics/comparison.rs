//! Figures for the side-by-side comparison in docs/GNC.md (tools/gnc-compare): each one an
//! accumulator fed one control tick at a time, with the samples it counts defined precisely
//! (docs/GNC.md "What the columns mean" repeats these definitions).
//!
//! Kept apart from [`super::Metrics`] (the whole-mission figures of `summary.json`): these
//! drop the transients a comparison of steady behaviour must not count.

use seahelm_gnc::zones::{point_in_polygon, point_polygon_distance};
use seahelm_plugin_api::MAX_EFFECTORS;

/// RMS of a running sum of squares over `n` samples; 0 when there are none.
fn rms(sq: f64, n: u64) -> f64 {
    if n == 0 {
        0.0
    } else {
        (sq / n as f64).sqrt()
    }
}

/// Cross-track error on track legs after the vehicle settled: a tick counts when horizontal
/// guidance reports a cross-track error y_e (m, positive to starboard of S→D) and the track
/// (S, D) has not changed for at least `settle_s`. A waypoint switch — any change of S or
/// D — restarts the clock, so the turn onto each new leg is left out.
#[derive(Debug, Clone, Copy)]
pub struct SettledCrossTrack {
    /// Time after a track change before samples count, s.
    pub settle_s: f64,
    track: Option<[f64; 4]>,
    since_s: f64,
    sq: f64,
    n: u64,
    max: f64,
}

impl SettledCrossTrack {
    pub fn new(settle_s: f64) -> SettledCrossTrack {
        SettledCrossTrack {
            settle_s,
            track: None,
            since_s: 0.0,
            sq: 0.0,
            n: 0,
            max: 0.0,
        }
    }

    /// One tick at mission time `t_s`: the track [S_n, S_e, D_n, D_e] (m, {n}) and y_e, if
    /// horizontal guidance reported one.
    pub fn add(&mut self, t_s: f64, track: [f64; 4], cross_track_m: Option<f64>) {
        if self.track != Some(track) {
            self.track = Some(track);
            self.since_s = t_s;
        }
        if let Some(y) = cross_track_m.filter(|y| y.is_finite()) {
            if t_s - self.since_s >= self.settle_s {
                self.sq += y * y;
                self.n += 1;
                self.max = self.max.max(y.abs());
            }
        }
    }

    /// RMS of y_e over the counted ticks, m.
    pub fn rms_m(&self) -> f64 {
        rms(self.sq, self.n)
    }

    /// Largest |y_e| over the counted ticks, m.
    pub fn max_m(&self) -> f64 {
        self.max
    }

    pub fn samples(&self) -> u64 {
        self.n
    }
}

/// Depth error while a depth target is held: a tick counts when vertical guidance reports the
/// depth error d̄ = d_des − d̂ of (2) (m, positive above the target) and, since the
/// behaviour's target depth last changed (by more than 1 cm), |d̄| has once been within
/// `reached_m`. The dive or climb to a new target is left out; everything after the vehicle
/// first got there counts, overshoot included.
#[derive(Debug, Clone, Copy)]
pub struct HeldDepth {
    /// |d̄| below which the target counts as reached, m.
    pub reached_m: f64,
    target: Option<f64>,
    reached: bool,
    sq: f64,
    n: u64,
}

impl HeldDepth {
    pub fn new(reached_m: f64) -> HeldDepth {
        HeldDepth {
            reached_m,
            target: None,
            reached: false,
            sq: 0.0,
            n: 0,
        }
    }

    /// One tick: the behaviour's target depth (m, positive down) and d̄, if reported.
    pub fn add(&mut self, target_depth_m: f64, depth_error_m: Option<f64>) {
        let changed = match self.target {
            Some(d) => (d - target_depth_m).abs() > 0.01,
            None => true,
        };
        if changed {
            self.target = Some(target_depth_m);
            self.reached = false;
        }
        if let Some(e) = depth_error_m.filter(|e| e.is_finite()) {
            self.reached |= e.abs() <= self.reached_m;
            if self.reached {
                self.sq += e * e;
                self.n += 1;
            }
        }
    }

    /// RMS of d̄ over the counted ticks, m.
    pub fn rms_m(&self) -> f64 {
        rms(self.sq, self.n)
    }

    pub fn samples(&self) -> u64 {
        self.n
    }
}

/// Actuator activity Σ|Δu|: for each actuator, the sum over consecutive ticks of the change
/// of its command |u_k − u_{k−1}|, divided by its range u_max − u_min, so that 1 is one full
/// stroke from stop to stop. A tick where the actuator is unavailable or the emergency
/// bypass drives the actuators breaks the chain: the change across it is not counted.
#[derive(Debug, Clone, Copy)]
pub struct Activity {
    n: usize,
    range: [f64; MAX_EFFECTORS],
    last: [Option<f64>; MAX_EFFECTORS],
    sum: [f64; MAX_EFFECTORS],
}

impl Activity {
    /// `bounds`: [u_min, u_max] of each actuator, in its command unit.
    pub fn new(bounds: &[[f64; 2]]) -> Activity {
        let mut range = [1.0; MAX_EFFECTORS];
        for (r, b) in range.iter_mut().zip(bounds) {
            let w = b[1] - b[0];
            *r = if w.is_finite() && w > 0.0 { w } else { 1.0 };
        }
        Activity {
            n: bounds.len().min(MAX_EFFECTORS),
            range,
            last: [None; MAX_EFFECTORS],
            sum: [0.0; MAX_EFFECTORS],
        }
    }

    pub fn add(
        &mut self,
        commands: &[f64; MAX_EFFECTORS],
        available: &[bool; MAX_EFFECTORS],
        emergency: bool,
    ) {
        for i in 0..self.n {
            let u = commands[i];
            if emergency || !available[i] || !u.is_finite() {
                self.last[i] = None;
                continue;
            }
            if let Some(prev) = self.last[i] {
                self.sum[i] += (u - prev).abs() / self.range[i];
            }
            self.last[i] = Some(u);
        }
    }

    /// Σ|Δu| / range of each actuator (file order), full strokes.
    pub fn per_actuator(&self) -> &[f64] {
        &self.sum[..self.n]
    }

    /// The sum over all actuators, full strokes.
    pub fn total(&self) -> f64 {
        self.per_actuator().iter().sum()
    }
}

/// Allocation error under saturation, in flight: over the ticks where the allocation
/// reported a bound active, the mean of ‖E_DOF (τ_a − τ_d)‖ between the wrench τ_a = T·h(u*)
/// of the commands sent (18) and the regulators' demand τ_d, over the DOFs E_DOF selects
/// (Euclidean norm of N and N·m together, unit weights). Ticks under the emergency bypass
/// are left out.
#[derive(Debug, Clone, Copy)]
pub struct SaturatedAllocation {
    dof_selected: [bool; 6],
    sum: f64,
    saturated: u64,
    ticks: u64,
}

impl SaturatedAllocation {
    pub fn new(dof_selected: [bool; 6]) -> SaturatedAllocation {
        SaturatedAllocation {
            dof_selected,
            sum: 0.0,
            saturated: 0,
            ticks: 0,
        }
    }

    /// One tick: τ_d and τ_a as [X, Y, Z, K, M, N], the allocation's saturation flag.
    pub fn add(&mut self, demand: [f64; 6], achieved: [f64; 6], saturated: bool, emergency: bool) {
        if emergency {
            return;
        }
        self.ticks += 1;
        if !saturated {
            return;
        }
        let mut sq = 0.0;
        for d in (0..6).filter(|&d| self.dof_selected[d]) {
            sq += (achieved[d] - demand[d]).powi(2);
        }
        if sq.is_finite() {
            self.sum += sq.sqrt();
            self.saturated += 1;
        }
    }

    /// Mean error over the saturated ticks; 0 when none saturated.
    pub fn mean_error(&self) -> f64 {
        if self.saturated == 0 {
            0.0
        } else {
            self.sum / self.saturated as f64
        }
    }

    /// Share of the (non-emergency) ticks that saturated, 0…1.
    pub fn saturated_fraction(&self) -> f64 {
        if self.ticks == 0 {
            0.0
        } else {
            self.saturated as f64 / self.ticks as f64
        }
    }
}

/// Clearance from the mission's no-go zones: the smallest horizontal distance, over every
/// tick, from the TRUE vehicle position [north, east] (m, {n}) to any zone polygon (the zone as
/// written, not a strategy's inflated margin). A tick inside a zone makes it 0 and marks the
/// run as having entered one.
#[derive(Debug, Clone)]
pub struct NoGoClearance {
    zones: Vec<Vec<[f64; 2]>>,
    min_m: f64,
    entered: bool,
}

impl NoGoClearance {
    /// `zones`: the polygons, vertices [north, east] in m.
    pub fn new(zones: Vec<Vec<[f64; 2]>>) -> NoGoClearance {
        NoGoClearance {
            zones,
            min_m: f64::INFINITY,
            entered: false,
        }
    }

    pub fn add(&mut self, true_ne_m: [f64; 2]) {
        for z in &self.zones {
            self.entered |= point_in_polygon(true_ne_m, z);
            self.min_m = self.min_m.min(point_polygon_distance(true_ne_m, z));
        }
    }

    /// `None` when the mission has no zone (or no tick was seen); else (entered, closest m).
    pub fn result(&self) -> Option<(bool, f64)> {
        self.min_m.is_finite().then_some((self.entered, self.min_m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_go_clearance_is_the_closest_true_approach_and_flags_an_entry() {
        // The square 100 ≤ n ≤ 200, −50 ≤ e ≤ 50.
        let sq = vec![[100.0, -50.0], [200.0, -50.0], [200.0, 50.0], [100.0, 50.0]];
        let mut c = NoGoClearance::new(vec![sq.clone()]);
        assert_eq!(c.result(), None);
        c.add([0.0, 0.0]); // 100 m south of the south edge
        c.add([150.0, 80.0]); // 30 m east of the east edge
        c.add([230.0, 90.0]); // corner (200, 50): hypot(30, 40) = 50 m
        assert_eq!(c.result(), Some((false, 30.0)));
        c.add([150.0, 0.0]); // inside
        assert_eq!(c.result(), Some((true, 0.0)));
        assert_eq!(NoGoClearance::new(vec![]).result(), None);
    }

    #[test]
    fn cross_track_counts_only_settle_seconds_after_each_track_change() {
        let mut x = SettledCrossTrack::new(10.0);
        let a = [0.0, 0.0, 100.0, 0.0];
        let b = [100.0, 0.0, 100.0, 100.0];
        // Track a from t = 0: t = 0 and 5 are settling, 10 and 15 count (3, −4).
        x.add(0.0, a, Some(50.0));
        x.add(5.0, a, Some(20.0));
        x.add(10.0, a, Some(3.0));
        x.add(15.0, a, Some(-4.0));
        // Switch to b at t = 20: the turn (30 m) is left out; 30 counts (no report at 25).
        x.add(20.0, b, Some(30.0));
        x.add(25.0, b, None);
        x.add(30.0, b, Some(0.0));
        // Counted: 3, −4, 0 → RMS √(25/3) = 2.8868, max 4.
        assert_eq!(x.samples(), 3);
        assert!((x.rms_m() - (25.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(x.max_m(), 4.0);
    }

    #[test]
    fn depth_counts_from_the_first_arrival_within_reach_until_the_target_changes() {
        let mut d = HeldDepth::new(1.0);
        // Diving to 50 m: errors 40, 10 are the descent; 0.5 arrives; 2 (overshoot) counts.
        for e in [40.0, 10.0, 0.5, -2.0] {
            d.add(50.0, Some(e));
        }
        // New target 100 m: 50 is the descent, not counted; −1 arrives and counts.
        d.add(100.0, Some(50.0));
        d.add(100.0, Some(-1.0));
        // A few mm of target jitter is not a change.
        d.add(100.005, Some(1.5));
        // Counted: 0.5, −2, −1, 1.5 → Σe² = 0.25 + 4 + 1 + 2.25 = 7.5, RMS √(7.5/4).
        assert_eq!(d.samples(), 4);
        assert!((d.rms_m() - (7.5f64 / 4.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn activity_sums_normalised_command_changes_and_skips_gaps() {
        // A propeller −50…50 rad/s and a plane −0.35…0.35 rad.
        let mut a = Activity::new(&[[-50.0, 50.0], [-0.35, 0.35]]);
        let mut u = [0.0; MAX_EFFECTORS];
        let on = [true; MAX_EFFECTORS];
        a.add(&u, &on, false);
        u[0] = 10.0; // +10 → 0.1
        u[1] = 0.07; // +0.07 → 0.1
        a.add(&u, &on, false);
        u[0] = -40.0; // −50 → 0.5
        u[1] = 0.0; // −0.07 → 0.1
        a.add(&u, &on, false);
        // An emergency tick breaks the chain: neither step across it counts.
        u[1] = 0.35;
        a.add(&u, &on, true);
        u[1] = -0.35;
        a.add(&u, &on, false);
        // The plane unavailable, then back: again nothing across the gap.
        let mut off = on;
        off[1] = false;
        a.add(&u, &off, false);
        u[1] = 0.0;
        a.add(&u, &on, false);
        u[1] = 0.07; // +0.07 → 0.1
        a.add(&u, &on, false);
        let per = a.per_actuator();
        assert_eq!(per.len(), 2);
        assert!((per[0] - 0.6).abs() < 1e-12);
        assert!((per[1] - 0.3).abs() < 1e-12);
        assert!((a.total() - 0.9).abs() < 1e-12);
    }

    #[test]
    fn saturated_allocation_error_is_the_mean_over_saturated_ticks_on_selected_dofs() {
        // E_DOF = {X, M, N}.
        let mut s = SaturatedAllocation::new([true, false, false, false, true, true]);
        let demand = [100.0, 7.0, 7.0, 7.0, 50.0, 0.0];
        // Saturated: X short by 30, M short by 40 → 50 (Y, Z, K ignored).
        s.add(demand, [70.0, 0.0, 0.0, 0.0, 10.0, 0.0], true, false);
        // Saturated: N off by 10 → 10.
        s.add(demand, [100.0, 0.0, 0.0, 0.0, 50.0, 10.0], true, false);
        // Not saturated: counted in the fraction only.
        s.add(demand, [100.0, 0.0, 0.0, 0.0, 50.0, 0.0], false, false);
        s.add(demand, [100.0, 0.0, 0.0, 0.0, 50.0, 0.0], false, false);
        // Emergency: ignored entirely.
        s.add(demand, [0.0; 6], true, true);
        assert!((s.mean_error() - 30.0).abs() < 1e-12);
        assert!((s.saturated_fraction() - 0.5).abs() < 1e-12);
    }
}
