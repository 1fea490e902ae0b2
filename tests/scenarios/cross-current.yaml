# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: Autosub5 on a 2 km track due north at 30 m with a 0.3 m/s
# current setting due east. The test flies it with the integral cross-track term (9) on and
# off (it rewrites `integral_cross_track`).
name: CROSS-CURRENT
vehicle: autosub5
origin: {lat: 50.0, lon: -7.0}
defaults:
  speed: 1.1 m/s
  depth: 30 m
  depth_tolerance: 5 m
  acceptance_radius: 20 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  look_ahead: 50 m
  integral_cross_track: true
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
tree:
  sequence:
    name: cross-current
    children:
      - track: {name: track, from: {north: 0 m, east: 0 m}, to: {north: 2000 m, east: 0 m}, timeout: 1 h}
simulation:
  current:
    constant: {speed: 0.3 m/s, towards: 90 deg}
  seabed:
    flat: {depth: 200 m}
  max_time: 2 h
