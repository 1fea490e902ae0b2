//! Deliberative avoidance end to end (paper Sec. 4.2), through the real
//! `.so` plugins: `missions/avoidance/no-go-detour.yaml` flies a track that crosses a no-go
//! zone. The reactive strategy fails within its look-ahead, the visibility-graph planner
//! recommends a detour, the helm accepts and flies it, then resumes and completes. The
//! true vehicle position is checked against the zone's polygon (not the inflated one) on
//! every control tick, with a point-in-polygon and distance written here independently of
//! `seahelm_gnc::zones`.

mod common;

use seahelm::events::Event;
use seahelm::helm::{Outcome, Phase};
use seahelm::host::{Registry, SearchPath};
use seahelm::mission::Mission;
use seahelm::run::Step;
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::AvoidanceStatus;
use std::path::Path;

const MISSION: &str = "missions/avoidance/no-go-detour.yaml";

/// Crossing-number inside test and distance to the boundary, m (0 inside).
fn distance_to_zone(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut inside = false;
    let mut d = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        d = d.min((p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy));
    }
    if inside {
        0.0
    } else {
        d
    }
}

fn load(path: &Path) -> (Mission, Vehicle, Registry) {
    let mission = Mission::load(path).unwrap_or_else(|e| panic!("{}", e.render()));
    let vehicle = Vehicle::load(mission.vehicle_path(&[]).unwrap()).unwrap();
    // As `seahelm run` finds its plugins: the folder of the executable.
    let exe = common::seahelm_bin();
    let registry = Registry::load(&SearchPath::from_parts(&[], None, Some(&exe))).unwrap();
    (mission, vehicle, registry)
}

struct Run {
    outcome: Option<Outcome>,
    /// Smallest true distance to any zone over every tick, m, and where.
    min_distance_m: f64,
    closest: [f64; 2],
    /// Ticks on which the true position was inside a zone.
    inside_ticks: usize,
    /// Ticks flying the detour on which a reactive strategy failed again.
    refail_on_detour: usize,
    /// Ticks in the detour phase.
    detour_ticks: usize,
    /// The accepted path, and where the vehicle was when it was proposed.
    recommended: Option<(Vec<[f64; 2]>, [f64; 2])>,
    accepted_events: usize,
}

/// Flies the mission in process, every tick checked; stops early once `stop_inside` and the
/// vehicle has been inside a zone.
fn fly(mission: &Mission, vehicle: &Vehicle, registry: &Registry, stop_inside: bool) -> Run {
    let zones: Vec<Vec<[f64; 2]>> = mission
        .plan
        .no_go_zones
        .iter()
        .map(|z| z.polygon.clone())
        .collect();
    assert!(!zones.is_empty(), "the scenario declares a zone");
    let mut f = seahelm::run::simulated(mission, vehicle, registry, 1).unwrap();
    let mut r = Run {
        outcome: None,
        min_distance_m: f64::INFINITY,
        closest: [0.0; 2],
        inside_ticks: 0,
        refail_on_detour: 0,
        detour_ticks: 0,
        recommended: None,
        accepted_events: 0,
    };
    let mut last_recommendation = None;
    let mut events = Vec::new();
    loop {
        let step = f.step(&mut |e| events.push(e), &mut |_| {});
        match step {
            Step::Finished(o) => {
                r.outcome = Some(o);
                break;
            }
            Step::Flying(t) => {
                let p = [t.truth.position_ned_m[0], t.truth.position_ned_m[1]];
                for z in &zones {
                    let d = distance_to_zone(p, z);
                    if d < r.min_distance_m {
                        r.min_distance_m = d;
                        r.closest = p;
                    }
                    if d == 0.0 {
                        r.inside_ticks += 1;
                    }
                }
                if t.helm.phase == Phase::Detour {
                    r.detour_ticks += 1;
                    if t.chain.avoidance == AvoidanceStatus::Failure {
                        r.refail_on_detour += 1;
                    }
                    if r.recommended.is_none() {
                        // The helm accepted last tick's recommendation on this tick.
                        r.recommended = last_recommendation;
                    }
                }
                last_recommendation = t
                    .chain
                    .recommendation
                    .map(|path| (path.points().to_vec(), t.nav.ne_m()));
                if stop_inside && r.inside_ticks > 0 {
                    break;
                }
            }
        }
    }
    common::assert_no_timeout_events(&f, &events, &mission.file.display().to_string());
    r.accepted_events = events
        .iter()
        .filter(|e| matches!(e.event, Event::RecommendationAccepted { .. }))
        .count();
    r
}

