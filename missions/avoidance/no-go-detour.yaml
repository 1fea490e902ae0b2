# yaml-language-server: $schema=../../schemas/mission.schema.json
# Deliberative avoidance end to end (paper Sec. 4.2): Autosub5 on a 2 km
# track due north at 30 m whose straight line crosses a no-go zone (a charted wreck field).
# The reactive strategy seahelm.avoidance.no_go_zones signals Failure once the zone, inflated
# by 30 m, is within its 300 m look-ahead; the deliberative strategy
# seahelm.avoidance.visibility_graph then proposes the shortest path around the zone
# inflated by 60 m; the helm accepts it (on_recommendation: accept), flies the detour and
# resumes the track. A 0.2 m/s current setting west pushes the vehicle towards the zone on
# the detour's east side (no integral term (9): it drifts a few metres off each leg), which
# the 30 m between the two margins absorbs. Expected outcome: completed, never inside the
# zone (51 m at the closest, in the test's run).
# Switch avoidance off (the comparison row) with `strategies: []`: the zones are still
# declared, but no strategy acts on them, and the vehicle flies straight through.
name: NO-GO-DETOUR
description: >
  A 2 km northbound track at 30 m through a 250 m × 200 m no-go zone; the vehicle detours
  round it on the recommendation of the visibility-graph planner and completes.
author: Seahelm (after Fenucci et al. 2024, Sec. 4.2)
vehicle: autosub5
origin: {lat: 50.0, lon: -7.0}
defaults:
  speed: 1.1 m/s
  depth: 30 m
  depth_tolerance: 5 m
  acceptance_radius: 20 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  look_ahead: 50 m
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
avoidance:
  on_recommendation: accept
  no_go_zones:
    - name: wreck field
      polygon:
        - {north: 900 m, east: -150 m}
        - {north: 900 m, east: 100 m}
        - {north: 1050 m, east: 60 m}
        - {north: 1100 m, east: -120 m}
  strategies:
    - plugin: seahelm.avoidance.no_go_zones
      params: {look_ahead_m: 300, margin_m: 30}
    - plugin: seahelm.avoidance.visibility_graph
      params: {margin_m: 60}
health:
  - check: {max_depth: {limit: 100 m}}
    action: abort
  - check: {mission_timeout: {limit: 2 h}}
    action: abort
tree:
  sequence:
    name: no-go detour
    children:
      - track: {name: northbound, from: {north: 0 m, east: 0 m}, to: {north: 2000 m, east: 0 m}, timeout: 1 h}
      - track: {name: surface, to: {north: 2100 m, east: 0 m}, depth: 0 m, pitch_min: 0 deg}
simulation:
  current:
    constant: {speed: 0.2 m/s, towards: 270 deg}
  seabed:
    flat: {depth: 200 m}
  max_time: 2 h
