# The spin_nutation_residual_ppo run config trained with 5 seeds (one configuration, no searched field): the
# training of the spin_nutation benchmark (configs/benchmarks/spin_nutation.yaml).
#   slosh-gym sweep spin_nutation_residual_ppo_5seeds --output runs/spin_nutation_residual_ppo_5seeds [--address auto]
name: spin_nutation_residual_ppo_5seeds
base: spin_nutation_residual_ppo
parameters: {}
seeds: [1, 2, 3, 4, 5]
evaluation: {episodes: 100, seed: 10_000}
metric: mean_propellant_used_kg
output_dir: runs/spin_nutation_residual_ppo_5seeds
