# yaml-language-server: $schema=../../schemas/mission.schema.json
# Fault scenario: ALR profiling when the depth sensor drops out at t = 40 min.
# Expected outcome: emergency (the helm raises the flag after the sensor is stale for 5 s;
# the vehicle file's emergency settings bring it to the surface).
name: ALR-DEPTH-SENSOR
description: One profiling transect on ALR; the depth sensor stops giving valid readings.
vehicle: alr
origin: {lat: 48.2500, lon: -10.1000}
defaults:
  speed: 1.0 m/s
  depth_tolerance: 50 m
  acceptance_radius: 50 m
  pitch_min: -30 deg
  pitch_max: 30 deg
  look_ahead: 50 m
  integral_cross_track: true
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
health:
  - name: depth sensor
    check: {depth_sensor: {stale_after: 5 s, max_jump: 50 m}}
    action: emergency
  - check: {max_depth: {limit: 1600 m, hysteresis: 20 m}}
    action: abort
    debounce: 10 s
  - check: {mission_timeout: {limit: 6 h}}
    action: abort
tree:
  sequence:
    name: profiling
    children:
      - profile:
          name: transect
          from: {north: 0 m, east: 0 m}
          to: {north: 10 km, east: 0 m}
          upper: 500 m
          lower: 1500 m
          hold: 300 s
          pitch: 30 deg
      - surface: {name: surface at end, depth_tolerance: 1 m, timeout: 2 h}
simulation:
  seabed:
    flat: {depth: 3000 m}
  faults:
    - {at: 40 min, fault: {sensor_dropout: {sensor: depth}}}
  max_time: 6 h
