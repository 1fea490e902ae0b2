# yaml-language-server: $schema=../../schemas/mission.schema.json
# Closed-loop test: ALR dead reckons on its model (no bottom lock in mid-water) along a track in
# a cross current it cannot see, then ends on a `surface` that stays up for a GPS fix.
name: ALR-SURFACE-FIX
vehicle: alr
origin: {lat: 48.0, lon: -10.0}
defaults:
  speed: 1.0 m/s
  depth: 200 m
  depth_tolerance: 5 m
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
    name: transect and surface
    children:
      - track: {name: transect, from: {north: 0 m, east: 0 m}, to: {north: 3000 m, east: 0 m}, timeout: 2 h}
      - surface: {name: surface at end, depth_tolerance: 1 m, timeout: 1 h}
simulation:
  current:
    constant: {speed: 0.2 m/s, towards: 90 deg}
  seabed:
    flat: {depth: 3000 m}
  max_time: 4 h
