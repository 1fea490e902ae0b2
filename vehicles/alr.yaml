# yaml-language-server: $schema=../schemas/vehicle.schema.json
#
# Autosub Long Range (ALR), NOC. Dimensions from Fenucci et al. (2024) Sec. 2.2 / Table 1;
# every other number is DERIVED (vehicles/derive.py; formulas in docs/VEHICLES.md) or, where
# marked "estimate", chosen as a plausible value for a vehicle of this class.
name: ALR
description: Autosub Long Range — one stern propeller, a rudder, jointly actuated sternplanes.
dimensions:
  length_m: 3.6          # paper Sec. 2.2
  diameter_m: 0.9        # paper Sec. 2.2
  displacement_m3: 1.2   # paper Sec. 2.2
  depth_rating_m: 6000   # paper Sec. 2.2 (three of the six are 1500 m rated)
water_density_kgpm3: 1025
gravity_mps2: 9.81
mass:
  # ρ·V = 1230 kg displaced; trimmed 4 kg (≈ 39 N) positively buoyant so it surfaces when
  # the propeller stops (estimate of a typical trim).
  mass_kg: 1226.0
  # solid cylinder of mass m, R = 0.45 m, L = 3.6 m: Ix = m R²/2, Iy = Iz = m (3R² + L²)/12
  inertia_kgm2: [124.1, 1386.1, 1386.1]
  # CG 4 cm below CB (estimate): righting moment B·BG = 483 N·m/rad, roll period 3.6 s.
  # CG 3 mm aft of the CB (estimate): the constant nose-up moment
  # B·x_BG·cos θ = 12066 N × 0.003 m = 36 N·m (31 N·m at ±30°) that Sec. 5.2 blames for ALR's
  # asymmetric pitch error, "aiding/contrasting the control action on the ascents/descents".
  # The paper names hydrodynamic effects; this longitudinal trim offset is their simplest
  # equivalent here, on top of what the simulated hull already gives (the 39 N reserve
  # buoyancy is carried by hull and fin lift at an incidence, whose Munk moment is nose-up
  # in both climbs and dives). A 3 mm trim error is well inside what ballasting achieves.
  cg_m: [-0.003, 0.0, 0.04]
  cb_m: [0.0, 0.0, 0.0]
added_mass:
  # Prolate spheroid a = 1.8, b = 0.45 (L/D = 4): Lamb k1 = 0.0816, k2 = 0.8598, k' = 0.6079
  # applied to the displaced water ρV (and its inertia); roll 0.3·Ix for the fins.
  diagonal: [100.3, 1057.5, 1057.5, 37.2, 845.4, 845.4]
damping:
  # linear: low-speed damping from time constants T = 100 s (surge), 20 s (sway, heave),
  # 5 s (yaw) and damping ratios ζ = 0.3 (roll), 0.8 (pitch): D = M/T, 2ζωM.
  linear: [13.3, 114.2, 114.2, 167.4, 1660.5, 446.3]
  # quadratic surge: X_uu = ½ρ·C_D·πR² with C_D = 0.2 (streamlined hull, estimate); sway,
  # heave, pitch and yaw come from the hull cross-flow drag below; roll 50 N·m·s² (estimate).
  quadratic: [65.21, 0.0, 0.0, 50.0, 0.0, 0.0]
hull:
  lift_area_m2: 2.268               # S = 0.7·L·D (Fossen 2021, Sec. 8.4.2)
  lift_slope_per_rad: 0.557         # C_Lα = π·AR/(1 + √(1 + (AR/2)²)), AR = D²/S = 0.357
  cross_flow_drag_coefficient: 1.1  # circular cylinder, subcritical Re (Hoerner)
  fixed_fins:
    # "a fixed vertical fin which houses secondary relocation beacons" (Sec. 2.2): upper aft,
    # area and lift slope are estimates
    - name: vertical_fin
      position_m: [-1.6, 0.0, -0.35]
      normal: [0.0, 1.0, 0.0]
      area_m2: 0.12
      lift_slope_per_rad: 3.0
