# PPO for SloshGym/SpinNutation-v0 as a residual on the classical ANC (agents.baselines.nutation, its shipped
# gains `anc`): the learned throttles are added to the ANC's, so training starts at the ANC's performance.
# Trains slosh_gym/models/spin_nutation_residual_ppo (the model card gives the seeds and held-out results):
#   slosh-gym train spin_nutation_residual_ppo --seed 1 --output runs/spin_nutation_residual_ppo_s1
# The training reward is the task's with two changes (env_kwargs; evaluation uses the default task):
# - propellant_weight 1000 per kg (the task's 100 leaves a firing decision's cost, 0.04 of a step's precision
#   score, too small to learn economy: pilots held 0.001-0.01 deg for 0.11-0.84 kg where the ANC spends 0.06);
# - precision_floor_deg 0.05, the ANC's own off threshold: nothing is paid for nutation below it.
# Pilots (seed 1, 1-2M decisions, training evaluations 5000..5007): PPO alone with the task's reward
# (0.41 kg at 2M, nutation 0.001 deg), with a 0.1 deg floor and 300 per kg (0.44 kg at 1.25M), with 2000 per
# kg and a 0.1 deg floor (collapsed: it stopped firing and the nutation ran to 30 deg); the ANC residual with
# 300 per kg and a 0.1 deg floor (0.072 kg at 500k, then 0.11 kg at 1.25M for 0.009 deg).
name: spin_nutation_residual_ppo
env_id: SloshGym/SpinNutation-v0
env_kwargs: {reward: {precision_floor_deg: 0.05, propellant_weight: 1000.0}}
num_envs: 64                   # sub-envs of the native vector env (one compiled call per step)
seed: 0                        # the shipped model's seeds: --seed 1 .. 5
total_timesteps: 1_000_000     # policy decisions (x action_repeat env steps: 33 episodes of 600 s)
output_dir: runs/spin_nutation_residual_ppo
torch_threads: 1
action_repeat: 2               # decide every 2 control steps (0.04 s: ~30 decisions per nutation period at 60 rpm)
normalize: {obs: true, reward: true, clip_obs: 10.0, clip_reward: 10.0}
ppo:
  learning_rate: 1.0e-3
  lr_schedule: linear
  lr_final_fraction: 0.1
  n_steps: 64                  # per env: 4096 decisions per update
  batch_size: 1024
  n_epochs: 10
  gamma: 0.995                 # a 200-decision (8 s) horizon: several nutation periods
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: null
  net_arch: [64, 64]
  activation: tanh
  log_std_init: -3.0           # std 0.05: exploration that fires little on its own
residual: {baseline: "baseline:anc"}
eval: {freq: 250_000, episodes: 8, seed: 5000, env_kwargs: null}   # the training's evaluation (its reward)
checkpoint_freq: 500_000
