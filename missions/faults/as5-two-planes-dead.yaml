# yaml-language-server: $schema=../../schemas/mission.schema.json
# Fault scenario: AS5M062 with both lower planes (effectors 3 and 4) dead from
# t = 10 min, on the first survey leg, at about neutral: no residual can see them until they are
# commanded away from neutral, but their drivers report them within a second.
# Expected outcome: completed (the allocation rebuilds T without them, Sec. 4.5).
name: AS5-TWO-PLANES-DEAD
description: >
  An initial diving track to the first point of a five-leg lawnmower (legs about 1.6 km,
  200 m apart) flown at 50 m altitude through the minimum-altitude constraint (6), then two
  legs back to a recovery waypoint at the surface.
author: Seahelm (after Fenucci et al. 2024, Sec. 5.1)
vehicle: autosub5
origin: {lat: 50.1667, lon: -7.0833}
defaults:
  speed: 1.1 m/s
  # Deeper than the seabed everywhere: the depth demand is saturated by (6) to follow
  # the terrain at min_altitude.
  depth: 200 m
  min_altitude: 50 m
  depth_tolerance: 5 m
  acceptance_radius: 50 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  look_ahead: 50 m
  integral_cross_track: false
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
health:
  - name: lost planes
    check: {actuators: {indices: [2, 3, 4, 5]}}
    action: warn
  - check: {max_depth: {limit: 150 m, hysteresis: 5 m}}
    action: abort
    debounce: 5 s
  - check: {min_altitude: {limit: 20 m, hysteresis: 5 m}}
    action: warn
    debounce: 10 s
    escalate_after: 2 min
  - check: {depth_sensor: {stale_after: 5 s, max_jump: 20 m}}
    action: emergency
  - check: {leak: {}}
    action: abort
  - check: {mission_timeout: {limit: 4 h}}
    action: abort
  - check:
      geofence:
        polygon:
          - {north: -1000 m, east: -1000 m}
          - {north: 3500 m, east: -1000 m}
          - {north: 3500 m, east: 2500 m}
          - {north: -1000 m, east: 2500 m}
    action: abort
    debounce: 30 s
tree:
  sequence:
    name: AS5M062
    children:
      - track:
          name: dive to survey start
          to: {north: 300 m, east: 0 m}
      - lawnmower:
          name: survey
          start: {north: 300 m, east: 0 m}
          legs: 5
          length: 1.6 km
          spacing: 200 m
          leg_heading: 0 deg
          side: starboard
      - track:
          name: return leg
          to: {north: 1900 m, east: 1200 m}
          min_altitude: 50 m
      - track:
          name: surface at recovery
          to: {north: 2000 m, east: 1300 m}
          depth: 0 m
          min_altitude: 0 m
          pitch_min: 0 deg
      - wait_gps_fix:
          name: recovery fix
          timeout: 10 min
simulation:
  current:
    constant: {speed: 0.3 m/s, towards: 180 deg}
  seabed:
    slope: {depth: 80 m, gradient: 0.02, downhill: 0 deg}
  faults:
    - {at: 10 min, fault: {actuator_dead: {index: 3}}}
    - {at: 10 min, fault: {actuator_dead: {index: 4}}}
  max_time: 4 h
