# yaml-language-server: $schema=../../schemas/campaign.schema.json
# ALR losing its depth sensor at a random time.
# One of the battery `seahelm conformance --campaign` flies (docs/CONFORMANCE.md).
mission: ../../missions/faults/alr-depth-sensor.yaml
runs: 4
seed: 110
timeout_s: 300
vary:
  - name: fault_time
    path: simulation.faults.0.at
    unit: s
    uniform: [600, 7200]
  - seed: per_run
