# Pilot, not a shipped model's config: thrust_steering_ppo (PPO for SloshGym/ThrustSteering-v0,
# the default kick_stage task) with observation_history 4, the policy seeing its last 4 decisions'
# observations (0.8 s), at the 4M decisions of thrust_steering_ppo's pilots; its other values:
#   slosh-gym train thrust_steering_ppo_history --seed 1 --output runs/ts_history_s1
# Measured with training seed 1 (362 s on 2 shared cores), its final/ model on the held-out seeds
# 50000..50099, settling to 0.1 deg, paired with the same seed of the reference
# 'slosh-gym train thrust_steering_ppo --seed 1 --timesteps 4000000' (agents.evaluation.comparison ratios):
#   residual error after each manoeuvre 0.069 deg against 0.052 (x1.32 [1.23, 1.41]);
#   manoeuvre settling 15.5 s against 7.7 s (x2.00 [1.82, 2.20]; 67 % of manoeuvres settled to
#   0.1 deg against 96 %); propellant 3.44 kg (x1.00). No gain: the shipped config keeps k = 1.
name: thrust_steering_ppo_history
env_id: SloshGym/ThrustSteering-v0
env_kwargs: {}                 # the default task
num_envs: 64                   # sub-envs of the native vector env (one compiled call per step)
seed: 1                        # the pilot's training seed
total_timesteps: 4_000_000     # policy decisions (x action_repeat env steps)
output_dir: runs/thrust_steering_ppo_history
torch_threads: 1
action_repeat: 1               # decide every env step (0.2 s)
observation_history: 4         # the last 4 decisions' observations (0.8 s)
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
