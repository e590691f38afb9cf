# The learned nutation controller against the classical ANC: PPO as a residual on the ANC (5 training seeds)
# on SpinNutation-v0's default task (slosh, randomised damping, fill and spin rate), held-out episodes
# disjoint from training (its evaluations: 5000..5007) and the sweep's scoring (10000..10099).
# The score's metric is the nutation RMS, not the task's first headline metric (the propellant): the
# zero-action policy spends no propellant at all (it lets the nutation grow), so propellant cannot anchor
# a normalised score; the table reports the propellant ratio against the ANC beside it. docs/benchmark.md.
#   slosh-gym benchmark spin_nutation --output runs/bench_spin_nutation [--address auto]
name: spin_nutation
description: PPO residual on the ANC (5 seeds) on SpinNutation-v0 against the ANC, on the nutation RMS
tasks:
  spin_nutation:
    sweep: spin_nutation_residual_ppo_5seeds
    env_kwargs: {}                 # the default task (training changed only the reward)
    reference: baseline:anc
    metric: rms_error_deg
evaluation: {episodes: 100, seed: 50_000}
bootstrap_reps: 10_000
output_dir: runs/bench_spin_nutation
