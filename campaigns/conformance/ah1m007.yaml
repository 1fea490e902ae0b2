# yaml-language-server: $schema=../../schemas/campaign.schema.json
# AH1M007 (Sec. 5.3): the hover-capable vehicle's mission, each run its own sensor noise.
# One of the battery `seahelm conformance --campaign` flies (docs/CONFORMANCE.md).
mission: ../../missions/ah1m007.yaml
runs: 6
seed: 107
timeout_s: 300
vary:
  - seed: per_run
