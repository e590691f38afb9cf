# Pilot, not a shipped model's config: thrust_steering_ppo (PPO for SloshGym/ThrustSteering-v0,
# the default kick_stage task) with an asymmetric critic: observe_slosh adds the privileged slosh
# entry, which only the critic reads (agents.runs.asymmetric), at the 4M decisions of
# thrust_steering_ppo's pilots; its other values:
#   slosh-gym train thrust_steering_ppo_asymmetric --seed 1 --output runs/ts_asymmetric_s1
#   slosh-gym evaluate runs/ts_asymmetric_s1/final --env-kwargs '{"observe_slosh": true}' --tol-deg 0.1
# Measured with training seed 1 (409 s on 2 shared cores), its final/ model on the held-out seeds
# 50000..50099, settling to 0.1 deg, paired with the same seed of the reference
# 'slosh-gym train thrust_steering_ppo --seed 1 --timesteps 4000000' (agents.evaluation.comparison ratios):
#   residual error after each manoeuvre 0.141 deg against 0.052 (x2.70 [1.41, 5.29]; a few
#   episodes with large errors: median final error 0.074 deg); manoeuvre settling 16.3 s against
#   7.7 s (x2.11 [1.91, 2.32]); propellant 3.46 kg (x1.01). No gain: the shipped config keeps the
#   symmetric critic.
name: thrust_steering_ppo_asymmetric
env_id: SloshGym/ThrustSteering-v0
env_kwargs: {observe_slosh: true}   # the default task + the privileged slosh entry (critic only)
num_envs: 64                   # sub-envs of the native vector env (one compiled call per step)
seed: 1                        # the pilot's training seed
total_timesteps: 4_000_000     # policy decisions (x action_repeat env steps)
output_dir: runs/thrust_steering_ppo_asymmetric
torch_threads: 1
action_repeat: 1               # decide every env step (0.2 s)
asymmetric_critic: true
normalize: {obs: true, reward: true, clip_obs: 10.0, clip_reward: 10.0}
ppo:
  learning_rate: 1.0e-3
  lr_schedule: linear
  lr_final_fraction: 0.1
  n_steps: 150                 # per env: 9600 decisions per update (half an episode)
  batch_size: 2400
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: null
  net_arch: [64, 64]
  activation: tanh
  log_std_init: -0.5
reward_shaping: {precision_weight: 2.0, error_scale_deg: 2.0, rate_scale_deg_s: 0.1, progress_weight: 200.0}
eval: {freq: 100_000, episodes: 64, seed: 5000, env_kwargs: null}   # the training's model selection
checkpoint_freq: 1_000_000