effectors:
  - name: propeller
    model: seahelm.effector.thruster
    params:
      thrust_coefficient_n_s2: 0.1   # f = k|n|n: 90 N at 30 rad/s → 1.08 m/s (estimate)
      dead_zone_rad_s: 0.0
    position_m: [-1.8, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    input_min_rad_s: -40.0
    input_max_rad_s: 40.0
    rate_limit_rad_s2: 10.0
    time_constant_s: 0.5
  - name: rudder
    # Force +y at the stern: positive deflection pushes the stern to starboard, so the yaw
    # moment r × f̄ = −1.7·f is NEGATIVE (the bow turns to port).
    model: seahelm.effector.control_surface
    params:
      area_m2: 0.12             # estimate
      lift_slope_per_rad: 3.0   # low-aspect-ratio fin with hull interference (estimate)
      min_speed_m_s: 0.2
    position_m: [-1.7, 0.0, 0.0]
    direction: [0.0, 1.0, 0.0]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 10.0
    time_constant_s: 0.2
  - name: sternplanes
    # Both planes on one shaft (jointly actuated): area is the pair's. Force +z at the stern
    # gives pitch moment −x·f = +1.7·f: positive deflection is nose UP (rise).
    model: seahelm.effector.control_surface
    params:
      # 0.36 m² for the pair (estimate; formerly 0.24): enough authority to hold the
      # paper's ±30° profiling pitch at 1 m/s against B·BG·sin 30° = 241 N·m and the nose-up
      # trim. With 0.24 m² a 30° dive saturated the planes at 20° and settled at −27.5°.
      area_m2: 0.36
      lift_slope_per_rad: 3.0
      min_speed_m_s: 0.2
    position_m: [-1.7, 0.0, 0.0]
    direction: [0.0, 0.0, 1.0]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 10.0
    time_constant_s: 0.2
sensors:
  depth:
    model: Sea-Bird SBE 52-MP CTD pressure   # Table 1
    rate_hz: 1.0
    noise_std_m: 0.05
    bias_m: 0.0
    latency_s: 0.1
  ahrs:
    model: PNI TCM XB compass                # Table 1 (MEMS, Sec. 2.2)
    rate_hz: 10.0
    attitude_noise_std_deg: 0.2
    heading_noise_std_deg: 0.5
    heading_bias_deg: 0.3
    rate_noise_std_deg_s: 0.05
    latency_s: 0.05
  dvl:
    model: Teledyne RDI Workhorse 300 kHz    # Table 1 / Sec. 2.2
    rate_hz: 1.0
    max_range_m: 200.0
    min_range_m: 1.0
    velocity_noise_std_m_s: 0.01
    velocity_bias_m_s: [0.002, 0.0, 0.0]
    altitude_noise_std_m: 0.1
    latency_s: 0.1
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
  sensor_timeout_s: 3.0
e_dof: ["X", "M", "N"]        # quoted: YAML 1.1 readers take bare Y and N for booleans; fx, my, mz (Sec. 4.5, ALR rudder/sternplanes)
guidance:
  frontal:
    plugin: seahelm.guidance.frontal_disabled
  vertical:
    plugin: seahelm.guidance.flight_depth
    params: { kp: 0.05, ti_s: 0.0, td_s: 0.0 }
  horizontal:
    plugin: seahelm.guidance.track_following
    # k_ICT of (9): 0.002 1/s takes a 0.4 m/s cross current's offset off a 5 km track dived
    # from the surface to under 0.2 m RMS over its last 2 km (0.001 left 1.4 m there;
    # tests/tests/closed_loop.rs, tests/scenarios/alr-cross-current.yaml).
    params: { look_ahead_m: 50.0, integral_gain_per_s: 0.002, integral_limit_m: 50.0 }
    fallback: seahelm.guidance.integral_los   # takes over if track following faults
regulators:
  velocity:
    plugin: seahelm.regulator.velocity_pid
    # surge PI only; sway and heave inactive (no effector in E_DOF)
    params: { kp: [200.0, 0.0, 0.0], ki: [10.0, 0.0, 0.0], kd: [0.0, 0.0, 0.0], integral_limit_m: [20.0, 0.0, 0.0] }
  orientation:
    plugin: seahelm.regulator.orientation_pid
    # roll disabled; pitch PI with Ti = 125 s (Sec. 5.2): ki = kp/Ti = 1200/125 = 9.6;
    # heading P only (Sec. 5.2). kp (not in the paper) is 1200 N·m/rad rather than 600: with
    # the integral now able to hold the dive's ≈ 300 N·m, the depth overshoot when levelling
    # off is about that integral over (kp + B·BG)·k_depth, 3.7 m at 600, 1.3 m at 1200
    # (tests/scenarios/alr-dive-500.yaml holds 500 m within 2 m).
    # Anti-windup: the moment demand saturates at the planes' authority at the
    # 1 m/s cruise speed, h(u_max)·lever arm with h = ½ρU²·A·C_Lδ·δ_max (seahelm_gnc::effector):
    #   pitch: ½·1025·1.0²·0.36·3.0·0.3491 rad = 193.2 N × 1.7 m = 328.5 N·m
    #   yaw:   ½·1025·1.0²·0.12·3.0·0.3491 rad =  64.4 N × 1.7 m = 109.5 N·m
    # and the pitch integral is held while that saturation is being driven further
    # (conditional integration). ∫θ̃ is clamped at 328.5/9.6 = 34.2 rad·s, so the integral
    # term alone can still reach the full authority. The paper default is
    # `integral_limit_rad_s: [0.0, 0.3, 0.0], anti_windup: clamp` and no output limit.
    params: { kp: [0.0, 1200.0, 300.0], ki: [0.0, 9.6, 0.0], kd: [0.0, 0.0, 0.0], integral_limit_rad_s: [0.0, 34.2, 0.0], output_limit_nm: [0.0, 328.5, 109.5], anti_windup: conditional, decoupled: true }
allocation:
  plugin: seahelm.allocation.pseudo_inverse
avoidance:
  - plugin: seahelm.avoidance.min_altitude
emergency:
  description: propeller off, sternplanes full rise, rudder centred; positive buoyancy surfaces the vehicle
  actuators:
    - { effector: propeller, command_rad_s: 0.0 }
    - { effector: rudder, command_deg: 0.0 }
    - { effector: sternplanes, command_deg: 20.0 }
