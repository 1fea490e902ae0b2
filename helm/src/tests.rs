//! Behaviour-tree semantics per node kind (halting included), behaviour completion (1)–(3),
//! health-check debounce, hysteresis and escalation, and recommendations — each on numbers
//! worked by hand from the mission snippets below.

use super::*;
use abi_stable::std_types::ROption;
use seahelm_common::events::{CheckId, Countermeasure, DetourEnd, Event, Rejection};
use seahelm_mission::Mission;
use std::path::Path as FsPath;

const HEADER: &str = "name: t\nvehicle: v\norigin: {lat: 50, lon: -4}\n\
defaults: {speed: 1, depth_tolerance: 1, acceptance_radius: 10, pitch_min: -15 deg, \
pitch_max: 15 deg, modes: {frontal: frontal_disabled, vertical: flight_depth, \
horizontal: track_following}}\n";

fn helm(body: &str) -> Helm {
    let src = format!("{HEADER}{body}");
    match Mission::from_str(&src, FsPath::new("t.yaml")) {
        Ok(m) => Helm::new(&m),
        Err(e) => panic!("{}", e.render()),
    }
}

fn nav(n: f64, e: f64, d: f64) -> NavState {
    NavState {
        position_ned_m: [n, e, d],
        ..NavState::AT_ORIGIN
    }
}

/// Ticks at `t` with the vehicle at (n, e, d); returns the output.
fn at(h: &mut Helm, t: f64, n: f64, e: f64, d: f64) -> HelmOutput {
    *h.tick(&HelmInputs::nominal(t, nav(n, e, d)))
}

/// The behaviour log so far, as (last path component, status, start, end).
fn log(h: &mut Helm) -> Vec<(String, EndStatus, f64, f64)> {
    let recs: Vec<BehaviourRecord> = h.drain_behaviour_log().collect();
    recs.iter()
        .map(|r| {
            let p = h.node_path(r.node);
            (
                p.rsplit('/').next().unwrap_or("").to_string(),
                r.status,
                r.start_s,
                r.end_s,
            )
        })
        .collect()
}

fn events(h: &mut Helm) -> Vec<Event> {
    h.drain_events().map(|e| e.event).collect()
}

fn hold(name: &str, secs: f64) -> String {
    format!("{{hold_position: {{name: {name}, duration: {secs} s}}}}")
}

// ---------------------------------------------------------------- controls

#[test]
fn sequence_runs_children_in_order_and_remembers_the_running_one() {
    let mut h = helm(&format!(
        "tree: {{sequence: {{children: [{}, {}]}}}}\n",
        hold("a", 1.0),
        hold("b", 2.0)
    ));
    for t in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5] {
        assert_eq!(at(&mut h, t, 0.0, 0.0, 0.0).outcome, None, "t={t}");
    }
    // a: 0 → 1 s; b starts in the same tick a ends (t = 1) and runs 2 s.
    let o = at(&mut h, 3.0, 0.0, 0.0, 0.0);
    assert_eq!(o.outcome, Some(Outcome::Completed));
    assert_eq!(
        log(&mut h),
        vec![
            ("a".into(), EndStatus::Success, 0.0, 1.0),
            ("b".into(), EndStatus::Success, 1.0, 3.0)
        ]
    );
}

#[test]
fn sequence_fails_on_a_failing_child_and_the_abort_branch_follows() {
    // depth ≤ 10 m fails at 20 m: the sequence fails before `a` starts.
    let mut h = helm(&format!(
        "tree: {{sequence: {{children: [{{depth: {{max: 10}}}}, {}]}}}}\n",
        hold("a", 1.0)
    ));
    let o = at(&mut h, 0.0, 0.0, 0.0, 20.0);
    assert_eq!(o.phase, Phase::Abort);
    assert_eq!(h.active_path(), Some("abort/surface"));
    // The default abort branch surfaces: complete once d̂ ≤ d_tol = 1 m.
    assert_eq!(at(&mut h, 1.0, 0.0, 0.0, 1.5).outcome, None);
    assert_eq!(
        at(&mut h, 2.0, 0.0, 0.0, 0.5).outcome,
        Some(Outcome::Failed)
    );
    let l = log(&mut h);
    assert_eq!(l, vec![("surface".into(), EndStatus::Success, 0.0, 2.0)]);
}

#[test]
fn fallback_tries_until_one_succeeds() {
    let body = format!(
        "tree: {{fallback: {{children: [{{depth: {{min: 50}}}}, {}, {}]}}}}\n",
        hold("first", 1.0),
        hold("never", 1.0)
    );
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 5.0);
    assert_eq!(h.active_path(), Some("tree/0:fallback/first"));
    assert_eq!(
        at(&mut h, 1.0, 0.0, 0.0, 5.0).outcome,
        Some(Outcome::Completed)
    );
    assert_eq!(
        log(&mut h),
        vec![("first".into(), EndStatus::Success, 0.0, 1.0)]
    );
}

