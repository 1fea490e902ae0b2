//! Numbers as an engineer reads them: a few significant digits, no `-0`, no float noise
//! (`1696.3000000000002` is `1696.3`), elapsed time as h:mm:ss, and axis ticks at round values.

pub use seahelm_common::human::{fixed, sig};

/// Seconds as elapsed time: `2:26:22` (h:mm:ss), or `4:03` (m:ss) under an hour; rounded to
/// the second.
pub fn hms(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "—".into();
    }
    let neg = seconds < -0.5;
    let s = seconds.abs().round() as u64;
    let (h, m, sec) = (s / 3600, (s / 60) % 60, s % 60);
    let body = if h > 0 {
        format!("{h}:{m:02}:{sec:02}")
    } else {
        format!("{m}:{sec:02}")
    };
    if neg {
        format!("−{body}")
    } else {
        body
    }
}

/// Seconds as `h:mm`, for the ticks of a long time axis.
pub fn hm(seconds: f64) -> String {
    let m = (seconds / 60.0).round() as i64;
    format!("{}:{:02}", m / 60, m % 60)
}

/// A value with its unit, from the unit suffix of its name (`_m`, `_deg`, `_s`, `_mps`, …):
/// `cross_track_rms_m` 8.6358… is `8.636 m`; durations also get h:mm:ss. Unknown suffixes get
/// the number alone.
pub fn quantity(name: &str, x: f64) -> String {
    const UNITS: [(&str, &str); 9] = [
        ("_mps", "m/s"),
        ("_degps", "°/s"),
        ("_deg", "°"),
        ("_rad", "rad"),
        ("_nm", "N·m"),
        ("_n", "N"),
        ("_m", "m"),
        ("_s", "s"),
        ("_hz", "Hz"),
    ];
    if !x.is_finite() {
        return sig(x, 4);
    }
    for (suffix, unit) in UNITS {
        if name.ends_with(suffix) {
            return if unit == "s" && x.abs() >= 60.0 {
                format!("{} s ({})", sig(x, 5), hms(x))
            } else {
                format!("{} {unit}", sig(x, 4))
            };
        }
    }
    sig(x, 4)
}

/// Round tick values covering [lo, hi] (in either order), about `n` of them, on a step of
/// 1, 2 or 5 × 10ᵏ; with the number of decimals that step needs.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, usize) {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let raw = (hi - lo) / n.max(1) as f64;
    if !raw.is_finite() || raw <= 0.0 {
        return (vec![lo], 0);
    }
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let decimals = (-(step.log10().floor()) as i32).max(0) as usize;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let out = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            // 0.30000000000000004 → 0.3 before it is ever printed or compared.
            let r = 10f64.powi(decimals as i32);
            (v * r).round() / r
        })
        .collect();
    (out, decimals)
}

/// How a time axis is labelled: seconds on short runs; elapsed h:mm when a run lasts an hour
/// or more, with ticks on round minutes or hours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeAxis {
    Seconds { decimals: usize },
    HoursMinutes,
}

impl TimeAxis {
    /// Tick `t`'s label; on an h:mm axis of a flight that kept a clock, with its UTC time of
    /// day in parentheses: `1:30 (04:30)`.
    pub fn label(&self, t: f64, clock: Option<&Clock>) -> String {
        match (self, clock) {
            (TimeAxis::Seconds { decimals }, _) => fixed(t, *decimals),
            (TimeAxis::HoursMinutes, None) => hm(t),
            (TimeAxis::HoursMinutes, Some(c)) => format!("{} ({})", hm(t), c.hh_mm(t)),
        }
    }

    pub fn description(&self, clock: Option<&Clock>) -> &'static str {
        match (self, clock) {
            (TimeAxis::Seconds { .. }, _) => "elapsed time (s)",
            (TimeAxis::HoursMinutes, None) => "elapsed time (h:mm)",
            (TimeAxis::HoursMinutes, Some(_)) => "elapsed time (h:mm), and (UTC time of day)",
        }
    }
}

/// The wall clock of a flight that kept to one: mission time t was at `start_unix_s` +
/// t / `rate` (the summary's `started_utc` and `clock_rate`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    pub start_unix_s: f64,
    pub rate: f64,
}

impl Clock {
    /// The flight's clock from its `summary.json`; `None` for a simulation flown as fast as
    /// it goes (`clock_rate` null), whose mission time is no clock time.
    pub fn of(summary: &serde_json::Value) -> Option<Clock> {
        let rate = summary["clock_rate"]
            .as_f64()
            .filter(|r| r.is_finite() && *r > 0.0)?;
        let start = summary["started_utc"]
            .as_str()
            .and_then(seahelm_common::utc::parse_rfc3339)?;
        Some(Clock {
            start_unix_s: start,
            rate,
        })
    }

