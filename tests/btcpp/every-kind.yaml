# yaml-language-server: $schema=../../schemas/mission.schema.json
# Every node kind of the mission format in one tree, for the BehaviorTree.CPP export check
# (tools/btcpp_check.py): with every Seahelm condition and behaviour succeeding, the tree
# succeeds.
name: EVERY-KIND
description: Each of the thirty node kinds at least once; not meant to be flown.
vehicle: ah1
origin: {lat: 50.8967, lon: -1.3933}
defaults:
  speed: 0.4 m/s
  depth: 2 m
  depth_tolerance: 0.3 m
  acceptance_radius: 2 m
  pitch_min: -10 deg
  pitch_max: 10 deg
  modes:
    frontal: roll_passthrough
    vertical: hover_depth
    horizontal: track_following_strafe
subtrees:
  leg:
    params: [to_north]
    tree:
      track: {to: {north: $to_north, east: 0 m}}
tree:
  reactive_sequence:
    name: guarded
    children:
      - sequence:
          name: guards
          children:
            - depth: {max: 8 m}
            - altitude: {min: 1 m}
            - inside_polygon:
                points:
                  - {north: -500 m, east: -500 m}
                  - {north: 1500 m, east: -500 m}
                  - {north: 1500 m, east: 1500 m}
                  - {north: -500 m, east: 1500 m}
            - distance_from: {point: {north: 0 m, east: 0 m}, max: 3 km}
            - elapsed: {less_than: 2 h}
            - nav_source: {any_of: [ins, dead_reckoning_dvl]}
            - gps_fix_age: {max: 1 h}
            - actuators_available: {indices: [0, 1]}
      - memory_sequence:
          name: mission
          children:
            - dive: {depth: 3 m}
            - timeout:
                after: 30 min
                child: {waypoint: {at: {north: 200 m, east: 0 m}}}
            - retry:
                times: 2
                child: {subtree: {ref: leg, args: {to_north: 400 m}}}
            - repeat:
                times: 2
                child: {hover: {duration: 1 min}}
            - fallback:
                children:
                  - force_failure: {child: {hold_position: {duration: 30 s}}}
                  - invert: {child: {invert: {child: {depth: {min: 0 m}}}}}
            - reactive_fallback:
                children:
                  - force_success: {child: {profile: {to: {north: 800 m, east: 0 m}, upper: 1 m, lower: 4 m, hold: 10 s, pitch: 10 deg}}}
            - parallel:
                children:
                  - lawnmower: {start: {north: 800 m, east: 0 m}, legs: 2, length: 200 m, spacing: 50 m, leg_heading: 90 deg}
                  - elapsed: {at_least: 0 s}
            - surface: {}
            - wait_gps_fix: {}
