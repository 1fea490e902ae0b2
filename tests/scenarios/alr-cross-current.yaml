# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: ALR on a 5 km track at 500 m, dived from the surface on the track itself,
# in a 0.4 m/s current at 90° to it, with the integral cross-track correction of (9) on. The
# seabed at 600 m gives the DVL bottom lock at depth, so the estimate sees the current's push.
name: ALR-CROSS-CURRENT
vehicle: alr
origin: {lat: 48.0, lon: -10.0}
defaults:
  speed: 1.0 m/s
  depth: 500 m
  depth_tolerance: 2 m
  acceptance_radius: 50 m
  pitch_min: -30 deg
  pitch_max: 30 deg
  look_ahead: 50 m
  integral_cross_track: true
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
tree:
  sequence:
    name: cross current
    children:
      - track: {name: transect, from: {north: 0 m, east: 0 m}, to: {north: 5000 m, east: 0 m}, timeout: 3 h}
simulation:
  current:
    constant: {speed: 0.4 m/s, towards: 90 deg}
  seabed:
    flat: {depth: 600 m}
  max_time: 4 h
