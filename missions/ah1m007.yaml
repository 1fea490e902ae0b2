# yaml-language-server: $schema=../schemas/mission.schema.json
# AH1M007 (paper Sec. 5.3): AH-1 hover-capable AUV in Empress Dock, Southampton.
name: AH1M007
description: >
  Six tracks at 2 m depth, each flown with a heading that differs from the track direction
  (slant headings): track-following strafe (12) on the horizontal plane, hover-style depth
  control on the vertical plane, roll held at 0 deg. Two pairs of legs are reciprocal.
author: Seahelm (after Fenucci et al. 2024, Sec. 5.3)
vehicle: ah1
origin: {lat: 50.8967, lon: -1.3933}
defaults:
  speed: 0.4 m/s
  depth: 2 m
  depth_tolerance: 0.3 m
  acceptance_radius: 2 m
  pitch_min: -10 deg
  pitch_max: 10 deg
  heave_min: -0.3 m/s
  heave_max: 0.3 m/s
  roll: 0 deg
  look_ahead: 5 m
  integral_cross_track: false
  modes:
    frontal: roll_passthrough
    vertical: hover_depth
    horizontal: track_following_strafe
health:
  - check: {max_depth: {limit: 8 m, hysteresis: 0.5 m}}
    action: abort
    debounce: 2 s
  - check: {depth_sensor: {stale_after: 2 s}}
    action: emergency
  - check: {leak: {}}
    action: abort
  - check: {mission_timeout: {limit: 30 min}}
    action: abort
  - check:
      geofence:
        polygon:
          - {north: -20 m, east: -20 m}
          - {north: 60 m, east: -20 m}
          - {north: 60 m, east: 40 m}
          - {north: -20 m, east: 40 m}
    action: abort
    debounce: 5 s
tree:
  sequence:
    name: AH1M007
    children:
      - dive: {name: dive to 2 m, depth: 2 m, timeout: 2 min}
      - track: {name: leg 1, from: {north: 0 m, east: 0 m}, to: {north: 40 m, east: 0 m}, heading: 0 deg}
      - track: {name: leg 2, to: {north: 40 m, east: 20 m}, heading: 45 deg}
      - track: {name: leg 3, to: {north: 0 m, east: 20 m}, heading: 90 deg}
      - track: {name: leg 4 (reciprocal of 3), to: {north: 40 m, east: 20 m}, heading: 315 deg}
      - track: {name: leg 5 (reciprocal of 2), to: {north: 40 m, east: 0 m}, heading: 180 deg}
      - track: {name: leg 6, to: {north: 0 m, east: 0 m}, heading: 270 deg}
      - surface: {name: surface, timeout: 2 min}
simulation:
  seabed:
    flat: {depth: 10 m}
  max_time: 30 min
