# yaml-language-server: $schema=../schemas/vehicle.schema.json
#
# REMUS 100, as published by T. I. Fossen in the MSS toolbox, remus100.m (revision
# 2024-06-23, after the 2024-02-13 "Calibration of the model parameters";
# github.com/cybergalactic/MSS), which cites
# Fossen (2021) "Handbook of Marine Craft Hydrodynamics and Motion Control", 2nd ed., Sec. 8.4.2,
# and Allen, Vorus & Prestero (2000). Numbers are transcribed or recomputed from that model's
# formulas with vehicles/derive.py; "[MSS]" marks a number taken as published.
#
# Differences from the MSS model:
#  - propeller: f = k|n|n with k fitted to MSS's K_T at its maximum advance ratio
#    (K_T = 0.1798 at J = 0.6632, thrust deduction t = 0.1): k = (1 − t)·ρ·D⁴·K_T/(2π)²;
#    the MSS advance-ratio term and the propeller roll torque are not modelled;
#  - MSS zeroes the Munk moments of C_A; Seahelm keeps the full C_A(ν_r) and cancels them
#    with the moment of the hull lift (hull.lift_centre_x_m);
#  - Seahelm's fins also lift on their local flow (incidence), MSS's only on δ, and its hull
#    lift acts in the horizontal plane too (MSS: vertical only);
#  - fin drag (X_r, X_s ∝ δ²) is not modelled.
# tools/remus100_reference/ holds an independent implementation of the MSS model, and
# tests/tests/remus100_fossen.rs compares the two (docs/VEHICLES.md).
name: REMUS100
description: REMUS 100 after Fossen's MSS remus100.m — tail rudder, stern planes, one propeller.
dimensions:
  length_m: 1.6           # [MSS] L_auv
  diameter_m: 0.19        # [MSS] D_auv
  displacement_m3: 0.030243   # spheroid 4/3·π·a·b², a = 0.8, b = 0.095 (MSS: B = W)
  depth_rating_m: 100
water_density_kgpm3: 1026      # [MSS] rho
gravity_mps2: 9.81
mass:
  mass_kg: 31.029               # MSS spheroid.m: m = 4/3·π·ρ·a·b² (the header's 31.9 kg is the real vehicle)
  inertia_kgm2: [0.1120, 4.0278, 4.0278]   # spheroid: Ix = 2/5·m·b², Iy = Iz = 1/5·m·(a² + b²)
  cg_m: [0.0, 0.0, 0.02]        # [MSS] r_bg
  cb_m: [0.0, 0.0, 0.0]         # [MSS] r_bb
added_mass:
  # [MSS] imlay61.m: Lamb's k-factors of the spheroid a = 0.8, b = 0.095 on m; roll A44 = r44·Ix, r44 = 0.3
  diagonal: [0.8389, 29.4376, 29.4376, 0.0336, 3.4262, 3.4262]
damping:
  # [MSS] Dmtrx with T1 = T2 = 20 s, ζ4 = 0.3, ζ5 = 0.8, T6 = 1 s (heave uses T2 as in Dmtrx)
  linear: [1.5934, 3.0234, 3.0234, 0.5649, 10.7783, 7.4540]
  # surge: ½·ρ·Cd·π·b², Cd = 0.42 [MSS] (equals ½ρ·CD_0·S of forceLiftDrag at α = 0)
  quadratic: [6.1089, 0.0, 0.0, 0.0, 0.0, 0.0]
  centre_m: [0.0, 0.0, -0.02]       # the hull's axis (CO), where MSS applies drag and thrust
  linear_fade_per_mps: [3.0, 3.0, 0.0, 0.0, 0.0, 0.0]   # [MSS] D11, D22 · exp(−3·U_r)
hull:
  lift_area_m2: 0.2128              # [MSS] S = 0.7·L·D
  lift_slope_per_rad: 0.2660        # MSS coeffLiftDrag: π·AR/(1 + √(1 + (AR/2)²)), AR = D²/S
  cross_flow_drag_coefficient: 1.2  # MSS crossFlowDrag: Hoerner's 2-D coefficient at B/(2T) = 0.5
  # the lift's moment cancels the Munk moment, as MSS assumes when it drops it:
  # x = −(Z_ẇ − X_u̇)/(½ρ·S·C_Lα) = −(29.4376 − 0.8389)/29.038
  lift_centre_x_m: -0.985
