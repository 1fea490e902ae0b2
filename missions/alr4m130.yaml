# yaml-language-server: $schema=../schemas/mission.schema.json
# ALR4M130 (paper Sec. 5.2): ALR-4 CTD profiling in the mid-water column up Whittard Canyon.
name: ALR4M130
description: >
  Saw-tooth profiling between 500 m and 1500 m along two transects, 14.2 km heading
  north-east and 15.6 km heading north, with a surfacing for a GPS fix between them to reset
  the navigation error. No DVL bottom track in mid-water: the seabed is far below DVL range.
author: Seahelm (after Fenucci et al. 2024, Sec. 5.2)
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
  - check: {max_depth: {limit: 1600 m, hysteresis: 20 m}}
    action: abort
    debounce: 10 s
  - check: {depth_sensor: {stale_after: 5 s, max_jump: 50 m}}
    action: emergency
  - check: {navigation: {allowed: [ins, dead_reckoning_dvl, dead_reckoning_model]}}
    action: warn
    debounce: 30 s
  - check: {leak: {}}
    action: abort
  - check: {mission_timeout: {limit: 16 h}}
    action: abort
  - check:
      geofence:
        polygon:
          - {north: -2 km, east: -2 km}
          - {north: 28 km, east: -2 km}
          - {north: 28 km, east: 13 km}
          - {north: -2 km, east: 13 km}
    action: abort
    debounce: 1 min
tree:
  sequence:
    name: ALR4M130
    children:
      - profile:
          name: transect 1 (north-east)
          from: {north: 0 m, east: 0 m}
          to: {north: 10041 m, east: 10041 m}
          upper: 500 m
          lower: 1500 m
          hold: 300 s
          pitch: 30 deg
      - surface:
          name: surface for fix
          depth_tolerance: 1 m
          timeout: 2 h
      - wait_gps_fix:
          name: GPS fix
          max_age: 5 s
          timeout: 20 min
      - profile:
          name: transect 2 (north)
          to: {north: 25641 m, east: 10041 m}
          upper: 500 m
          lower: 1500 m
          hold: 300 s
          pitch: 30 deg
      - surface:
          name: surface at end
          depth_tolerance: 1 m
          timeout: 2 h
simulation:
  seabed:
    flat: {depth: 3000 m}
  max_time: 16 h
