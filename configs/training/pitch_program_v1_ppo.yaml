# PPO for SloshGym/PitchProgram-v1 on its default task: PitchProgram-v0's (kick_stage follows a guidance
# pitch programme, constant-rate turns of the commanded thrust direction of 0.5-1 deg/s and a reversal,
# during the 60 s, 150 N burn; slosh and randomisation on), the policy commanding a body torque that the
# env allocates to the 12 RCS thrusters (140, 140, 62.2 N m for action 1, the baseline's torque limit).
# thrust_steering_v1_ppo's hyperparameters, schedule and shaping unchanged but for the env and the weight
# of the RCS's propellant in the reward: 425 per kg instead of the task's 50. Chosen by pilots of training
# seed 1 on seeds 60000..60099 (docs/benchmark.md; 50, 250, 350, 425, 500, 1500): with the task's weight
# the policy spent 1.47x the baseline's RCS propellant; 425 is the weight whose pilot kept every burn a
# success at <= 1.2x (500 left 2 of 100 burns turning at 0.052 deg/s, 1500 lost control).
#   slosh-gym train pitch_program_v1_ppo --seed 1 --output runs/pitch_program_v1_ppo_s1
name: pitch_program_v1_ppo
env_id: SloshGym/PitchProgram-v1
env_kwargs: {reward: {propellant_weight: 425.0}}   # the default task, the RCS's propellant weighed 8.5x
num_envs: 64                   # sub-envs of the native vector env (one compiled call per step)
seed: 0                        # training seeds: --seed 1 .. 5
total_timesteps: 2_000_000     # policy decisions (x action_repeat env steps)
output_dir: runs/pitch_program_v1_ppo
torch_threads: 1
action_repeat: 1               # decide every env step (0.2 s)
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