#[test]
fn reactive_sequence_halts_the_running_behaviour_when_a_guard_fails() {
    let body = format!(
        "tree: {{fallback: {{children: [{{reactive_sequence: {{children: [{{depth: {{max: 10}}}}, {}]}}}}, {}]}}}}\n",
        hold("work", 100.0),
        hold("recover", 1.0)
    );
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 5.0);
    at(&mut h, 1.0, 0.0, 0.0, 9.0);
    assert!(h.active_path().unwrap().ends_with("/work"));
    // The guard fails at 11 m: `work` is halted, the fallback moves on to `recover`.
    at(&mut h, 2.0, 0.0, 0.0, 11.0);
    assert!(h.active_path().unwrap().ends_with("/recover"));
    assert_eq!(
        log(&mut h),
        vec![("work".into(), EndStatus::Halted, 0.0, 2.0)]
    );
    assert_eq!(
        at(&mut h, 3.0, 0.0, 0.0, 11.0).outcome,
        Some(Outcome::Completed)
    );
}

#[test]
fn reactive_fallback_preempts_a_lower_priority_child() {
    let body = format!(
        "tree: {{reactive_fallback: {{children: [{{sequence: {{children: [{{depth: {{min: 10}}}}, {}]}}}}, {}]}}}}\n",
        hold("deep", 100.0),
        hold("shallow", 100.0)
    );
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 5.0);
    assert!(h.active_path().unwrap().ends_with("/shallow"));
    // At 15 m the first child's guard passes: `deep` runs and `shallow` is halted.
    at(&mut h, 1.0, 0.0, 0.0, 15.0);
    assert!(h.active_path().unwrap().ends_with("/deep"));
    assert_eq!(
        log(&mut h),
        vec![("shallow".into(), EndStatus::Halted, 0.0, 1.0)]
    );
}

#[test]
fn parallel_success_threshold_halts_the_rest() {
    let body = format!(
        "tree: {{parallel: {{success_threshold: 1, children: [{}, {}]}}}}\n",
        hold("short", 1.0),
        hold("long", 5.0)
    );
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        at(&mut h, 1.0, 0.0, 0.0, 0.0).outcome,
        Some(Outcome::Completed)
    );
    assert_eq!(
        log(&mut h),
        vec![
            ("short".into(), EndStatus::Success, 0.0, 1.0),
            ("long".into(), EndStatus::Halted, 0.0, 1.0)
        ]
    );
}

#[test]
fn parallel_default_needs_all_and_fails_on_the_first_failure() {
    let body = format!(
        "tree: {{parallel: {{children: [{}, {}]}}}}\n",
        hold("a", 1.0),
        hold("b", 3.0)
    );
    let mut h = helm(&body);
    for t in [0.0, 1.0, 2.0] {
        assert_eq!(at(&mut h, t, 0.0, 0.0, 0.0).outcome, None);
    }
    assert_eq!(
        at(&mut h, 3.0, 0.0, 0.0, 0.0).outcome,
        Some(Outcome::Completed)
    );
    // `a` completed at 1 s and was not restarted while `b` ran.
    assert_eq!(log(&mut h).len(), 2);

    // The failing condition fails the parallel and halts `a`, started in the same tick.
    let body = format!(
        "tree: {{parallel: {{children: [{}, {{depth: {{max: 10}}}}]}}}}\n",
        hold("a", 5.0)
    );
    let mut h = helm(&body);
    assert_eq!(at(&mut h, 0.0, 0.0, 0.0, 20.0).phase, Phase::Abort);
    assert_eq!(log(&mut h)[0], ("a".into(), EndStatus::Halted, 0.0, 0.0));
}

#[test]
fn memory_sequence_resumes_at_the_interrupted_leg_after_a_guard_recovers() {
    for (kind, second_run_of) in [("memory_sequence", "b"), ("sequence", "a")] {
        let body = format!(
            "tree: {{reactive_fallback: {{children: [\
             {{reactive_sequence: {{children: [{{depth: {{max: 10}}}}, {{{kind}: {{children: [{}, {}]}}}}]}}}}, {}]}}}}\n",
            hold("a", 1.0),
            hold("b", 10.0),
            hold("recover", 100.0)
        );
        let mut h = helm(&body);
        at(&mut h, 0.0, 0.0, 0.0, 5.0);
        at(&mut h, 1.0, 0.0, 0.0, 5.0); // a done, b starts
        at(&mut h, 2.0, 0.0, 0.0, 20.0); // guard fails: b halted, recover runs
        assert!(h.active_path().unwrap().ends_with("/recover"));
        at(&mut h, 3.0, 0.0, 0.0, 5.0); // guard passes again
        assert!(
            h.active_path()
                .unwrap()
                .ends_with(&format!("/{second_run_of}")),
            "{kind}"
        );
        let l = log(&mut h);
        assert_eq!(l[0], ("a".into(), EndStatus::Success, 0.0, 1.0));
        assert_eq!(l[1], ("b".into(), EndStatus::Halted, 1.0, 2.0));
        assert_eq!(l[2], ("recover".into(), EndStatus::Halted, 2.0, 3.0));
    }
}

// ---------------------------------------------------------------- decorators

#[test]
fn timeout_halts_its_child_and_fails() {
    let body = format!(
        "tree: {{fallback: {{children: [{{timeout: {{after: 2 s, child: {}}}}}, {}]}}}}\n",
        hold("slow", 10.0),
        hold("next", 1.0)
    );
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 0.0);
    at(&mut h, 1.9, 0.0, 0.0, 0.0);
    assert!(h.active_path().unwrap().ends_with("/slow"));
    at(&mut h, 2.0, 0.0, 0.0, 0.0);
    assert!(h.active_path().unwrap().ends_with("/next"));
    assert_eq!(
        log(&mut h),
        vec![("slow".into(), EndStatus::Halted, 0.0, 2.0)]
    );
    assert!(events(&mut h)
        .iter()
        .any(|e| matches!(e, Event::TimeoutExpired { after_s, .. } if *after_s == 2.0)));
}

