# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: Autosub5 at 1.1 m/s holding 50 m altitude through (6) over a
# seabed that deepens by 2 % towards the north.
name: AS5-ALTITUDE
vehicle: autosub5
origin: {lat: 50.0, lon: -7.0}
defaults:
  speed: 1.1 m/s
  depth: 400 m
  depth_tolerance: 5 m
  acceptance_radius: 50 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  min_altitude: 50 m
  look_ahead: 50 m
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
tree:
  sequence:
    name: terrain following
    children:
      - track: {name: upslope, from: {north: 0 m, east: 0 m}, to: {north: 3000 m, east: 0 m}, timeout: 2 h}
simulation:
  seabed:
    slope: {depth: 100 m, gradient: 0.02, downhill: 0 deg}
  max_time: 3 h
