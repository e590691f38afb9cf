engine: sb3
env_id: SloshGym/Burn-v0
env_kwargs: {}
num_envs: 64
seed: 5
total_timesteps: 1500000
output_dir: /work/runs/b0_ppo_s5
torch_threads: 1
action_repeat: 2
observation_history: 1
asymmetric_critic: false
normalize:
  obs: true
  reward: true
  clip_obs: 10.0
  clip_reward: 10.0
ppo:
  learning_rate: 0.001
  lr_schedule: linear
  lr_final_fraction: 0.1
  n_steps: 150
  batch_size: 2400
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: null
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -0.5
reward_shaping:
  precision_weight: 2.0
  error_scale_deg: 2.0
  rate_scale_deg_s: 0.1
  progress_weight: 200.0
eval:
  freq: 100000
  episodes: 32
  seed: 5000
  env_kwargs: null
checkpoint_freq: 500000
rllib:
  num_env_runners: 1
name: burn_ppo