#[test]
fn retry_restarts_a_failed_child_on_the_next_tick() {
    // `elapsed: at_least 2 s` fails at t = 0 and 1 and succeeds at t = 2: the third attempt.
    let mut h = helm("tree: {retry: {times: 3, child: {elapsed: {at_least: 2 s}}}}\n");
    assert_eq!(at(&mut h, 0.0, 0.0, 0.0, 0.0).outcome, None);
    assert_eq!(at(&mut h, 1.0, 0.0, 0.0, 0.0).outcome, None);
    assert_eq!(
        at(&mut h, 2.0, 0.0, 0.0, 0.0).outcome,
        Some(Outcome::Completed)
    );
    let attempts: Vec<u32> = events(&mut h)
        .iter()
        .filter_map(|e| match e {
            Event::Retry { attempt, .. } => Some(*attempt),
            _ => None,
        })
        .collect();
    assert_eq!(attempts, [2, 3]);

    let mut h = helm("tree: {retry: {times: 2, child: {elapsed: {at_least: 2 s}}}}\n");
    at(&mut h, 0.0, 0.0, 0.0, 0.0);
    // Two attempts spent: the mission tree fails (and the abort branch, already at the
    // surface, completes at once).
    assert_eq!(
        at(&mut h, 1.0, 0.0, 0.0, 0.0).outcome,
        Some(Outcome::Failed)
    );
}

#[test]
fn repeat_runs_its_child_to_success_n_times() {
    let mut h = helm(&format!(
        "tree: {{repeat: {{times: 3, child: {}}}}}\n",
        hold("r", 1.0)
    ));
    let mut done_at = None;
    for i in 0..10 {
        let t = i as f64;
        if at(&mut h, t, 0.0, 0.0, 0.0).outcome.is_some() {
            done_at = Some(t);
            break;
        }
    }
    // Runs 0→1, 2→3, 4→5 (each restart waits for the next tick).
    assert_eq!(done_at, Some(5.0));
    let l = log(&mut h);
    assert_eq!(
        l.iter().map(|r| (r.2, r.3)).collect::<Vec<_>>(),
        vec![(0.0, 1.0), (2.0, 3.0), (4.0, 5.0)]
    );
}

#[test]
fn invert_force_success_force_failure() {
    let cases = [
        ("{invert: {child: {depth: {max: 10}}}}", 5.0, Phase::Abort),
        ("{invert: {child: {depth: {max: 10}}}}", 20.0, Phase::Done),
        (
            "{force_success: {child: {depth: {max: 10}}}}",
            20.0,
            Phase::Done,
        ),
        (
            "{force_failure: {child: {depth: {max: 10}}}}",
            5.0,
            Phase::Abort,
        ),
    ];
    for (tree, depth, phase) in cases {
        let mut h = helm(&format!("tree: {tree}\n"));
        assert_eq!(
            at(&mut h, 0.0, 0.0, 0.0, depth).phase,
            phase,
            "{tree} at {depth} m"
        );
    }
    // RUNNING passes through, and halting the decorator halts the child.
    let body = format!("tree: {{reactive_sequence: {{children: [{{depth: {{max: 10}}}}, {{invert: {{child: {}}}}}]}}}}\n", hold("inner", 9.0));
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 0.0);
    assert!(h.active_path().unwrap().ends_with("/inner"));
    at(&mut h, 1.0, 0.0, 0.0, 20.0);
    assert_eq!(
        log(&mut h),
        vec![("inner".into(), EndStatus::Halted, 0.0, 1.0)]
    );
}

// ---------------------------------------------------------------- conditions

#[test]
fn conditions_on_numbers() {
    let check = |tree: &str, inp: HelmInputs| -> bool {
        let mut h = helm(&format!("tree: {tree}\n"));
        h.tick(&inp).outcome == Some(Outcome::Completed)
    };
    let n = |d| HelmInputs::nominal(0.0, nav(3.0, 4.0, d));
    assert!(check("{depth: {min: 5, max: 10}}", n(7.0)));
    assert!(!check("{depth: {min: 5, max: 10}}", n(10.5)));
    let mut alt = n(0.0);
    assert!(!check("{altitude: {min: 5}}", alt), "no bottom lock fails");
    alt.nav.altitude_m = ROption::RSome(6.0);
    assert!(check("{altitude: {min: 5}}", alt));
    // (3, 4) is 5 m from the origin.
    assert!(check(
        "{distance_from: {point: {north: 0, east: 0}, max: 5 m}}",
        n(0.0)
    ));
    assert!(!check(
        "{distance_from: {point: {north: 0, east: 0}, max: 4.9 m}}",
        n(0.0)
    ));
    let poly = "{inside_polygon: {points: [{north: 0, east: 0}, {north: 10, east: 0}, {north: 10, east: 10}]}}";
    assert!(!check(poly, n(0.0)), "(3, 4) is east of the diagonal n = e");
    let mut g = n(0.0);
    g.gps_fix_age_s = 3.0;
    assert!(check("{gps_fix_age: {max: 3 s}}", g));
    g.gps_fix_age_s = 3.1;
    assert!(!check("{gps_fix_age: {max: 3 s}}", g));
    let mut a = n(0.0);
    a.actuators_available[4] = false;
    assert!(check("{actuators_available: {indices: [0, 3, 5]}}", a));
    assert!(!check("{actuators_available: {indices: [0, 4]}}", a));
    let mut s = n(0.0);
    s.nav.source = seahelm_plugin_api::NavSource::DeadReckoningModel;
    assert!(check(
        "{nav_source: {any_of: [ins, dead_reckoning_model]}}",
        s
    ));
    assert!(!check("{nav_source: {any_of: [ins]}}", s));
}

