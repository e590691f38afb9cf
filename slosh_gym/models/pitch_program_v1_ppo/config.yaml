engine: sb3
algorithm: ppo
residual:
  baseline: null
  gate_deg: null
deterministic_action: auto
env_id: SloshGym/PitchProgram-v1
env_kwargs:
  reward:
    propellant_weight: 425.0
num_envs: 64
seed: 4
total_timesteps: 2000000
output_dir: /work/runs/pitch_program_v1_ppo_b_s4
torch_threads: 1
action_repeat: 1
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
lstm:
  hidden_size: 64
  layers: 1
sac:
  learning_rate: 0.0003
  lr_schedule: constant
  lr_final_fraction: 0.1
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.995
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  net_arch:
  - 256
  - 256
  log_std_init: -3.0
td3:
  learning_rate: 0.001
  lr_schedule: constant
  lr_final_fraction: 0.1
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.995
  train_freq: 1
  gradient_steps: 1
  policy_delay: 2
  target_policy_noise: 0.2
  target_noise_clip: 0.5
  action_noise_std: 0.1
  net_arch:
  - 400
  - 300
reward_shaping:
  precision_weight: 2.0
  error_scale_deg: 2.0
  rate_scale_deg_s: 0.1
  progress_weight: 200.0
  delta_v_weight: 0.0
eval:
  freq: 100000
  episodes: 64
  seed: 5000
  env_kwargs: null
checkpoint_freq: 1000000
rllib:
  num_env_runners: 1
name: pitch_program_v1_ppo
