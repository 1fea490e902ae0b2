//! The reference tree shape used to compare behaviour-tree engines: a
//! reactive sequence of a health guard — a sequence of K numeric conditions (depth < max,
//! altitude > min, sensor age < max, battery-like budget, geofence distance < radius, repeated
//! for larger K) — and a sequence of N legs, each RUNNING for 1000 ticks and then SUCCESS.
//! Shared by the criterion bench and the allocation test so that both measure the same tree.

/// Tick period the legs are timed with, s: a leg holds for 1000 ticks.
pub const DT_S: f64 = 0.1;

/// The reference mission as YAML (a complete mission file).
pub fn mission_yaml(n_legs: usize, k_conditions: usize) -> String {
    const CONDITIONS: [&str; 5] = [
        "{depth: {max: 1000 m}}",
        "{altitude: {min: 5 m}}",
        "{gps_fix_age: {max: 1000 h}}",
        "{elapsed: {less_than: 10000 h}}",
        "{distance_from: {point: {north: 0, east: 0}, max: 1000 km}}",
    ];
    let mut s = String::from(
        "name: reference\nvehicle: none\norigin: {lat: 50, lon: -4}\n\
         defaults: {speed: 1, depth_tolerance: 1, acceptance_radius: 10, pitch_min: -15 deg, \
         pitch_max: 15 deg, modes: {frontal: frontal_disabled, vertical: flight_depth, \
         horizontal: track_following}}\n\
         tree:\n  reactive_sequence:\n    children:\n      - sequence:\n          name: guard\n          children:\n",
    );
    for k in 0..k_conditions {
        s.push_str(&format!(
            "            - {}\n",
            CONDITIONS[k % CONDITIONS.len()]
        ));
    }
    s.push_str("      - memory_sequence:\n          name: legs\n          children:\n");
    let hold = 1000.0 * DT_S;
    for i in 0..n_legs {
        s.push_str(&format!(
            "            - {{hold_position: {{name: leg {i}, duration: {hold} s}}}}\n"
        ));
    }
    s
}