// ---------------------------------------------------------------- behaviours

#[test]
fn waypoint_completes_on_depth_achieved_and_track_completed() {
    // (1)–(3) with d_tol = 1 m, R_tol = 10 m, target (100, 0) at 10 m.
    let mut h = helm("tree: {waypoint: {at: {north: 100, east: 0}, depth: 10}}\n");
    // r_togo = 10.1 > 10: running, although the depth error is 0.
    assert_eq!(at(&mut h, 0.0, 89.9, 0.0, 10.0).outcome, None);
    // r_togo = 9, but |d̄| = 1.5 > 1: running.
    assert_eq!(at(&mut h, 1.0, 91.0, 0.0, 8.5).outcome, None);
    // r_togo = 9, |d̄| = 0.8: both hold.
    assert_eq!(
        at(&mut h, 2.0, 91.0, 0.0, 9.2).outcome,
        Some(Outcome::Completed)
    );
}

#[test]
fn depth_achieved_uses_guidance_feedback_after_the_first_tick() {
    // Under (6) the guidance saturates d_des = 200 m to seabed − h_des; its depth error is the
    // one that counts. The vehicle is at 60 m, 140 m above the helm's demand.
    let mut h = helm("tree: {waypoint: {at: {north: 0, east: 0}, depth: 200, min_altitude: 50}}\n");
    let mut inp = HelmInputs::nominal(0.0, nav(0.0, 0.0, 60.0));
    inp.feedback.depth_error_m = ROption::RSome(0.4);
    // First tick: the feedback refers to the previous goal, so d̄ = 200 − 60 is used.
    assert_eq!(h.tick(&inp).outcome, None);
    inp.t = 1.0;
    assert_eq!(h.tick(&inp).outcome, Some(Outcome::Completed));
}

#[test]
fn track_start_defaults_to_the_previous_destination_then_the_position() {
    let mut h = helm(
        "tree: {sequence: {children: [{track: {to: {north: 100, east: 0}}}, {track: {to: {north: 100, east: 100}}}]}}\n",
    );
    let o = at(&mut h, 0.0, 5.0, 6.0, 0.0);
    assert_eq!(
        o.goal.start_ne_m,
        [5.0, 6.0],
        "first track starts where the vehicle is"
    );
    assert_eq!(o.goal.destination_ne_m, [100.0, 0.0]);
    let o = at(&mut h, 1.0, 95.0, 0.0, 0.0);
    assert_eq!(
        o.goal.start_ne_m,
        [100.0, 0.0],
        "second track starts at the first's D"
    );
    assert_eq!(o.goal.destination_ne_m, [100.0, 100.0]);
    assert_eq!(o.goal.cruise_speed_mps, 1.0);
}

#[test]
fn after_a_track_times_out_the_next_starts_where_the_vehicle_is() {
    // Track 1 to (1000, 0) times out after 1 min with the vehicle at (300, 40): the next
    // track starts there, not at the unreached (1000, 0). A skipped track likewise.
    let mut h = helm(
        "tree: {sequence: {children: [\
         {track: {to: {north: 1000, east: 0}, timeout: 1 min, on_timeout: success}},\
         {track: {to: {north: 1000, east: 500}}},\
         {track: {to: {north: 0, east: 500}}}]}}\n",
    );
    assert_eq!(
        at(&mut h, 0.0, 0.0, 0.0, 0.0).goal.destination_ne_m,
        [1000.0, 0.0]
    );
    let o = at(&mut h, 60.0, 300.0, 40.0, 0.0);
    assert_eq!(
        (o.goal.start_ne_m, o.goal.destination_ne_m),
        ([300.0, 40.0], [1000.0, 500.0]),
        "the track after the timeout starts at the vehicle"
    );
    // Track 2 reached: track 3 starts at its destination, as before.
    let o = at(&mut h, 900.0, 995.0, 500.0, 0.0);
    assert_eq!(
        (o.goal.start_ne_m, o.goal.destination_ne_m),
        ([1000.0, 500.0], [0.0, 500.0])
    );
}

#[test]
fn behaviour_timeout_counts_as_success_or_failure_and_is_logged() {
    let mut h = helm("tree: {waypoint: {at: {north: 1000, east: 0}, timeout: 1 min}}\n");
    assert_eq!(at(&mut h, 0.0, 0.0, 0.0, 0.0).outcome, None);
    assert_eq!(at(&mut h, 59.9, 0.0, 0.0, 0.0).outcome, None);
    assert_eq!(
        at(&mut h, 60.0, 0.0, 0.0, 0.0).outcome,
        Some(Outcome::Completed)
    );
    assert!(events(&mut h).iter().any(|e| matches!(
        e,
        Event::BehaviourTimeout {
            counted_as: EndStatus::Success,
            ..
        }
    )));

    let mut h = helm(
        "tree: {waypoint: {at: {north: 1000, east: 0}, timeout: 1 min, on_timeout: failure}}\n",
    );
    at(&mut h, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        at(&mut h, 60.0, 0.0, 0.0, 0.0).outcome,
        Some(Outcome::Failed)
    );
    assert!(events(&mut h).iter().any(|e| matches!(
        e,
        Event::BehaviourTimeout {
            counted_as: EndStatus::Failure,
            ..
        }
    )));
}