    /// Mission time `t` as UTC time of day, `HH:MM`.
    pub fn hh_mm(&self, t: f64) -> String {
        let utc = seahelm_common::utc::rfc3339(self.start_unix_s + t / self.rate);
        utc[11..16].to_string()
    }
}

/// Ticks for a time axis over [t0, t1] s and how to label them.
pub fn time_ticks(t0: f64, t1: f64) -> (Vec<f64>, TimeAxis) {
    let span = t1 - t0;
    if span < 3600.0 {
        let (t, decimals) = ticks(t0, t1, 10);
        return (t, TimeAxis::Seconds { decimals });
    }
    // Steps a clock reads easily: 10, 15, 20, 30 min, 1, 2, 3, 4, 6, 12 h.
    let step = [
        600.0, 900.0, 1200.0, 1800.0, 3600.0, 7200.0, 10800.0, 14400.0, 21600.0,
    ]
    .into_iter()
    .find(|s| span / s <= 10.0)
    .unwrap_or(43200.0);
    let first = (t0 / step).ceil() as i64;
    let last = (t1 / step).floor() as i64;
    (
        (first..=last).map(|k| k as f64 * step).collect(),
        TimeAxis::HoursMinutes,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_noise_and_negative_zero_never_reach_the_page() {
        assert_eq!(sig(1696.3000000000002, 6), "1696.3");
        assert_eq!(sig(8.635871930450858, 4), "8.636");
        assert_eq!(sig(9632.693080535646, 4), "9633");
        assert_eq!(sig(-0.0, 4), "0");
        assert_eq!(sig(-0.00001, 2), "-0.00001");
        assert_eq!(sig(14.999999999999998, 4), "15");
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-0.04, 1), "0.0");
        assert_eq!(fixed(-0.06, 1), "-0.1");
        assert_eq!(sig(f64::NAN, 4), "—");
    }

    #[test]
    fn elapsed_time_reads_as_a_clock() {
        assert_eq!(hms(8781.8), "2:26:22");
        assert_eq!(hms(242.8), "4:03");
        assert_eq!(hm(35000.0), "9:43");
        assert_eq!(quantity("sim_time_s", 8781.8), "8781.8 s (2:26:22)");
        assert_eq!(quantity("cross_track_rms_m", 8.635871930450858), "8.636 m");
        assert_eq!(
            quantity("heading_error_rms_deg", 21.616353318656262),
            "21.62 °"
        );
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (t, d) = ticks(-0.7, 3.2, 5);
        assert_eq!(t, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(d, 0);
        let (t, d) = ticks(0.1, 0.45, 5);
        assert_eq!(t, vec![0.1, 0.2, 0.3, 0.4]);
        assert_eq!(d, 1);
        // A ten-hour mission: ticks every hour, labelled h:mm.
        let (t, axis) = time_ticks(0.0, 36000.0);
        assert_eq!(axis, TimeAxis::HoursMinutes);
        assert_eq!(t.len(), 11);
        assert_eq!(axis.label(t[10], None), "10:00");
    }

    /// A real-time flight that started at 22:45 UTC: its 1:30 tick is 00:15 the next day; a
    /// paced one at 10× reaches mission hour 10 after one hour of clock.
    #[test]
    fn a_flight_that_kept_a_clock_labels_its_hours_with_the_time_of_day() {
        let summary = serde_json::json!({
            "started_utc": "2026-12-23T22:45:00.000Z",
            "clock_rate": 1.0,
        });
        let c = Clock::of(&summary).expect("a clock");
        let (_, axis) = time_ticks(0.0, 36000.0);
        assert_eq!(axis.label(5400.0, Some(&c)), "1:30 (00:15)");
        assert_eq!(
            axis.description(Some(&c)),
            "elapsed time (h:mm), and (UTC time of day)"
        );
        let paced = Clock::of(&serde_json::json!({
            "started_utc": "2026-12-23T22:45:00.000Z",
            "clock_rate": 10.0,
        }))
        .expect("a clock");
        assert_eq!(paced.hh_mm(36000.0), "23:45");
        // A simulation flown as fast as it goes keeps no clock.
        let fast =
            serde_json::json!({"started_utc": "2026-12-23T22:45:00.000Z", "clock_rate": null});
        assert_eq!(Clock::of(&fast), None);
        assert_eq!(axis.label(5400.0, None), "1:30");
    }
}
