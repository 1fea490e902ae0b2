# expect: a polygon needs at least 3 vertices, not 2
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
avoidance:
  no_go_zones:
    - name: wreck
      polygon: [{north: 0 m, east: 0 m}, {north: 100 m, east: 0 m}]
tree:
  track: {to: {north: 500 m, east: 500 m}}