#[test]
fn profile_alternates_depths_with_hold_and_forced_pitch() {
    // ALR4M130's numbers: 500 ↔ 1500 m, d_tol 50 m, hold 300 s, pitch 30°.
    let mut h = helm(
        "tree: {profile: {to: {north: 10000, east: 0}, upper: 500, lower: 1500, hold: 300 s, \
         pitch: 30 deg, depth_tolerance: 50}}\n",
    );
    let p30 = 30f64.to_radians();
    let o = at(&mut h, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        o.goal.target_depth_m, 1500.0,
        "starts above the mid depth: descend first"
    );
    assert_eq!(
        (o.constraints.pitch_min_rad, o.constraints.pitch_max_rad),
        (-p30, -p30)
    );
    // |1500 − 1449| = 51 > 50: still descending.
    let o = at(&mut h, 100.0, 100.0, 0.0, 1449.0);
    assert_eq!(o.constraints.pitch_max_rad, -p30);
    // |1500 − 1451| = 49 ≤ 50: depth achieved (2), hold with the behaviour's own limits.
    let o = at(&mut h, 200.0, 200.0, 0.0, 1451.0);
    assert_eq!(o.goal.target_depth_m, 1500.0);
    assert_eq!(
        (o.constraints.pitch_min_rad, o.constraints.pitch_max_rad),
        (-15f64.to_radians(), 15f64.to_radians())
    );
    let o = at(&mut h, 499.0, 300.0, 0.0, 1500.0);
    assert_eq!(o.goal.target_depth_m, 1500.0, "299 s into the hold");
    let o = at(&mut h, 500.0, 300.0, 0.0, 1500.0);
    assert_eq!(o.goal.target_depth_m, 500.0, "after 300 s: the other depth");
    assert_eq!(
        (o.constraints.pitch_min_rad, o.constraints.pitch_max_rad),
        (p30, p30)
    );
    // Completes when the track does (3), at any depth.
    assert_eq!(
        at(&mut h, 9000.0, 9991.0, 0.0, 1000.0).outcome,
        Some(Outcome::Completed)
    );
}

#[test]
fn surface_dive_hover_and_gps_wait() {
    let mut h = helm(
        "tree: {sequence: {children: [\
         {dive: {depth: 20}}, {hover: {at: {north: 5, east: 5}, duration: 10 s}}, \
         {surface: {await_fix: 0 s}}, {wait_gps_fix: {max_age: 2 s}}]}}\n",
    );
    let o = at(&mut h, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        (o.goal.target_depth_m, o.goal.destination_ne_m),
        (20.0, [0.0, 0.0])
    );
    let o = at(&mut h, 1.0, 0.0, 0.0, 19.5);
    assert!(
        h.active_path().unwrap().ends_with("hover"),
        "dive done at |d̄| = 0.5"
    );
    assert_eq!(
        (o.goal.start_ne_m, o.goal.destination_ne_m),
        ([5.0, 5.0], [5.0, 5.0])
    );
    at(&mut h, 10.9, 5.0, 5.0, 20.0);
    let o = at(&mut h, 11.0, 5.0, 5.0, 20.0);
    assert!(h.active_path().unwrap().ends_with("surface"));
    assert_eq!(o.goal.target_depth_m, 0.0);
    assert!(
        o.constraints.pitch_min_rad >= 0.0,
        "never nose down on the way up"
    );
    at(&mut h, 12.0, 5.0, 5.0, 0.5);
    // Waiting: a fix 5 s old is older than the behaviour (started at 12 s) and too old.
    let mut inp = HelmInputs::nominal(13.0, nav(5.0, 5.0, 0.0));
    inp.gps_fix_age_s = 5.0;
    assert_eq!(h.tick(&inp).outcome, None);
    assert_eq!(h.output().goal.cruise_speed_mps, 0.0);
    inp.t = 14.0;
    inp.gps_fix_age_s = 0.5;
    assert_eq!(h.tick(&inp).outcome, Some(Outcome::Completed));
}

