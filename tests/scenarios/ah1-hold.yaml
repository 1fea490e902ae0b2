# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: AH-1 at 2 m holding its position for 270 s, heading 60 deg, in a 0.2 m/s
# current flowing east.
name: AH1-HOLD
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
      - hold_position: {name: hold, duration: 270 s, heading: 60 deg}
simulation:
  current:
    constant: {speed: 0.2 m/s, towards: 90 deg}
  seabed:
    flat: {depth: 10 m}
  max_time: 20 min
