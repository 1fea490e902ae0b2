# yaml-language-server: $schema=../../schemas/mission.schema.json
# The tutorial's mission (docs/TUTORIAL.md): a triangle of three legs at 30 m, the last one
# climbing to the surface, then a GPS fix.
name: TUTORIAL
description: >
  Dive along the first leg to 30 m, fly the second at 30 m, climb to the surface along the
  third, back at the start, and wait there for a GPS fix.
author: Seahelm tutorial
vehicle: autosub5
origin: {lat: 95, lon: -7.0833}
defaults:
  speed: 1.1 m/s
  depth: 30 m
  depth_tolerance: 2 m
  acceptance_radius: 20 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  min_altitude: 10 m
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
health:
  - check: {max_depth: {limit: 60 m, hysteresis: 2 m}}
    action: abort
    debounce: 5 s
  - check: {min_altitude: {limit: 5 m}}
    action: abort
    debounce: 5 s
  - check: {depth_sensor: {stale_after: 5 s}}
    action: emergency
  - check: {mission_timeout: {limit: 1 h}}
    action: abort
  - check:
      geofence:
        polygon:
          - {north: -200 m, east: -200 m}
          - {north: 600 m, east: -200 m}
          - {north: 600 m, east: 600 m}
          - {north: -200 m, east: 600 m}
    action: abort
    debounce: 10 s
tree:
  sequence:
    name: triangle
    children:
      - track:
          name: leg 1 north
          from: {north: 0 m, east: 0 m}
          to: {north: 300 m, east: 0 m}
      - track:
          name: leg 2 south-east
          to: {north: 0 m, east: 300 m}
      - track:
          name: leg 3 home, climbing
          to: {north: 0 m, east: 0 m}
          depth: 0 m
          min_altitude: 0 m
          pitch_min: 0 deg
      - wait_gps_fix:
          name: fix
          timeout: 5 min
simulation:
  current:
    constant: {speed: 0.2 m/s, towards: 90 deg}
  seabed:
    flat: {depth: 80 m}
  max_time: 1 h
# editor: line 10