#[test]
fn surface_stays_up_for_a_fix_that_lands_on_the_estimate_or_for_await_fix() {
    // Default: on reaching the surface (|d̄| = 0.5 ≤ 1 m at 1 s) it waits at zero speed. A fix
    // older than the behaviour does not count, nor one 800 m off the estimate (the first after
    // a long leg); one within 5 m completes.
    let mut h = helm("tree: {surface: {}}\n");
    assert_eq!(at(&mut h, 0.0, 0.0, 0.0, 5.0).goal.cruise_speed_mps, 1.0);
    let mut inp = HelmInputs::nominal(1.0, nav(0.0, 0.0, 0.5));
    assert_eq!(h.tick(&inp).outcome, None);
    assert_eq!(h.output().goal.cruise_speed_mps, 0.0);
    for (t, age, innovation, done) in [
        (2.0, 5.0, f64::NAN, false),
        (3.0, 0.0, 800.0, false),
        (4.0, 0.0, 3.0, true),
    ] {
        inp.t = t;
        inp.gps_fix_age_s = age;
        inp.gps_fix_innovation_m = innovation;
        let want = done.then_some(Outcome::Completed);
        assert_eq!(h.tick(&inp).outcome, want, "t = {t} s");
    }
    // No fix: it completes `await_fix` after reaching the surface (at 1 s), still a success.
    let mut h = helm("tree: {surface: {await_fix: 10 s}}\n");
    at(&mut h, 0.0, 0.0, 0.0, 5.0);
    let o = h
        .tick(&HelmInputs::nominal(1.0, nav(0.0, 0.0, 0.5)))
        .outcome;
    assert_eq!(o, None);
    let o = h
        .tick(&HelmInputs::nominal(10.9, nav(0.0, 0.0, 0.5)))
        .outcome;
    assert_eq!(o, None);
    let o = h
        .tick(&HelmInputs::nominal(11.0, nav(0.0, 0.0, 0.5)))
        .outcome;
    assert_eq!(o, Some(Outcome::Completed));
    // await_fix 0 s: on the depth alone.
    let mut h = helm("tree: {surface: {await_fix: 0 s}}\n");
    let o = h
        .tick(&HelmInputs::nominal(0.0, nav(0.0, 0.0, 0.5)))
        .outcome;
    assert_eq!(o, Some(Outcome::Completed));
}

#[test]
fn wait_gps_fix_waits_until_a_fix_lands_within_its_bound_of_the_estimate() {
    // A fused fix 800 m off the estimate is not converged, nor the next ones until one lands
    // within 5 m (the default), which completes.
    let mut h = helm("tree: {wait_gps_fix: {}}\n");
    let mut inp = HelmInputs::nominal(0.0, nav(0.0, 0.0, 0.0));
    assert_eq!(h.tick(&inp).outcome, None);
    for (t, innovation, done) in [
        (1.0, 800.0, false),
        (2.0, 720.0, false),
        (30.0, 5.2, false),
        (31.0, 4.7, true),
    ] {
        inp.t = t;
        inp.gps_fix_age_s = 0.0;
        inp.gps_fix_innovation_m = innovation;
        let want = done.then_some(Outcome::Completed);
        assert_eq!(
            h.tick(&inp).outcome,
            want,
            "t = {t} s, innovation {innovation} m"
        );
    }
    // A navigation that does not fuse fixes (an INS) reports none: the first fresh fix does.
    let mut h = helm("tree: {wait_gps_fix: {converged_within: 1 m}}\n");
    let mut inp = HelmInputs::nominal(0.0, nav(0.0, 0.0, 0.0));
    assert_eq!(h.tick(&inp).outcome, None);
    inp.t = 1.0;
    inp.gps_fix_age_s = 0.0;
    assert!(inp.gps_fix_innovation_m.is_nan());
    assert_eq!(h.tick(&inp).outcome, Some(Outcome::Completed));
}

// ---------------------------------------------------------------- health checks

fn long_mission(health: &str) -> Helm {
    helm(&format!(
        "health:\n{health}\ntree: {{sequence: {{children: [{}, {}]}}}}\n",
        hold("one", 1000.0),
        hold("two", 1000.0)
    ))
}

#[test]
fn max_depth_debounce_and_hysteresis() {
    let mut h = long_mission("  - {check: {max_depth: {limit: 100 m, hysteresis: 2 m}}, action: warn, debounce: 5 s, clear_after: 10 s}");
    // Bad from t = 0; trips after 5 s continuously bad.
    for t in 0..5 {
        at(&mut h, t as f64, 0.0, 0.0, 101.0);
        assert!(!h.check_states()[0].tripped, "t={t}");
    }
    // A good tick resets the debounce.
    at(&mut h, 5.0, 0.0, 0.0, 99.0);
    for t in 6..11 {
        at(&mut h, t as f64, 0.0, 0.0, 101.0);
    }
    assert!(!h.check_states()[0].tripped, "bad since 6 s, 4 s only");
    at(&mut h, 11.0, 0.0, 0.0, 101.0);
    assert!(h.check_states()[0].tripped);
    // 99 m is within the 2 m hysteresis band (bad while > 98 m): no clearing.
    for t in 12..40 {
        at(&mut h, t as f64, 0.0, 0.0, 99.0);
    }
    assert!(h.check_states()[0].tripped);
    // Below 98 m for clear_after = 10 s clears.
    for t in 40..50 {
        at(&mut h, t as f64, 0.0, 0.0, 97.0);
    }
    assert!(h.check_states()[0].tripped, "good for 9 s");
    at(&mut h, 50.0, 0.0, 0.0, 97.0);
    assert!(!h.check_states()[0].tripped);
    let ev = events(&mut h);
    let check = CheckId(0);
    assert_eq!(
        ev.iter()
            .filter(|e| **e == Event::Warning { check })
            .count(),
        1
    );
    assert!(ev.contains(&Event::HealthCleared { check }));
    assert_eq!(h.output().outcome, None, "warn never stops the mission");
}

#[test]
fn countermeasures_escalate_warn_skip_abort_emergency() {
    let mut h = long_mission("  - {check: {leak: {}}, action: warn, escalate_after: 10 s}");
    let leak = |t: f64| {
        let mut i = HelmInputs::nominal(t, nav(0.0, 0.0, 50.0));
        i.leak = true;
        i
    };
    h.tick(&leak(0.0));
    assert!(h.active_path().unwrap().ends_with("/one"));
    h.tick(&leak(10.0));
    // Skip: `one` ends (as success) and `two` starts.
    assert!(h.active_path().unwrap().ends_with("/two"));
    assert!(events(&mut h)
        .iter()
        .any(|e| matches!(e, Event::BehaviourSkipped { .. })));
    assert_eq!(h.tick(&leak(20.0)).phase, Phase::Abort);
    let o = *h.tick(&leak(30.0));
    assert!(o.emergency);
    assert_eq!(o.outcome, Some(Outcome::Emergency));
}

