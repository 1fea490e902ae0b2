# The comparison of docs/GNC.md, as data. Regenerate the tables with
#   cargo run --release -p seahelm-gnc-compare
# (`-- --check` only checks that the doc is up to date). Paths are relative to this file.
#
# A variant is a list of patches on the vehicle file and/or the mission file; a patch replaces
# the value at a dotted path (`effectors.2.params.area_m2`; add `create: true` to add a key
# to an existing mapping). A misspelt path is an error naming the keys that exist.
seed: 1
scenarios:
  - name: AS5M062
    mission: ../missions/as5m062.yaml
  - name: CROSS-CURRENT
    mission: ../tests/scenarios/cross-current.yaml
  - name: AH1M007
    mission: ../missions/ah1m007.yaml
  - name: ALR4M130
    mission: ../missions/alr4m130.yaml
  # Autosub5's plane_a_minus45 stuck at +10° from 1800 s (the file says why).
  - name: AS5 plane stuck
    mission: ../missions/faults/as5-plane-stuck.yaml
  # A northbound track through a no-go zone, with the two avoidance strategies.
  - name: NO-GO DETOUR
    mission: ../missions/avoidance/no-go-detour.yaml
variants:
  - name: paper
    description: "the paper's defaults, as the vehicle and mission files have them: track following (8)–(11), pseudo-inverse plus clamp (20)–(21)"
  - name: paper, (9) off
    description: "track following without the integral cross-track term (9)"
    mission:
      - path: defaults.integral_cross_track
        value: false
  - name: integral LOS
    description: "seahelm.guidance.integral_los as the horizontal mode (Børhaug 2008; Caharija 2016)"
    mission:
      - path: defaults.modes.horizontal
        value: integral_los
  - name: adaptive LOS
    description: "seahelm.guidance.adaptive_los as the horizontal mode (Fossen 2023)"
    mission:
      - path: defaults.modes.horizontal
        value: adaptive_los
  - name: paper PI clamp
    description: "the paper's pitch/heading PI (14) with its integral clamped at 0.3 rad·s and no output limit: anti_windup clamp"
    vehicle:
      - path: regulators.orientation.params.anti_windup
        value: clamp
      - path: regulators.orientation.params.integral_limit_rad_s
        value: [0.0, 0.3, 0.0]
      - path: regulators.orientation.params.output_limit_nm
        value: [1.0e12, 1.0e12, 1.0e12]
  - name: anti-windup
    description: "conditional integration against the planes' authority at cruise speed (output_limit_nm 328.5/109.5 N·m), integral clamp opened to 34.2 rad·s"
    vehicle:
      - path: regulators.orientation.params.anti_windup
        value: conditional
      - path: regulators.orientation.params.integral_limit_rad_s
        value: [0.0, 34.2, 0.0]
      - path: regulators.orientation.params.output_limit_nm
        value: [0.0, 328.5, 109.5]
  - name: FDI, compensated
    description: "executive-side fault detection and isolation; the stuck plane's wrench is subtracted from the demand before allocating (as the vehicle file has it)"
    vehicle:
      - path: fault_detection.enabled
        value: true
      - path: fault_detection.compensate_stuck
        value: true
  - name: FDI, not compensated
    description: "the stuck plane is isolated (its column leaves the TCM) but its force is ignored"
    vehicle:
      - path: fault_detection.enabled
        value: true
      - path: fault_detection.compensate_stuck
        value: false
  - name: no fault management
    description: "no FDI and no health monitors: every actuator stays available, the allocation keeps commanding the stuck plane"
    vehicle:
      - path: fault_detection.enabled
        value: false
      - path: sensors.actuator_health
        value: null
  - name: deliberative avoidance
    description: "seahelm.avoidance.no_go_zones (reactive) and seahelm.avoidance.visibility_graph (deliberative) as the mission has them; the helm accepts the detour"
  - name: no avoidance
    description: "the zones declared but no strategy acting on them"
    mission:
      - path: avoidance.strategies
        value: []
  - name: WLS
    description: "seahelm.allocation.wls (Härkegård's active set) instead of the pseudo-inverse"
    vehicle:
      - path: allocation.plugin
        value: seahelm.allocation.wls
runs:
  - scenario: AS5M062
    variants: [paper, integral LOS, adaptive LOS, WLS]
  - scenario: CROSS-CURRENT
    variants: [paper, "paper, (9) off", integral LOS, adaptive LOS]
  - scenario: AH1M007
    variants: [paper, WLS]
  - scenario: ALR4M130
    variants: [paper PI clamp, anti-windup]
  - scenario: AS5 plane stuck
    variants: ["FDI, compensated", "FDI, not compensated", no fault management]
  - scenario: NO-GO DETOUR
    variants: [deliberative avoidance, no avoidance]
# The offline trial of plugins/wls-allocation/tests/reference.rs (seed 7, AH-1 then Autosub5),
# through the plugins' .so files.
allocation_saturation:
  seed: 7
  demands: 200
  geometries: [ah1, autosub5]
  solvers:
    - plugin: seahelm.allocation.wls
      params: {gamma: 1.0e6, max_iterations: 100}
    - plugin: seahelm.allocation.pseudo_inverse
