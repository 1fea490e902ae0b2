# yaml-language-server: $schema=../../schemas/campaign.schema.json
# ALR4M130 (Sec. 5.2): the long-range vehicle's mission, each run its own sensor noise.
# One of the battery `seahelm conformance --campaign` flies (docs/CONFORMANCE.md).
mission: ../../missions/alr4m130.yaml
runs: 4
seed: 109
timeout_s: 300
vary:
  - seed: per_run