#[test]
fn depth_sensor_faults_stale_nan_frozen_jump() {
    let spec = "  - {check: {depth_sensor: {stale_after: 5 s, frozen_after: 30 s, max_jump: 10 m}}, action: emergency}";
    let run = |f: &dyn Fn(f64) -> (f64, bool)| -> Option<f64> {
        let mut h = long_mission(spec);
        for i in 0..200 {
            let t = i as f64;
            let mut inp = HelmInputs::nominal(t, nav(0.0, 0.0, 50.0));
            (inp.depth_sensor_m, inp.depth_sensor_valid) = f(t);
            if h.tick(&inp).emergency {
                return Some(t);
            }
        }
        None
    };
    let noisy = |t: f64| 50.0 + 0.01 * (t * 1.3).sin();
    assert_eq!(run(&|t| (noisy(t), true)), None, "a healthy sensor");
    assert_eq!(
        run(&|t| (noisy(t), t < 20.0)),
        Some(24.0),
        "invalid from 20 s, stale 5 s after the last valid reading at 19 s"
    );
    assert_eq!(
        run(&|t| (if t >= 7.0 { f64::NAN } else { noisy(t) }, true)),
        Some(7.0),
        "NaN at once"
    );
    assert_eq!(
        run(&|t| (if t >= 10.0 { 50.0 } else { noisy(t) }, true)),
        Some(40.0),
        "the same value from 10 s for 30 s"
    );
    assert_eq!(
        run(&|t| (noisy(t) + if t >= 12.0 { 15.0 } else { 0.0 }, true)),
        Some(12.0),
        "a 15 m jump"
    );
}

#[test]
fn lost_actuator_aborts_and_the_abort_branch_surfaces() {
    let mut h =
        long_mission("  - {check: {actuators: {indices: [2]}}, action: abort, debounce: 1 s}");
    let mut inp = HelmInputs::nominal(0.0, nav(0.0, 0.0, 10.0));
    h.tick(&inp);
    inp.actuators_available[2] = false;
    inp.t = 1.0;
    assert_eq!(h.tick(&inp).phase, Phase::Mission, "debounce");
    inp.t = 2.0;
    assert_eq!(h.tick(&inp).phase, Phase::Abort);
    assert_eq!(h.output().goal.target_depth_m, 0.0);
    inp.t = 3.0;
    inp.nav.position_ned_m[2] = 0.2;
    assert_eq!(h.tick(&inp).outcome, Some(Outcome::Aborted));
    let l = log(&mut h);
    assert_eq!(l[0], ("one".into(), EndStatus::Halted, 0.0, 2.0));
    assert_eq!(l[1].0, "surface");
}

// ---------------------------------------------------------------- recommendations

fn path(points: &[[f64; 2]]) -> seahelm_plugin_api::Path {
    let mut p = seahelm_plugin_api::Path::EMPTY;
    for q in points {
        p.push(*q);
    }
    p
}

#[test]
fn accepted_recommendation_is_flown_then_the_behaviour_resumes() {
    let mut h = helm("tree: {waypoint: {at: {north: 1000, east: 0}, depth: 30}}\n");
    at(&mut h, 0.0, 0.0, 0.0, 30.0);
    let p = path(&[[100.0, 50.0], [200.0, 0.0]]);
    let mut inp = HelmInputs::nominal(1.0, nav(10.0, 0.0, 30.0));
    inp.recommendation = Some(&p);
    let o = *h.tick(&inp);
    assert_eq!(o.phase, Phase::Detour);
    assert_eq!(
        (o.goal.start_ne_m, o.goal.destination_ne_m),
        ([10.0, 0.0], [100.0, 50.0])
    );
    assert_eq!(o.goal.target_depth_m, 30.0);
    let o = at(&mut h, 2.0, 95.0, 48.0, 30.0);
    assert_eq!(
        (o.goal.start_ne_m, o.goal.destination_ne_m),
        ([100.0, 50.0], [200.0, 0.0])
    );
    let o = at(&mut h, 3.0, 195.0, 0.0, 30.0);
    assert_eq!(o.phase, Phase::Mission);
    assert_eq!(o.goal.destination_ne_m, [1000.0, 0.0]);
    let ev = events(&mut h);
    assert!(
        ev.contains(&Event::RecommendationAccepted { points: 2 })
            && ev.contains(&Event::DetourCompleted {
                end: DetourEnd::Flown
            }),
        "{ev:?}"
    );
}

#[test]
fn rejected_recommendation_skips_or_aborts() {
    let p = path(&[[100.0, 50.0]]);
    let body = format!(
        "avoidance: {{on_recommendation: skip}}\ntree: {{sequence: {{children: [{}, {}]}}}}\n",
        hold("one", 100.0),
        hold("two", 100.0)
    );
    let mut h = helm(&body);
    at(&mut h, 0.0, 0.0, 0.0, 0.0);
    let mut inp = HelmInputs::nominal(1.0, nav(0.0, 0.0, 0.0));
    inp.recommendation = Some(&p);
    h.tick(&inp);
    assert!(h.active_path().unwrap().ends_with("/two"));
    assert!(events(&mut h).contains(&Event::RecommendationRejected {
        then: Rejection::SkipBehaviour
    }));

    let mut h = helm(&body.replace("skip", "abort"));
    at(&mut h, 0.0, 0.0, 0.0, 5.0);
    inp.nav.position_ned_m[2] = 5.0;
    assert_eq!(h.tick(&inp).phase, Phase::Abort);
}

