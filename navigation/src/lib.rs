//! Navigation (Sec. 4.1): a hierarchy of sources and a complementary filter for fixes.
//!
//! On every [`Navigator::update`] the source is chosen, highest first:
//! 1. [`NavSource::Ins`]: the INS solution, when the vehicle has an INS and its latest
//!    sample is valid, finite and fresher than `navigation.sensor_timeout_s`. Used directly
//!    (the INS does its own aiding, so GPS/USBL fixes are not fused on top of it).
//! 2. [`NavSource::DeadReckoningDvl`]: dead reckoning (4), p̂(t+1) = p̂(t) + R(Θ̂(t))·v̂(t)·dt,
//!    with AHRS attitude and DVL bottom-track velocity, while the DVL is locked and fresh.
//! 3. [`NavSource::DeadReckoningModel`]: dead reckoning (4) with the vehicle's steady-state
//!    surge speed for the measured propeller speed ([`Vehicle::steady_surge_speed`]), v = w = 0,
//!    passed through a first-order lag with the hull's own surge time constant
//!    ([`Vehicle::surge_time_constant_s`], ≈ 9 s on ALR): the hull does not reach a new steady
//!    speed at once, and the lag keeps the propeller tachometer's noise out of the speed
//!    estimate (and so out of the surge regulator). It starts at the steady speed when the
//!    mode is entered. That is speed through the water: an unknown current shows up as drift.
//! 4. [`NavSource::Invalid`]: no fresh, finite attitude. The estimate is held, not propagated.
//!
//! In the dead-reckoning modes a GPS or USBL fix is fused by the complementary filter (5),
//! p̂ = α·p̂_dr + (1 − α)·p_fix, on the horizontal position; depth always comes from the
//! depth sensor (or the INS). Non-finite readings are rejected (treated as missing). Every
//! change of source is an [`Event::NavSourceChanged`]; a fused fix is an [`Event::NavFix`].
//!
//! **The gain α of (5).** The paper calls α "the filter gain" and leaves its value open. A
//! fixed α = 0.9 takes 10 % of a fix however long the vehicle has dead reckoned, so the first
//! fix at the surface after a 4 h leg leaves 90 % of a kilometre of drift. Here α is the
//! Kalman weight of the two uncertainties, a dead-reckoned one that grows and the fix's, capped by the
//! vehicle's `navigation.complementary_gain`:
//!
//! - σ_dr, the 1σ horizontal uncertainty per axis (m), starts at 0 (the launch point is taken
//!   as known) and grows by r·dt on every step outside the INS mode: r =
//!   `navigation.drift_rate_dvl_m_s` with DVL bottom track, `navigation.drift_rate_model_m_s`
//!   on the model or with no attitude. Linear growth of σ is the drift of a bias (heading,
//!   velocity, current), which is what dominates dead reckoning; the INS mode sets it to 0.
//! - σ_fix is the fix's own 1σ per axis from the vehicle file: `sensors.gps.noise_std_m`, or
//!   for USBL √(`noise_std_m`² + (`range_noise_fraction`·|p̂|)²) with |p̂| the slant range
//!   from the origin.
//! - α = min(`complementary_gain`, σ_fix² / (σ_dr² + σ_fix²)); after the fix
//!   σ_dr² ← α²·σ_dr² + (1 − α)²·σ_fix² (the variance of (5) for any α, which is the Kalman
//!   posterior (1 − K)·σ_dr² when α is the Kalman weight).
//!
//! So a fix after a long leg lands with α ≈ 0 and the estimate takes the fix (its error is
//! then the fix's noise), while fixes in quick succession on a settled estimate are fused
//! with the paper's fixed gain at most.

pub use seahelm_common::geodesy;

use abi_stable::std_types::ROption;
use geodesy::{GeoPoint, TangentPlane};
pub use seahelm_common::events::FixKind;
use seahelm_common::events::{Event, TimedEvent};
use seahelm_common::readings::{AhrsReading, DvlReading, InsReading, SensorReadings};
use seahelm_gnc::angle::wrap_pi;
pub use seahelm_plugin_api::{NavSource, NavState};
use seahelm_vehicle::Vehicle;

/// The most events one update can produce (a switch and two fixes).
pub const MAX_EVENTS: usize = 4;

/// The navigation filter of one vehicle.
pub struct Navigator {
    vehicle: Vehicle,
    plane: TangentPlane,
    alpha: f64,
    timeout: f64,
    has_ins: bool,
    /// 1σ horizontal uncertainty per axis of the dead-reckoned position, m.
    sigma_dr_m: f64,
    state: NavState,
    last_t: Option<f64>,
    /// The lagged model surge speed of DR(model), m/s; `None` outside that mode.
    model_surge_mps: Option<f64>,
    ahrs: Option<(f64, AhrsReading)>,
    depth: Option<(f64, f64)>,
    dvl: Option<(f64, DvlReading)>,
    ins: Option<(f64, InsReading)>,
    events: [TimedEvent; MAX_EVENTS],
    n_events: usize,
}

fn finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

