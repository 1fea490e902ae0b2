# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: ALR from the surface to 500 m, then holding it along a track.
name: ALR-DIVE-500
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
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
tree:
  sequence:
    name: dive and hold
    children:
      - track: {name: hold 500 m, from: {north: 0 m, east: 0 m}, to: {north: 5000 m, east: 0 m}, timeout: 3 h}
simulation:
  seabed:
    flat: {depth: 3000 m}
  max_time: 4 h
