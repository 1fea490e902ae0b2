# yaml-language-server: $schema=../schemas/vehicle.schema.json
#
# Autosub5, NOC. Dimensions from Fenucci et al. (2024) Sec. 2.1 / Table 1; other numbers
# DERIVED (vehicles/derive.py, docs/VEHICLES.md) or marked "estimate".
name: Autosub5
description: Autosub5 — two counter-rotating stern propellers, four independent X planes.
dimensions:
  length_m: 5.5          # paper Sec. 2.1
  diameter_m: 0.9        # paper Sec. 2.1
  displacement_m3: 2.5   # paper Sec. 2.1
  depth_rating_m: 6000   # paper Sec. 2.1 (2000 m or 6000 m)
water_density_kgpm3: 1025
gravity_mps2: 9.81
mass:
  mass_kg: 2554.5                   # ρV = 2562.5 kg less 8 kg reserve buoyancy (estimate)
  inertia_kgm2: [258.6, 6568.8, 6568.8]   # solid cylinder R = 0.45, L = 5.5
  cg_m: [0.0, 0.0, 0.05]            # BG = 5 cm (estimate)
  cb_m: [0.0, 0.0, 0.0]
added_mass:
  # prolate spheroid L/D = 6.1: Lamb k1 = 0.0440, k2 = 0.9192, k' = 0.7680 on ρV
  diagonal: [112.7, 2355.4, 2355.4, 77.6, 5060.6, 5060.6]
damping:
  linear: [26.7, 245.5, 245.5, 390.1, 6117.2, 2325.9]  # T = 100/20/20 s, ζ = 0.3/0.8, T_yaw = 5 s
  quadratic: [81.51, 0.0, 0.0, 80.0, 0.0, 0.0]         # C_D = 0.25 (sensor fairings, estimate)
hull:
  lift_area_m2: 3.465               # 0.7·L·D
  lift_slope_per_rad: 0.366         # AR = D²/S = 0.234
  cross_flow_drag_coefficient: 1.1
effectors:
  # Two counter-rotating propellers (their torques cancel; the model carries thrust only).
  - name: propeller_port
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.05, dead_zone_rad_s: 0.0 }   # estimate: 64 N each at 1.1 m/s
    position_m: [-2.75, -0.25, 0.0]
    direction: [1.0, 0.0, 0.0]
    input_min_rad_s: -50.0
    input_max_rad_s: 50.0
    rate_limit_rad_s2: 10.0
    time_constant_s: 0.5
  - name: propeller_starboard
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.05, dead_zone_rad_s: 0.0 }
    position_m: [-2.75, 0.25, 0.0]
    direction: [1.0, 0.0, 0.0]
    input_min_rad_s: -50.0
    input_max_rad_s: 50.0
    rate_limit_rad_s2: 10.0
    time_constant_s: 0.5
  # X planes at x = −2.6 m, radius 0.6 m, angle a in the (y, z) plane from +y towards +z:
  # position [−2.6, 0.6 cos a, 0.6 sin a], direction [0, −sin a, cos a].
  - name: plane_a_minus45        # upper starboard
    model: seahelm.effector.control_surface
    params: { area_m2: 0.15, lift_slope_per_rad: 3.0, min_speed_m_s: 0.2 }
    position_m: [-2.6, 0.4242640687119285, -0.4242640687119285]
    direction: [0.0, 0.7071067811865476, 0.7071067811865476]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 15.0
    time_constant_s: 0.2
  - name: plane_a_45             # lower starboard
    model: seahelm.effector.control_surface
    params: { area_m2: 0.15, lift_slope_per_rad: 3.0, min_speed_m_s: 0.2 }
    position_m: [-2.6, 0.4242640687119285, 0.4242640687119285]
    direction: [0.0, -0.7071067811865476, 0.7071067811865476]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 15.0
    time_constant_s: 0.2
  - name: plane_a_135            # lower port
    model: seahelm.effector.control_surface
    params: { area_m2: 0.15, lift_slope_per_rad: 3.0, min_speed_m_s: 0.2 }
    position_m: [-2.6, -0.4242640687119285, 0.4242640687119285]
    direction: [0.0, -0.7071067811865476, -0.7071067811865476]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 15.0
    time_constant_s: 0.2
  - name: plane_a_225            # upper port
    model: seahelm.effector.control_surface
    params: { area_m2: 0.15, lift_slope_per_rad: 3.0, min_speed_m_s: 0.2 }
    position_m: [-2.6, -0.4242640687119285, -0.4242640687119285]
    direction: [0.0, 0.7071067811865476, -0.7071067811865476]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 15.0
    time_constant_s: 0.2
