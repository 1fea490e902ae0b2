//! Navigation sensors, each with seeded noise, bias, latency, dropout and
//! a sample rate, plus sensor faults.
//!
//! A reading is produced when its sensor is due (every 1/rate s) and describes the truth
//! `latency_s` earlier (its `time_s` says when). A reading that drops out, randomly or by a
//! fault, is `None`. Each sensor draws from its own random stream, so adding one sensor does
//! not change another's noise.

use super::faults::SensorId;
use seahelm_common::geodesy::TangentPlane;
pub use seahelm_common::readings::*;
use seahelm_common::rng::Rng;
use seahelm_gnc::angle::wrap_pi;
use seahelm_vehicle::{SensorSuite, Vehicle};

/// The truth a sensor samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Snapshot {
    pub t: f64,
    pub eta: [f64; 6],
    pub nu: [f64; 6],
    pub seabed_depth: f64,
}

/// What a sensor fault does to a reading, when active.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SensorFaultKind {
    Frozen,
    Nan,
    Dropout,
    Jump([f64; 3]),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SensorFault {
    pub sensor: SensorId,
    pub from_s: f64,
    pub until_s: f64,
    pub kind: SensorFaultKind,
}

pub(crate) struct SensorModels {
    pub spec: SensorSuite,
    pub plane: TangentPlane,
    rng: [Rng; 6],
    next_due: [f64; 6],
    ins_error: [f64; 2],
    last_ins_t: f64,
    last: LastReadings,
    gps_acquisition: f64,
}

#[derive(Default, Clone, Copy)]
struct LastReadings {
    depth: Option<DepthReading>,
    ahrs: Option<AhrsReading>,
    dvl: Option<DvlReading>,
    ins: Option<InsReading>,
    gps: Option<PositionFix>,
    usbl: Option<PositionFix>,
}

impl SensorModels {
    pub fn new(v: &Vehicle, plane: TangentPlane, seed: u64) -> SensorModels {
        let rng = SensorId::ALL.map(|s| Rng::new(seed, 0x5E50 + s.index() as u64));
        SensorModels {
            spec: (*v.spec.sensors).clone(),
            plane,
            rng,
            next_due: [0.0; 6],
            ins_error: [0.0; 2],
            last_ins_t: 0.0,
            last: LastReadings::default(),
            gps_acquisition: v
                .spec
                .sensors
                .gps
                .as_ref()
                .map_or(f64::INFINITY, |g| g.acquisition_time_s),
        }
    }

    /// The longest latency of any fitted sensor, s.
    pub fn max_latency(&self) -> f64 {
        let s = &self.spec;
        [
            Some(s.depth.latency_s),
            Some(s.ahrs.latency_s),
            s.dvl.as_ref().map(|d| d.latency_s),
            s.ins.as_ref().map(|d| d.latency_s),
            s.gps.as_ref().map(|d| d.latency_s),
            s.usbl.as_ref().map(|d| d.latency_s),
        ]
        .into_iter()
        .flatten()
        .fold(0.0, f64::max)
    }

