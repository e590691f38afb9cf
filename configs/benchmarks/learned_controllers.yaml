# The learned controllers that beat classical control, across tasks: PPO (5 training seeds each) on the
# three tasks whose action is a body torque the env allocates to the RCS, each against its strongest
# classical baseline through the same allocation, on the task's headline metric (the delta-V lost to
# thrust misalignment, agents.evaluation.comparison.headline_metrics), held-out episodes disjoint from training
# (its evaluations: 5000..5063) and the sweeps' scoring (10000..10099). docs/benchmark.md has the table.
#   slosh-gym benchmark learned_controllers --output runs/bench_learned_controllers [--address auto]
name: learned_controllers
description: PPO (5 seeds) on ThrustSteering-v1, Burn-v2 and PitchProgram-v1 against mrp_pd_ff, on the delta-V lost
tasks:
  thrust_steering_v1:
    sweep: thrust_steering_v1_ppo_5seeds
    reference: baseline:mrp_pd_ff
  burn_v2:
    sweep: burn_v2_ppo_5seeds
    reference: baseline:mrp_pd_ff@burn_slosh
  pitch_program_v1:
    sweep: pitch_program_v1_ppo_5seeds
    reference: baseline:mrp_pd_ff@pitch_slosh
evaluation: {episodes: 100, seed: 50_000}
bootstrap_reps: 10_000
output_dir: runs/bench_learned_controllers