sensors:
  depth:
    model: Sea-Bird SBE 9+ CTD pressure      # Table 1
    rate_hz: 4.0
    noise_std_m: 0.02
    latency_s: 0.05
  ahrs:
    model: Sonardyne SPRINT-Nav 700 AHRS     # Table 1
    rate_hz: 25.0
    attitude_noise_std_deg: 0.01
    heading_noise_std_deg: 0.04
    rate_noise_std_deg_s: 0.01
    latency_s: 0.02
  dvl:
    model: Sonardyne SPRINT-Nav 700 DVL      # the INS's own DVL (Sec. 2.1)
    rate_hz: 5.0
    max_range_m: 175.0
    min_range_m: 0.5
    velocity_noise_std_m_s: 0.005
    altitude_noise_std_m: 0.05
    latency_s: 0.05
  ins:
    model: Sonardyne SPRINT-Nav 700          # Table 1: DVL-aided INS
    rate_hz: 25.0
    position_noise_std_m: 0.1
    position_random_walk_m_sqrt_s: 0.02      # ≈ 1.2 m after 1 h (0.1 % of 1.1 m/s·1 h is 4 m)
    velocity_noise_std_m_s: 0.005
    attitude_noise_std_deg: 0.01
    heading_noise_std_deg: 0.04
    rate_noise_std_deg_s: 0.01
    latency_s: 0.02
  gps:
    model: uBLOX M8                          # Table 1
    rate_hz: 1.0
    acquisition_time_s: 30.0
    max_depth_m: 0.3
    noise_std_m: 2.5
    latency_s: 0.2
  usbl:
    model: Sonardyne 6G modem, ship USBL fixes   # Sec. 2.1 (when a support vessel is present)
    period_s: 60.0
    noise_std_m: 1.0
    range_noise_fraction: 0.005
    latency_s: 2.0
  actuator_feedback:                         # shaft encoders, plane potentiometers (estimate)
    surface_noise_std_deg: 0.1
    thruster_noise_std_rad_s: 0.2
  actuator_health:                           # the drivers' own fault flags (Sec. 4.5)
    delay_s: 1.0
navigation:
  complementary_gain: 0.9
  sensor_timeout_s: 2.0
e_dof: ["X", "M", "N"]        # quoted: YAML 1.1 readers take bare Y and N for booleans; (23)
guidance:
  frontal:
    plugin: seahelm.guidance.frontal_disabled      # roll left free (Sec. 5.1)
  vertical:
    plugin: seahelm.guidance.flight_depth
    # depth PID, Ti = 135 s, Td = 0.74 s (Sec. 5.1); pitch demand limited to ±15°
    params: { kp: 0.05, ti_s: 135.0, td_s: 0.74 }
  horizontal:
    plugin: seahelm.guidance.track_following
    params: { look_ahead_m: 50.0, integral_gain_per_s: 0.0, integral_limit_m: 50.0 }   # look-ahead 50 m (Sec. 5.1); ICT off in AS5M062
    fallback: seahelm.guidance.integral_los   # takes over if track following faults
regulators:
  velocity:
    plugin: seahelm.regulator.velocity_pid
    params: { kp: [300.0, 0.0, 0.0], ki: [15.0, 0.0, 0.0], kd: [0.0, 0.0, 0.0], integral_limit_m: [20.0, 0.0, 0.0] }   # surge PI; sway, heave inactive (Sec. 5.1)
  orientation:
    plugin: seahelm.regulator.orientation_pid
    params: { kp: [0.0, 2000.0, 1200.0], ki: [0.0, 20.0, 5.0], kd: [0.0, 0.0, 0.0], integral_limit_rad_s: [0.0, 0.3, 0.3] }  # diagonal PI, roll disabled (Sec. 5.1)
allocation:
  plugin: seahelm.allocation.pseudo_inverse
avoidance:
  - plugin: seahelm.avoidance.min_altitude
fault_detection:             # executive-side FDI (docs/VEHICLES.md)
  enabled: true
  compensate_stuck: true     # a stuck plane's wrench is subtracted from the demand
  threshold_fraction: 0.05   # of the input range: 2° for the planes, 5 rad/s for the propellers
  debounce_s: 1.0
emergency:
  description: propellers off, all planes to full rise (positive pitch moment); positive buoyancy surfaces it
  actuators:
    - { effector: propeller_port, command_rad_s: 0.0 }
    - { effector: propeller_starboard, command_rad_s: 0.0 }
    # pitch moment of plane a is −x·f_z = 2.6·cos a per newton: rise is +δ for a = ±45°, −δ for 135°, 225°
    - { effector: plane_a_minus45, command_deg: 20.0 }
    - { effector: plane_a_45, command_deg: 20.0 }
    - { effector: plane_a_135, command_deg: -20.0 }
    - { effector: plane_a_225, command_deg: -20.0 }