effectors:
  - name: propeller
    model: seahelm.effector.thruster
    params: { thrust_coefficient_n_s2: 0.001616, dead_zone_rad_s: 0.0 }   # see header
    position_m: [-0.8, 0.0, -0.02]  # at the tail on the CO axis (CG is 2 cm below the CO)
    direction: [1.0, 0.0, 0.0]
    input_min_rad_s: -159.7         # [MSS] n_max = 1525 rpm
    input_max_rad_s: 159.7
    rate_limit_rad_s2: 100.0        # not in MSS (instantaneous there)
    time_constant_s: 0.0
  - name: rudder
    # MSS: Y_r = −½ρU²·A_r·CL_δr·δ_r, N = x_r·Y_r: positive δ_r pushes the tail to PORT, so
    # the direction is −y, and a positive δ_r gives a positive (starboard) yaw moment.
    model: seahelm.effector.control_surface
    params: { area_m2: 0.0133, lift_slope_per_rad: 0.5, min_speed_m_s: 0.2 }   # [MSS] A_r = 2·0.00665, CL_δr = 0.5
    position_m: [-0.8, 0.0, -0.02]  # [MSS] x_r = −a
    direction: [0.0, -1.0, 0.0]
    input_min_deg: -20.0            # [MSS] max_ui
    input_max_deg: 20.0
    rate_limit_deg_s: 30.0          # not in MSS
    time_constant_s: 0.0
  - name: stern_planes
    # MSS: Z_s = −½ρU²·A_s·CL_δs·δ_s, M = −x_s·Z_s: positive δ_s pushes the tail up and
    # pitches the nose DOWN; direction −z.
    model: seahelm.effector.control_surface
    params: { area_m2: 0.0133, lift_slope_per_rad: 0.7, min_speed_m_s: 0.2 }   # [MSS] A_s, CL_δs = 0.7
    position_m: [-0.8, 0.0, -0.02]
    direction: [0.0, 0.0, -1.0]
    input_min_deg: -20.0
    input_max_deg: 20.0
    rate_limit_deg_s: 30.0
    time_constant_s: 0.0
sensors:   # not part of the MSS model: a plausible REMUS 100 fit (estimates)
  depth: { model: pressure, rate_hz: 5.0, noise_std_m: 0.02 }
  ahrs: { model: AHRS, rate_hz: 20.0, attitude_noise_std_deg: 0.1, heading_noise_std_deg: 0.5, rate_noise_std_deg_s: 0.05 }
  dvl: { model: 1200 kHz DVL, rate_hz: 3.0, max_range_m: 30.0, velocity_noise_std_m_s: 0.005, altitude_noise_std_m: 0.05 }
  gps: { model: GPS, rate_hz: 1.0, acquisition_time_s: 20.0, noise_std_m: 3.0 }
e_dof: ["X", "M", "N"]
guidance:
  frontal: { plugin: seahelm.guidance.frontal_disabled }
  vertical: { plugin: seahelm.guidance.flight_depth, params: { kp: 0.1, ti_s: 0.0, td_s: 0.0 } }   # pitch limits: the mission's pitch_min/pitch_max
  horizontal: { plugin: seahelm.guidance.track_following, params: { look_ahead_m: 10.0, integral_gain_per_s: 0.0, integral_limit_m: 10.0 } }
regulators:
  velocity: { plugin: seahelm.regulator.velocity_pid, params: { kp: [20.0, 0.0, 0.0], ki: [1.0, 0.0, 0.0], kd: [0.0, 0.0, 0.0], integral_limit_m: [5.0, 0.0, 0.0] } }
  orientation: { plugin: seahelm.regulator.orientation_pid, params: { kp: [0.0, 10.0, 5.0], ki: [0.0, 0.1, 0.0], kd: [0.0, 2.0, 1.0], integral_limit_rad_s: [0.0, 0.2, 0.0] } }
allocation: { plugin: seahelm.allocation.pseudo_inverse }
emergency:
  description: propeller off, stern planes nose up (−20°, see the stern planes' sign)
  actuators:
    - { effector: propeller, command_rad_s: 0.0 }
    - { effector: stern_planes, command_deg: -20.0 }
