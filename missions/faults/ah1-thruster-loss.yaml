# yaml-language-server: $schema=../../schemas/mission.schema.json
# Fault scenario: AH-1 loses its forward sway thruster (effector 2) during the strafe legs.
# Expected outcome: aborted (the health check aborts; the abort branch surfaces the vehicle
# with hover-style depth control through the normal chain).
name: AH1-THRUSTER-LOSS
description: AH1M007's slant-heading legs; a sway thruster fails at t = 2 min.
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
  modes:
    frontal: roll_passthrough
    vertical: hover_depth
    horizontal: track_following_strafe
health:
  - name: sway thrusters
    check: {actuators: {indices: [2, 3]}}
    action: abort
    debounce: 1 s
  - check: {mission_timeout: {limit: 30 min}}
    action: abort
tree:
  sequence:
    name: AH1 legs
    children:
      - dive: {depth: 2 m, timeout: 2 min}
      - track: {name: leg 1, from: {north: 0 m, east: 0 m}, to: {north: 40 m, east: 0 m}, heading: 0 deg}
      - track: {name: leg 2, to: {north: 40 m, east: 20 m}, heading: 45 deg}
      - track: {name: leg 3, to: {north: 0 m, east: 20 m}, heading: 90 deg}
      - surface: {timeout: 2 min}
abort:
  surface:
    name: abort surface
    modes: {horizontal: horizontal_disabled}
    timeout: 5 min
simulation:
  seabed:
    flat: {depth: 10 m}
  faults:
    - {at: 2 min, fault: {actuator_dead: {index: 2}}}
  max_time: 30 min