fn polyline_length(from: [f64; 2], pts: &[[f64; 2]]) -> f64 {
    let mut at = from;
    let mut l = 0.0;
    for &p in pts {
        l += (p[0] - at[0]).hypot(p[1] - at[1]);
        at = p;
    }
    l
}

#[test]
fn the_vehicle_detours_round_the_no_go_zone_never_enters_it_and_completes() {
    let (mission, vehicle, registry) = load(&common::root().join(MISSION));
    let r = fly(&mission, &vehicle, &registry, false);
    assert_eq!(r.outcome, Some(Outcome::Completed));
    assert_eq!(
        r.inside_ticks, 0,
        "the true position entered the zone (closest {:?})",
        r.closest
    );
    // The planner keeps 60 m, the reactive check 30 m: the vehicle itself stays clear of
    // the reactive margin, and the reactive strategy never fails again on the detour legs.
    assert!(
        r.min_distance_m > 30.0,
        "min distance {:.1} m",
        r.min_distance_m
    );
    assert!(r.detour_ticks > 1000, "{} detour ticks", r.detour_ticks);
    assert_eq!(
        r.refail_on_detour, 0,
        "the reactive strategy re-failed on the detour"
    );
    assert_eq!(r.accepted_events, 1);
    let (path, from) = r.recommended.expect("a recommendation was accepted");
    assert_eq!(*path.last().unwrap(), [2000.0, 0.0], "the path ends at D");
    let detour = polyline_length(from, &path);
    let straight = (2000.0 - from[0]).hypot(-from[1]);
    // Round the zone's east side (its nearest, 100 m east of the track) at 60 m. The 60 m
    // Minkowski sum spans east −210…160 m along north 900 m, so a path round the east side
    // crosses north 900 m at east ≥ 160 m: it is at least from → (900, 160) → D (which
    // passes north 1050 m at east 138 m, clear of the vertex (1050, 60) by more than 60 m).
    // The planner's ring nodes sit at most a few per cent further out.
    let lower = polyline_length(from, &[[900.0, 160.0], [2000.0, 0.0]]);
    eprintln!(
        "no-go detour: proposed at {from:?}, {} points, {detour:.1} m against {straight:.1} m straight \
         (+{:.1} m); true distance to the zone ≥ {:.1} m at {:?}; {} detour ticks, {} re-failures",
        path.len(),
        detour - straight,
        r.min_distance_m,
        r.closest,
        r.detour_ticks,
        r.refail_on_detour
    );
    assert!(
        detour > straight && detour >= lower - 1.0,
        "{detour} vs lower {lower}"
    );
    assert!(detour < lower * 1.02, "{detour} vs lower {lower}");
}

#[test]
fn summary_json_records_the_recommendation_event() {
    let out = tempfile::tempdir().unwrap();
    let path = common::root().join(MISSION);
    let o = common::seahelm(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["outcome"], "completed");
    common::assert_no_timeouts(&s, MISSION);
    let events = s["events"].as_array().unwrap();
    let accepted: Vec<_> = events
        .iter()
        .filter(|e| e["kind"] == "recommendation_accepted")
        .collect();
    assert_eq!(accepted.len(), 1, "{events:?}");
    assert!(events.iter().any(|e| e["kind"] == "detour_completed"));
    let plugins = s["plugins"].to_string();
    assert!(
        plugins.contains("seahelm.avoidance.visibility_graph"),
        "{plugins}"
    );
}

#[test]
fn without_the_strategies_the_same_track_crosses_the_zone() {
    // The comparison switch: `avoidance.strategies: []`, zones still declared.
    let root = common::root();
    let text = std::fs::read_to_string(root.join(MISSION)).unwrap();
    let start = text
        .find("  strategies:\n")
        .expect("the mission lists strategies");
    let end = text[start..].find("health:").unwrap() + start;
    let off = common::with_shipped_vehicle(&format!(
        "{}  strategies: []\n{}",
        &text[..start],
        &text[end..]
    ));
    let dir = tempfile::tempdir().unwrap();
    let off_path = dir.path().join("no-go-detour-off.yaml");
    std::fs::write(&off_path, off).unwrap();
    let (mission, vehicle, registry) = load(&off_path);
    assert!(mission.plan.avoidance_strategies.is_empty());
    assert_eq!(mission.plan.no_go_zones.len(), 1);
    let r = fly(&mission, &vehicle, &registry, true);
    assert!(r.inside_ticks > 0, "the control run never entered the zone");
    assert_eq!(r.accepted_events, 0);
    // It entered through the south edge (north 900 m), near the track (east 0).
    assert!(
        (r.closest[0] - 900.0).abs() < 5.0 && r.closest[1].abs() < 10.0,
        "{:?}",
        r.closest
    );
}
