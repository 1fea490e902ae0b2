# yaml-language-server: $schema=../../schemas/mission.schema.json
# Fault scenario: the track-following plugin faults (NaN outputs) at t = 10 min. The chain
# replaces it by its configured fallback and the helm logs a warning; the mission goes on.
# Expected outcome: completed.
name: PLUGIN-FAULT
description: A short Autosub5 transect with a guidance plugin fault.
vehicle: autosub5
origin: {lat: 50.1667, lon: -7.0833}
defaults:
  speed: 1.1 m/s
  depth: 30 m
  depth_tolerance: 5 m
  acceptance_radius: 50 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  look_ahead: 50 m
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
health:
  - name: plugin fault
    check: {plugin: {}}
    action: warn
  - check: {mission_timeout: {limit: 2 h}}
    action: abort
tree:
  sequence:
    name: transect
    children:
      - track: {name: out, from: {north: 0 m, east: 0 m}, to: {north: 1500 m, east: 0 m}}
      - track: {name: back, to: {north: 1500 m, east: 500 m}}
      - track: {name: home, to: {north: 0 m, east: 500 m}, depth: 0 m, pitch_min: 0 deg}
simulation:
  seabed:
    flat: {depth: 100 m}
  faults:
    - {at: 10 min, fault: {plugin_fault: {plugin: track_following}}}
  max_time: 2 h