impl Navigator {
    /// A navigator for `vehicle` with {n} tangent at `origin`, starting at the origin, at the
    /// surface, with an `Invalid` solution until the first attitude arrives.
    pub fn new(vehicle: &Vehicle, origin: GeoPoint) -> Navigator {
        let plane = TangentPlane::new(origin);
        let mut state = NavState::AT_ORIGIN;
        state.lat_deg = origin.lat_deg;
        state.lon_deg = origin.lon_deg;
        state.source = NavSource::Invalid;
        Navigator {
            vehicle: vehicle.clone(),
            plane,
            alpha: vehicle.spec.navigation.complementary_gain,
            timeout: vehicle.spec.navigation.sensor_timeout_s,
            has_ins: vehicle.spec.sensors.ins.is_some(),
            sigma_dr_m: 0.0,
            state,
            last_t: None,
            model_surge_mps: None,
            ahrs: None,
            depth: None,
            dvl: None,
            ins: None,
            events: [Event::NavSourceChanged {
                from: NavSource::Invalid,
                to: NavSource::Invalid,
            }
            .at(0.0); MAX_EVENTS],
            n_events: 0,
        }
    }

    /// Overrides the position estimate, [north, east, depth] m in {n} (e.g. the launch point).
    pub fn set_position(&mut self, ned: [f64; 3]) {
        self.state.position_ned_m = ned;
        self.fill_geodetic();
    }

    /// The tangent plane used for geodetic ⇄ NED.
    pub fn plane(&self) -> &TangentPlane {
        &self.plane
    }

    /// The latest estimate.
    pub fn state(&self) -> &NavState {
        &self.state
    }

    /// The 1σ horizontal uncertainty per axis of the dead-reckoned position, m (0 in the INS
    /// mode, where the INS's own figure is not reported).
    pub fn horizontal_sigma_m(&self) -> f64 {
        self.sigma_dr_m
    }

    /// The 1σ per horizontal axis of a fix of `kind`, m, from the vehicle file; `None` when
    /// the vehicle has no such sensor declared (the fix is then fused with the fixed gain).
    fn fix_sigma_m(&self, kind: FixKind) -> Option<f64> {
        let sensors = &self.vehicle.spec.sensors;
        match kind {
            FixKind::Gps => sensors.gps.as_ref().map(|g| g.noise_std_m),
            FixKind::Usbl => sensors.usbl.as_ref().map(|u| {
                let p = self.state.position_ned_m;
                let range = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                u.noise_std_m.hypot(u.range_noise_fraction * range)
            }),
        }
    }

    /// Events of the latest update, oldest first.
    pub fn events(&self) -> &[TimedEvent] {
        &self.events[..self.n_events]
    }

    fn push(&mut self, t: f64, e: Event) {
        if self.n_events < MAX_EVENTS {
            self.events[self.n_events] = e.at(t);
            self.n_events += 1;
        }
    }

    fn fresh<T>(&self, s: &Option<(f64, T)>, t: f64) -> bool {
        s.as_ref().is_some_and(|(at, _)| t - at <= self.timeout)
    }

    fn fill_geodetic(&mut self) {
        let (lat, lon, _) = self.plane.to_geodetic(self.state.position_ned_m);
        self.state.lat_deg = lat;
        self.state.lon_deg = lon;
    }

