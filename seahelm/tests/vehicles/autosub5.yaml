# Test stand-in for the real vehicles/autosub5.yaml: only what `seahelm check` reads today.
name: autosub5
depth_rating_m: 1500
effectors:
  - {name: propeller_port, direction: [1, 0, 0]}
  - {name: propeller_starboard, direction: [1, 0, 0]}
  - {name: plane_top, direction: [0, 0, 1]}
  - {name: plane_bottom, direction: [0, 0, 1]}
  - {name: plane_port, direction: [0, 0.0, 1]}
  - {name: plane_starboard, direction: [0, 0.0, 1]}
