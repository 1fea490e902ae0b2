# yaml-language-server: $schema=../../schemas/campaign.schema.json
# AS5M062 losing a control plane, in a current of random speed and direction.
# One of the battery `seahelm conformance --campaign` flies (docs/CONFORMANCE.md).
mission: ../../missions/faults/as5-plane-loss.yaml
runs: 6
seed: 102
timeout_s: 300
vary:
  - name: current_speed
    path: simulation.current.constant.speed
    unit: m/s
    uniform: [0.0, 0.5]
  - name: current_towards
    path: simulation.current.constant.towards
    unit: deg
    uniform: [0.0, 360.0]
  - seed: per_run