    /// One navigation step at time t (s, non-decreasing) with the readings that arrived since
    /// the last call. Returns the new estimate; [`Navigator::events`] lists what happened.
    pub fn update(&mut self, r: &SensorReadings, t: f64) -> NavState {
        self.n_events = 0;
        let dt = self.last_t.map_or(0.0, |l| (t - l).max(0.0));
        self.last_t = Some(t);

        // accept finite readings only (a NaN sensor is a missing sensor)
        if let Some(a) = r
            .ahrs
            .filter(|a| finite(&a.euler_rad) && finite(&a.rates_radps))
        {
            self.ahrs = Some((t, a));
        }
        if let Some(d) = r.depth.filter(|d| d.depth_m.is_finite()) {
            self.depth = Some((t, d.depth_m));
        }
        if let Some(d) = r.dvl {
            if !d.bottom_lock {
                self.dvl = None;
            } else if finite(&d.velocity_body_mps) && d.altitude_m.is_finite() {
                self.dvl = Some((t, d));
            }
        }
        if let Some(i) = r.ins.filter(|i| {
            i.valid
                && finite(&[i.lat_deg, i.lon_deg, i.depth_m])
                && finite(&i.euler_rad)
                && finite(&i.velocity_body_mps)
                && finite(&i.rates_radps)
        }) {
            self.ins = Some((t, i));
        }

        let source = if self.has_ins && self.fresh(&self.ins, t) {
            NavSource::Ins
        } else if self.fresh(&self.ahrs, t) {
            if self.fresh(&self.dvl, t) {
                NavSource::DeadReckoningDvl
            } else {
                NavSource::DeadReckoningModel
            }
        } else {
            NavSource::Invalid
        };
        if source != self.state.source {
            self.push(
                t,
                Event::NavSourceChanged {
                    from: self.state.source,
                    to: source,
                },
            );
        }

        let s = &mut self.state;
        match source {
            NavSource::Ins => {
                // the match above guarantees a fresh INS sample
                if let Some((_, i)) = self.ins {
                    s.position_ned_m = self.plane.to_ned(i.lat_deg, i.lon_deg, i.depth_m);
                    s.euler_rad = i.euler_rad;
                    s.euler_rad[2] = wrap_pi(s.euler_rad[2]);
                    s.velocity_body_mps = i.velocity_body_mps;
                    s.angular_velocity_body_radps = i.rates_radps;
                }
            }
            NavSource::DeadReckoningDvl | NavSource::DeadReckoningModel => {
                // (4): propagate with the attitude and velocity estimated at the previous tick
                if s.source != NavSource::Invalid {
                    let [phi, theta, psi] = s.euler_rad;
                    let rot = seahelm_gnc::attitude::rotation(phi, theta, psi);
                    let d = rot * nalgebra::Vector3::from(s.velocity_body_mps) * dt;
                    s.position_ned_m[0] += d[0];
                    s.position_ned_m[1] += d[1];
                    s.position_ned_m[2] += d[2];
                }
                if let Some((_, a)) = self.ahrs {
                    s.euler_rad = a.euler_rad;
                    s.euler_rad[2] = wrap_pi(s.euler_rad[2]);
                    s.angular_velocity_body_radps = a.rates_radps;
                }
                s.velocity_body_mps = match (source, self.dvl) {
                    (NavSource::DeadReckoningDvl, Some((_, d))) => d.velocity_body_mps,
                    _ => {
                        let n = self.vehicle.effectors.len().min(r.actuator_positions.len());
                        let target = self.vehicle.steady_surge_speed(&r.actuator_positions[..n]);
                        let u = match self.model_surge_mps.filter(|u| u.is_finite()) {
                            Some(u0) => {
                                let tau = self.vehicle.surge_time_constant_s(u0);
                                let k = if tau > 0.0 {
                                    1.0 - (-dt / tau).exp()
                                } else {
                                    1.0
                                };
                                u0 + (target - u0) * k
                            }
                            None => target,
                        };
                        self.model_surge_mps = Some(u);
                        [u, 0.0, 0.0]
                    }
                };
            }
            NavSource::Invalid => {}
        }
        if source != NavSource::Ins {
            if let Some((at, d)) = self.depth {
                if t - at <= self.timeout {
                    s.position_ned_m[2] = d;
                }
            }
        }
        s.source = source;
        let nav = &self.vehicle.spec.navigation;
        self.sigma_dr_m = match source {
            NavSource::Ins => 0.0,
            NavSource::DeadReckoningDvl => self.sigma_dr_m + nav.drift_rate_dvl_m_s * dt,
            NavSource::DeadReckoningModel | NavSource::Invalid => {
                self.sigma_dr_m + nav.drift_rate_model_m_s * dt
            }
        };
        if source != NavSource::DeadReckoningModel {
            self.model_surge_mps = None;
        }

        // (5): fuse fixes in the dead-reckoning modes
        if matches!(
            source,
            NavSource::DeadReckoningDvl | NavSource::DeadReckoningModel
        ) {
            for (kind, fix) in [(FixKind::Gps, r.gps), (FixKind::Usbl, r.usbl)] {
                let Some(f) = fix.filter(|f| f.lat_deg.is_finite() && f.lon_deg.is_finite()) else {
                    continue;
                };
                let p = self.plane.to_ned(f.lat_deg, f.lon_deg, 0.0);
                let var_dr = self.sigma_dr_m * self.sigma_dr_m;
                let alpha = match self.fix_sigma_m(kind) {
                    Some(sf) if sf > 0.0 => {
                        let var_fix = sf * sf;
                        let a = self.alpha.min(var_fix / (var_dr + var_fix));
                        self.sigma_dr_m = (a * a * var_dr + (1.0 - a) * (1.0 - a) * var_fix).sqrt();
                        a
                    }
                    // a noiseless fix is the truth; an undeclared sensor gets the fixed gain
                    Some(_) => {
                        self.sigma_dr_m = 0.0;
                        0.0
                    }
                    None => self.alpha,
                };
                let s = &mut self.state;
                let innovation = [p[0] - s.position_ned_m[0], p[1] - s.position_ned_m[1]];
                s.position_ned_m[0] = alpha * s.position_ned_m[0] + (1.0 - alpha) * p[0];
                s.position_ned_m[1] = alpha * s.position_ned_m[1] + (1.0 - alpha) * p[1];
                self.push(
                    t,
                    Event::NavFix {
                        fix: kind,
                        innovation_m: innovation,
                    },
                );
            }
        }

        self.state.altitude_m = match self.dvl {
            Some((at, d)) if t - at <= self.timeout => ROption::RSome(d.altitude_m),
            _ => ROption::RNone,
        };
        self.state.time_s = t;
        self.fill_geodetic();
        self.state
    }
}
