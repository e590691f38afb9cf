# PPO for SloshGym/Pointing-v1 on its default task (0-90 deg slews, slosh and randomisation on; the
# task's own log-scaled precision term rewards every error reduction down to 0.01 deg).
# Trains slosh_gym/models/pointing_v1_ppo (the median of 5 training seeds; its README gives the
# seeds, wall times and held-out results):
#   slosh-gym train pointing_v1_ppo --seed 1 --output runs/pointing_v1_ppo_s1
# Pilot runs (1M decisions, eval seeds 5000..5031) chose 64-step rollouts (4096 decisions per
# update): the exploration noise falls about twice as fast per decision as with 256-step rollouts
# (std 0.13 against 0.29 at 1M), for the same final error at 1M (0.12 deg);
# a 4x precision weight (0.41 deg) and a low initial std (log_std_init -2: no slew learnt, 22 deg
# at 400k) did worse.
name: pointing_v1_ppo
env_id: SloshGym/Pointing-v1
env_kwargs: {}                 # the default task
num_envs: 64                   # sub-envs of the native vector env (one compiled call per step)
seed: 0                        # the shipped model's seeds: --seed 1 .. 5
total_timesteps: 2_000_000     # policy decisions (x action_repeat env steps)
output_dir: runs/pointing_v1_ppo
torch_threads: 1
action_repeat: 5               # decide every 5 env steps (1 s), hold the action in between
normalize: {obs: true, reward: true, clip_obs: 10.0, clip_reward: 10.0}
ppo:
  learning_rate: 1.0e-3
  lr_schedule: linear
  lr_final_fraction: 0.1
  n_steps: 64                  # per env: 4096 decisions per update
  batch_size: 1024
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
# training-only terms on top of the env's reward (agents.training.sb3_engine.ShapedReward): a bonus that saturates
# within ~1 deg and the potential-based progress term; the env's precision term covers 1 .. 0.01 deg
reward_shaping: {precision_weight: 2.0, error_scale_deg: 2.0, rate_scale_deg_s: 0.1, progress_weight: 200.0}
eval: {freq: 100_000, episodes: 64, seed: 5000, env_kwargs: null}   # the training's model selection
checkpoint_freq: 1_000_000
