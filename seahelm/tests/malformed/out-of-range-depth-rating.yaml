# expect: rating
name: base
vehicle: autosub5
origin: {lat: 50.0, lon: -7.0}
defaults:
  speed: 1.1 m/s
  depth: 30 m
  depth_tolerance: 5 m
  acceptance_radius: 50 m
  pitch_min: -15 deg
  pitch_max: 15 deg
  modes:
    frontal: frontal_disabled
    vertical: flight_depth
    horizontal: track_following
health:
  - check: {max_depth: {limit: 150 m}}
    action: abort
tree:
  sequence:
    children:
      - track: {to: {north: 500 m, east: 0 m}, depth: 6500 m}
      - track: {to: {north: 500 m, east: 500 m}, depth: 0 m}
