# yaml-language-server: $schema=../../schemas/campaign.schema.json
# AH1 losing a thruster at a random time.
# One of the battery `seahelm conformance --campaign` flies (docs/CONFORMANCE.md).
mission: ../../missions/faults/ah1-thruster-loss.yaml
runs: 6
seed: 108
timeout_s: 300
vary:
  - name: fault_time
    path: simulation.faults.0.at
    unit: s
    uniform: [60, 600]
  - seed: per_run