#[test]
fn event_details_name_their_subject() {
    let mut h = long_mission("  - {name: wet, check: {leak: {}}, action: abort}");
    let mut inp = HelmInputs::nominal(0.0, nav(0.0, 0.0, 3.0));
    h.tick(&inp);
    inp.t = 1.0;
    inp.leak = true;
    h.tick(&inp);
    let ev: Vec<Event> = events(&mut h);
    assert!(ev.contains(&Event::HealthTripped {
        check: CheckId(0),
        countermeasure: Countermeasure::Abort
    }));
    let details: Vec<String> = ev
        .iter()
        .map(|e| format!("{} {}", e.kind(), e.detail(&h)))
        .collect();
    assert!(
        details.contains(&"health_tripped wet: tripped, countermeasure abort".to_string()),
        "{details:?}"
    );
    assert!(
        details
            .iter()
            .any(|d| d == "behaviour_ended tree/0:sequence/one: halted"),
        "{details:?}"
    );
}

#[test]
fn a_silent_vehicle_trips_the_link_check_and_its_action_runs() {
    let mut h = long_mission("  - {check: {link: {silent_after: 1.5 s}}, action: abort}");
    let silent = |t: f64, s: f64| {
        let mut i = HelmInputs::nominal(t, nav(0.0, 0.0, 10.0));
        i.vehicle_silent_s = s;
        i
    };
    // Silent 1.5 s is not more than 1.5 s; a vehicle heard again starts over.
    for (t, s) in [(0.0, 0.0), (1.0, 1.0), (2.0, 1.5), (3.0, 0.0), (4.0, 1.4)] {
        assert_eq!(h.tick(&silent(t, s)).phase, Phase::Mission, "t={t}");
    }
    assert_eq!(h.tick(&silent(5.0, 1.6)).phase, Phase::Abort);
    assert!(h.check_states()[0].tripped);
    assert_eq!(h.output().goal.target_depth_m, 0.0, "the abort surfaces");
}

#[test]
fn a_mission_without_a_link_check_raises_the_emergency_after_a_second_of_silence() {
    let mut h = long_mission("  - {check: {leak: {}}, action: warn}");
    let mut inp = HelmInputs::nominal(0.0, nav(0.0, 0.0, 10.0));
    inp.vehicle_silent_s = 1.0;
    assert!(!h.tick(&inp).emergency, "1 s is not more than 1 s");
    inp.t = 0.1;
    inp.vehicle_silent_s = 1.1;
    let o = *h.tick(&inp);
    assert!(o.emergency);
    assert_eq!(o.outcome, Some(Outcome::Emergency));
}

/// `mission_failed` names where the failure began: the guard that failed, through the
/// sequence and the reactive sequence above it; an `invert` whose child succeeded; a
/// `timeout` that expired.
#[test]
fn mission_failed_names_the_node_where_the_failure_began() {
    let failed_at = |h: &mut Helm| {
        let node = events(h)
            .into_iter()
            .find_map(|e| match e {
                Event::MissionFailed { node } => Some(node),
                _ => None,
            })
            .expect("a mission_failed event");
        h.node_path(node.0).to_string()
    };
    // A guard fails at 20 m while `a` runs.
    let mut h = helm(&format!(
        "tree: {{reactive_sequence: {{children: [{{sequence: {{name: guards, children: [{{elapsed: {{less_than: 1 h}}}}, {{depth: {{max: 10}}}}]}}}}, {}]}}}}\n",
        hold("a", 100.0)
    ));
    at(&mut h, 0.0, 0.0, 0.0, 5.0);
    assert_eq!(at(&mut h, 1.0, 0.0, 0.0, 20.0).phase, Phase::Abort);
    assert_eq!(failed_at(&mut h), "tree/0:reactive_sequence/guards/1:depth");
    // A failure in a fallback's first child is not the mission's: the fallback goes on,
    // and its second child's inverted success is where the failure begins.
    let mut h = helm(
        "tree: {fallback: {children: [{depth: {max: 10}}, {invert: {name: not shallow, child: {depth: {max: 30}}}}]}}\n",
    );
    assert_eq!(at(&mut h, 0.0, 0.0, 0.0, 20.0).phase, Phase::Abort);
    assert_eq!(failed_at(&mut h), "tree/0:fallback/not shallow");
    // An expired timeout, its child halted while running.
    let mut h = helm(&format!(
        "tree: {{timeout: {{name: budget, after: 2 s, child: {}}}}}\n",
        hold("a", 100.0)
    ));
    for t in [0.0, 1.0] {
        assert_eq!(at(&mut h, t, 0.0, 0.0, 0.0).phase, Phase::Mission);
    }
    // At the surface already: the abort branch's surface ends on the same tick.
    let o = at(&mut h, 2.5, 0.0, 0.0, 0.0);
    assert_eq!(o.outcome, Some(Outcome::Failed));
    assert_eq!(failed_at(&mut h), "tree/budget");
}