    /// Produces the readings due at time t. `history` returns the truth at a given time;
    /// `surface_time` is how long the vehicle has been continuously at GPS depth.
    pub fn sample(
        &mut self,
        t: f64,
        history: &dyn Fn(f64) -> Snapshot,
        surface_time: f64,
        faults: &[SensorFault],
        out: &mut SensorReadings,
    ) {
        let SensorModels {
            spec: suite,
            plane,
            rng,
            next_due,
            ins_error,
            last_ins_t,
            last,
            gps_acquisition,
        } = self;
        out.time_s = t;
        let active = |id: SensorId| {
            let mut frozen = false;
            let mut nan = false;
            let mut drop = false;
            let mut jump = [0.0; 3];
            for f in faults
                .iter()
                .filter(|f| f.sensor == id && t >= f.from_s && t < f.until_s)
            {
                match f.kind {
                    SensorFaultKind::Frozen => frozen = true,
                    SensorFaultKind::Nan => nan = true,
                    SensorFaultKind::Dropout => drop = true,
                    SensorFaultKind::Jump(o) => {
                        for k in 0..3 {
                            jump[k] += o[k];
                        }
                    }
                }
            }
            (frozen, nan, drop, jump)
        };

        // depth
        out.depth = None;
        let spec = &suite.depth;
        if due(next_due, SensorId::Depth, t, 1.0 / spec.rate_hz) {
            let (frozen, nan, drop, jump) = active(SensorId::Depth);
            let s = history(t - spec.latency_s);
            let r = &mut rng[SensorId::Depth.index()];
            let noise = r.gauss(spec.noise_std_m);
            let lost = r.chance(spec.dropout_probability);
            let mut d = DepthReading {
                time_s: s.t,
                depth_m: s.eta[2] + spec.bias_m + noise + jump[0],
            };
            if frozen {
                if let Some(l) = last.depth {
                    d.depth_m = l.depth_m;
                }
            }
            if nan {
                d.depth_m = f64::NAN;
            }
            if !(drop || lost) {
                last.depth = Some(d);
                out.depth = Some(d);
            }
        }

        // AHRS
        out.ahrs = None;
        let spec = &suite.ahrs;
        if due(next_due, SensorId::Ahrs, t, 1.0 / spec.rate_hz) {
            let (frozen, nan, drop, jump) = active(SensorId::Ahrs);
            let s = history(t - spec.latency_s);
            let r = &mut rng[SensorId::Ahrs.index()];
            let att = spec.attitude_noise_std_deg.to_radians();
            let rate = spec.rate_noise_std_deg_s.to_radians();
            let mut a = AhrsReading {
                time_s: s.t,
                euler_rad: [
                    s.eta[3] + r.gauss(att) + jump[0].to_radians(),
                    s.eta[4] + r.gauss(att) + jump[1].to_radians(),
                    wrap_pi(
                        s.eta[5]
                            + spec.heading_bias_deg.to_radians()
                            + r.gauss(spec.heading_noise_std_deg.to_radians())
                            + jump[2].to_radians(),
                    ),
                ],
                rates_radps: [
                    s.nu[3] + r.gauss(rate),
                    s.nu[4] + r.gauss(rate),
                    s.nu[5] + r.gauss(rate),
                ],
            };
            let lost = r.chance(spec.dropout_probability);
            if frozen {
                if let Some(l) = last.ahrs {
                    a = AhrsReading { time_s: s.t, ..l };
                }
            }
            if nan {
                a.euler_rad = [f64::NAN; 3];
                a.rates_radps = [f64::NAN; 3];
            }
            if !(drop || lost) {
                last.ahrs = Some(a);
                out.ahrs = Some(a);
            }
        }

        // DVL
        out.dvl = None;
        if let Some(spec) = &suite.dvl {
            if due(next_due, SensorId::Dvl, t, 1.0 / spec.rate_hz) {
                let (frozen, nan, drop, jump) = active(SensorId::Dvl);
                let s = history(t - spec.latency_s);
                let r = &mut rng[SensorId::Dvl.index()];
                let altitude = s.seabed_depth - s.eta[2];
                let lock = altitude >= spec.min_range_m && altitude <= spec.max_range_m;
                let sv = spec.velocity_noise_std_m_s;
                let noise = [r.gauss(sv), r.gauss(sv), r.gauss(sv)];
                let alt_noise = r.gauss(spec.altitude_noise_std_m);
                let lost = r.chance(spec.dropout_probability);
                let mut d = if lock {
                    DvlReading {
                        time_s: s.t,
                        bottom_lock: true,
                        velocity_body_mps: [0, 1, 2]
                            .map(|k| s.nu[k] + spec.velocity_bias_m_s[k] + noise[k] + jump[k]),
                        altitude_m: altitude + alt_noise,
                    }
                } else {
                    DvlReading {
                        time_s: s.t,
                        bottom_lock: false,
                        velocity_body_mps: [f64::NAN; 3],
                        altitude_m: f64::NAN,
                    }
                };
                if frozen {
                    if let Some(l) = last.dvl {
                        d = DvlReading { time_s: s.t, ..l };
                    }
                }
                if nan {
                    d.velocity_body_mps = [f64::NAN; 3];
                    d.altitude_m = f64::NAN;
                }
                if !(drop || lost) {
                    last.dvl = Some(d);
                    out.dvl = Some(d);
                }
            }
        }

        // INS
        out.ins = None;
        if let Some(spec) = &suite.ins {
            if due(next_due, SensorId::Ins, t, 1.0 / spec.rate_hz) {
                let (frozen, nan, drop, jump) = active(SensorId::Ins);
                let s = history(t - spec.latency_s);
                let r = &mut rng[SensorId::Ins.index()];
                let dt = (s.t - *last_ins_t).max(0.0);
                *last_ins_t = s.t;
                if surface_time >= *gps_acquisition {
                    // GPS-aided at the surface: the INS's drift is reset
                    *ins_error = [0.0; 2];
                } else {
                    let step = spec.position_random_walk_m_sqrt_s * dt.sqrt();
                    ins_error[0] += r.gauss(step);
                    ins_error[1] += r.gauss(step);
                }
                let pn = spec.position_noise_std_m;
                let n = s.eta[0] + spec.position_bias_m[0] + ins_error[0] + r.gauss(pn) + jump[0];
                let e = s.eta[1] + spec.position_bias_m[1] + ins_error[1] + r.gauss(pn) + jump[1];
                let (lat, lon, _) = plane.to_geodetic([n, e, 0.0]);
                let att = spec.attitude_noise_std_deg.to_radians();
                let sv = spec.velocity_noise_std_m_s;
                let sr = spec.rate_noise_std_deg_s.to_radians();
                let mut ins = InsReading {
                    time_s: s.t,
                    valid: true,
                    lat_deg: lat,
                    lon_deg: lon,
                    depth_m: s.eta[2] + r.gauss(pn) + jump[2],
                    euler_rad: [
                        s.eta[3] + r.gauss(att),
                        s.eta[4] + r.gauss(att),
                        wrap_pi(s.eta[5] + r.gauss(spec.heading_noise_std_deg.to_radians())),
                    ],
                    velocity_body_mps: [0, 1, 2].map(|k| s.nu[k] + r.gauss(sv)),
                    rates_radps: [3, 4, 5].map(|k| s.nu[k] + r.gauss(sr)),
                };
                let lost = r.chance(spec.dropout_probability);
                if frozen {
                    if let Some(l) = last.ins {
                        ins = InsReading { time_s: s.t, ..l };
                    }
                }
                if nan {
                    ins.lat_deg = f64::NAN;
                    ins.lon_deg = f64::NAN;
                    ins.depth_m = f64::NAN;
                    ins.euler_rad = [f64::NAN; 3];
                    ins.velocity_body_mps = [f64::NAN; 3];
                    ins.rates_radps = [f64::NAN; 3];
                }
                if !(drop || lost) {
                    last.ins = Some(ins);
                    out.ins = Some(ins);
                }
            }
        }

        // GPS: only once the vehicle has been at the surface for the acquisition time
        out.gps = None;
        if let Some(spec) = &suite.gps {
            let acquired = surface_time >= spec.acquisition_time_s;
            if !acquired {
                // the first fix comes as soon as it is acquired
                next_due[SensorId::Gps.index()] = t;
            } else if due(next_due, SensorId::Gps, t, 1.0 / spec.rate_hz) {
                let (frozen, nan, drop, jump) = active(SensorId::Gps);
                let s = history(t - spec.latency_s);
                let r = &mut rng[SensorId::Gps.index()];
                let n = s.eta[0] + spec.bias_m[0] + r.gauss(spec.noise_std_m) + jump[0];
                let e = s.eta[1] + spec.bias_m[1] + r.gauss(spec.noise_std_m) + jump[1];
                let lost = r.chance(spec.dropout_probability);
                let (lat, lon, _) = plane.to_geodetic([n, e, 0.0]);
                let mut fix = PositionFix {
                    time_s: s.t,
                    lat_deg: lat,
                    lon_deg: lon,
                    depth_m: 0.0,
                };
                if frozen {
                    if let Some(l) = last.gps {
                        fix = PositionFix { time_s: s.t, ..l };
                    }
                }
                if nan {
                    fix.lat_deg = f64::NAN;
                    fix.lon_deg = f64::NAN;
                }
                if !(drop || lost) {
                    last.gps = Some(fix);
                    out.gps = Some(fix);
                }
            }
        }

        // USBL: periodic fixes from a vessel at the origin, noise growing with slant range
        out.usbl = None;
        if let Some(spec) = &suite.usbl {
            if due(next_due, SensorId::Usbl, t, spec.period_s) {
                let (frozen, nan, drop, jump) = active(SensorId::Usbl);
                let s = history(t - spec.latency_s);
                let r = &mut rng[SensorId::Usbl.index()];
                let range = (s.eta[0].powi(2) + s.eta[1].powi(2) + s.eta[2].powi(2)).sqrt();
                let sigma = spec.noise_std_m + spec.range_noise_fraction * range;
                let n = s.eta[0] + spec.bias_m[0] + r.gauss(sigma) + jump[0];
                let e = s.eta[1] + spec.bias_m[1] + r.gauss(sigma) + jump[1];
                let d = s.eta[2] + spec.bias_m[2] + r.gauss(sigma) + jump[2];
                let lost = r.chance(spec.dropout_probability);
                let (lat, lon, _) = plane.to_geodetic([n, e, 0.0]);
                let mut fix = PositionFix {
                    time_s: s.t,
                    lat_deg: lat,
                    lon_deg: lon,
                    depth_m: d,
                };
                if frozen {
                    if let Some(l) = last.usbl {
                        fix = PositionFix { time_s: s.t, ..l };
                    }
                }
                if nan {
                    fix.lat_deg = f64::NAN;
                    fix.lon_deg = f64::NAN;
                    fix.depth_m = f64::NAN;
                }
                if !(drop || lost) {
                    last.usbl = Some(fix);
                    out.usbl = Some(fix);
                }
            }
        }
    }
}

/// True when sensor `id` is due at t; advances its sample grid (restarting from now after a
/// long gap between calls).
fn due(next_due: &mut [f64; 6], id: SensorId, t: f64, period: f64) -> bool {
    let i = id.index();
    if t + 1e-9 < next_due[i] {
        return false;
    }
    next_due[i] += period;
    if next_due[i] <= t {
        next_due[i] = t + period;
    }
    true
}
