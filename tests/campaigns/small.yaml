# A small campaign for the cluster tests (tests/tests/slurm_cluster.rs): 8 runs of the
# tutorial mission, each with its own flight seed, split over a Slurm job array and merged.
mission: ../../missions/tutorial/three-legs.yaml
runs: 8
seed: 7
vary:
  - seed: per_run
