# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: AH-1 at 2 m strafing at 0.3 m/s along a track due north while
# holding a heading of 60 deg.
name: AH1-STRAFE
vehicle: ah1
origin: {lat: 50.9, lon: -1.4}
defaults:
  speed: 0.3 m/s
  depth: 2 m
  depth_tolerance: 0.2 m
  acceptance_radius: 1 m
  pitch_min: -10 deg
  pitch_max: 10 deg
  heave_min: -0.3 m/s
  heave_max: 0.3 m/s
  roll: 0 deg
  look_ahead: 5 m
  modes:
    frontal: roll_passthrough
    vertical: hover_depth
    horizontal: track_following_strafe
tree:
  sequence:
    name: strafe
    children:
      - dive: {name: dive, depth: 2 m, timeout: 2 min}
      - track: {name: strafe north, from: {north: 0 m, east: 0 m}, to: {north: 60 m, east: 0 m}, heading: 60 deg, timeout: 10 min}
simulation:
  seabed:
    flat: {depth: 10 m}
  max_time: 20 min
