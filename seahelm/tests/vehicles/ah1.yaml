# Test stand-in for the real vehicles/ah1.yaml: only what `seahelm check` reads today.
name: ah1
depth_rating_m: 300
effectors:
  - {name: surge_port, direction: [1, 0, 0]}
  - {name: surge_starboard, direction: [1, 0, 0]}
  - {name: sway_fwd, direction: [0, 1, 0]}
  - {name: sway_aft, direction: [0, 1, 0]}
  - {name: heave_fwd_port, direction: [0, 0, 1]}
  - {name: heave_fwd_starboard, direction: [0, 0, 1]}
  - {name: heave_aft_port, direction: [0, 0, 1]}
  - {name: heave_aft_starboard, direction: [0, 0, 1]}
