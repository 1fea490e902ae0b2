# yaml-language-server: $schema=../schemas/vehicle.schema.json
#
# Autosub Hover AH-1, NOC (prototype). The paper gives no dimensions for AH (Sec. 2.3, Table 1
# list only its sensors and six Tecnadyne 540 thrusters): EVERY size here is an ESTIMATE of a
# 1.8 m × 0.9 m × 0.8 m open-frame hover vehicle of 0.45 m³, consistent with the thruster
# positions. Derivations: vehicles/derive.py, docs/VEHICLES.md.
name: AH-1
description: Autosub Hover — six tunnel thrusters (three vertical, one lateral at the bow, two forward).
dimensions:
  length_m: 1.8          # estimate
  diameter_m: 0.8        # estimate: frame height (width 0.9 m)
  displacement_m3: 0.45  # estimate
  depth_rating_m: 300    # estimate
water_density_kgpm3: 1025
gravity_mps2: 9.81
mass:
  mass_kg: 460.2                    # ρV = 461.2 kg less 1 kg reserve buoyancy (estimate)
  inertia_kgm2: [55.6, 148.8, 155.3]   # solid box 1.8 × 0.9 × 0.8: m(b² + c²)/12 per axis
  cg_m: [0.0, 0.0, 0.05]            # BG = 5 cm (estimate)
  cb_m: [0.0, 0.0, 0.0]
added_mass:
  # bluff frame: 0.3, 0.6, 0.8 of the displaced water in surge, sway, heave; 0.3, 0.5, 0.3 of
  # the rigid inertia in roll, pitch, yaw (estimates; no slender-body theory applies).
  diagonal: [138.4, 276.8, 369.0, 16.7, 74.4, 46.6]
damping:
  linear: [59.9, 73.7, 82.9, 127.9, 224.7, 40.4]      # T = 10 s translational, ζ = 0.5 roll/pitch, T_yaw = 5 s
  # C_D = 1.0 on each face (½ρC_D·A); rotation by strip theory over the swept faces
  quadratic: [369.0, 738.0, 830.2, 30.7, 163.1, 142.9]
effectors:
  # Tecnadyne Model 540 tunnel thrusters: ≈ 150 N at 250 rad/s, symmetric (estimate; it must
  # cover the yaw moment of the bow lateral thruster, 0.7·Y, with the forward pair at ±0.3 m
  # while strafing at 0.3 m/s against ≈ 90 N of sway drag).
  - name: vertical_bow
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.0024, dead_zone_rad_s: 5.0 }
    position_m: [0.6, 0.0, 0.0]
    direction: [0.0, 0.0, 1.0]
    input_min_rad_s: -250.0
    input_max_rad_s: 250.0
    rate_limit_rad_s2: 1000.0
    time_constant_s: 0.15
  - name: vertical_stern_port
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.0024, dead_zone_rad_s: 5.0 }
    position_m: [-0.5, -0.3, 0.0]
    direction: [0.0, 0.0, 1.0]
    input_min_rad_s: -250.0
    input_max_rad_s: 250.0
    rate_limit_rad_s2: 1000.0
    time_constant_s: 0.15
  - name: vertical_stern_starboard
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.0024, dead_zone_rad_s: 5.0 }
    position_m: [-0.5, 0.3, 0.0]
    direction: [0.0, 0.0, 1.0]
    input_min_rad_s: -250.0
    input_max_rad_s: 250.0
    rate_limit_rad_s2: 1000.0
    time_constant_s: 0.15
  - name: lateral_bow
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.0024, dead_zone_rad_s: 5.0 }
    position_m: [0.7, 0.0, 0.0]
    direction: [0.0, 1.0, 0.0]
    input_min_rad_s: -250.0
    input_max_rad_s: 250.0
    rate_limit_rad_s2: 1000.0
    time_constant_s: 0.15
  - name: forward_port
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.0024, dead_zone_rad_s: 5.0 }
    position_m: [-0.6, -0.3, 0.0]
    direction: [1.0, 0.0, 0.0]
    input_min_rad_s: -250.0
    input_max_rad_s: 250.0
    rate_limit_rad_s2: 1000.0
    time_constant_s: 0.15
  - name: forward_starboard
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.0024, dead_zone_rad_s: 5.0 }
    position_m: [-0.6, 0.3, 0.0]
    direction: [1.0, 0.0, 0.0]
    input_min_rad_s: -250.0
    input_max_rad_s: 250.0
    rate_limit_rad_s2: 1000.0
    time_constant_s: 0.15
