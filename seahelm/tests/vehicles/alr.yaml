# Test stand-in for the real vehicles/alr.yaml: only what `seahelm check` reads today.
name: alr
depth_rating_m: 6000
effectors:
  - {name: propeller, direction: [1, 0, 0]}
  - {name: sternplanes, direction: [0, 0, 1]}
  - {name: rudder, direction: [0, 0, 1]}