sensors:
  depth:
    model: SPRINT-Nav Mini pressure sensor
    rate_hz: 10.0
    noise_std_m: 0.01
    latency_s: 0.02
  ahrs:
    model: Sonardyne SPRINT-Nav Mini AHRS    # Table 1
    rate_hz: 25.0
    attitude_noise_std_deg: 0.02
    heading_noise_std_deg: 0.1
    rate_noise_std_deg_s: 0.02
    latency_s: 0.02
  dvl:
    model: Sonardyne SPRINT-Nav Mini DVL
    rate_hz: 5.0
    max_range_m: 50.0
    min_range_m: 0.3
    velocity_noise_std_m_s: 0.005
    altitude_noise_std_m: 0.02
    latency_s: 0.05
  ins:
    model: Sonardyne SPRINT-Nav Mini         # Table 1 / Sec. 2.3
    rate_hz: 25.0
    position_noise_std_m: 0.05
    position_random_walk_m_sqrt_s: 0.01
    velocity_noise_std_m_s: 0.005
    attitude_noise_std_deg: 0.02
    heading_noise_std_deg: 0.1
    rate_noise_std_deg_s: 0.02
    latency_s: 0.02
  gps:
    model: uBLOX M8                          # Table 1
    rate_hz: 1.0
    acquisition_time_s: 30.0
    max_depth_m: 0.3
    noise_std_m: 2.5
    latency_s: 0.2
  actuator_health:                           # the drivers' own fault flags (Sec. 4.5)
    delay_s: 1.0
navigation:
  complementary_gain: 0.9
  sensor_timeout_s: 1.0
e_dof: ["X", "Y", "Z", "K", "M", "N"]   # all six (Sec. 5.3)
guidance:
  frontal:
    plugin: seahelm.guidance.roll_passthrough      # roll demand 0 (Sec. 5.3)
  vertical:
    plugin: seahelm.guidance.hover_depth
    params: { kp: 0.3 }
  horizontal:
    plugin: seahelm.guidance.track_following_strafe
    params: { look_ahead_m: 5.0, integral_gain_per_s: 0.0, integral_limit_m: 5.0 }  # look-ahead 5 m (Sec. 5.3)
regulators:
  velocity:
    plugin: seahelm.regulator.velocity_pid
    # diagonal (Sec. 5.3). error_filter_s: a 0.5 s low-pass on the velocity error keeps the
    # INS noise that the hold and depth loops pass on (±0.015 m/s) from stepping the thrusters
    # every tick; the loop itself has a time constant of (m + X_u̇)/K_p ≈ 1.5 s.
    params: { kp: [400.0, 600.0, 700.0], ki: [20.0, 30.0, 40.0], kd: [0.0, 0.0, 0.0], integral_limit_m: [5.0, 5.0, 5.0], error_filter_s: 0.5 }
  orientation:
    plugin: seahelm.regulator.orientation_pid
    params: { kp: [150.0, 300.0, 200.0], ki: [5.0, 10.0, 5.0], kd: [30.0, 60.0, 60.0], integral_limit_rad_s: [0.2, 0.2, 0.3] }  # diagonal (Sec. 5.3)
allocation:
  plugin: seahelm.allocation.pseudo_inverse
avoidance:
  - plugin: seahelm.avoidance.min_altitude
emergency:
  description: horizontal thrusters off, vertical thrusters full up (negative z); then positive buoyancy
  actuators:
    - { effector: forward_port, command_rad_s: 0.0 }
    - { effector: forward_starboard, command_rad_s: 0.0 }
    - { effector: lateral_bow, command_rad_s: 0.0 }
    - { effector: vertical_bow, command_rad_s: -250.0 }
    - { effector: vertical_stern_port, command_rad_s: -250.0 }
    - { effector: vertical_stern_starboard, command_rad_s: -250.0 }
