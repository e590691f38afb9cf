# RL Baselines3 Zoo hyperparameters (PPO) for the shipped environments: the settings of the
# shipped run configs (configs/training/pointing_ppo.yaml, burn_ppo.yaml) that the
# Zoo can express. The Zoo steps SB3's DummyVecEnv of single envs and has no action_repeat or
# training-only reward shaping, so expect slower learning than `slosh-gym train`. README:
#   python -m rl_zoo3.train --algo ppo --env SloshGym/Pointing-v0 --gym-packages slosh_gym --conf-file agents.zoo
# The v1 envs (same dynamics, positive thruster action, other reward terms) share their v0's
# settings; ThrustSteering-v0/-v1 and PitchProgram-v0 (the kick stage; no tuned run config of their own
# the Zoo can express) start from Burn-v0's. SpinNutation-v0 (30000 steps of 20 ms per episode, nutation
# time constants of 40-750 s) is an untuned starting point: Burn-v0's settings with a 20 s discount horizon
# (gamma 0.999) and longer rollouts.
SloshGym/Pointing-v0: &pointing
  n_envs: 16
  n_timesteps: !!float 3e6
  policy: MlpPolicy
  normalize: "dict(norm_obs=True, norm_reward=True, clip_obs=10.0, clip_reward=10.0)"
  n_steps: 256
  batch_size: 1024
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  learning_rate: lin_1e-3
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"

SloshGym/Pointing-v1: *pointing

SloshGym/Burn-v0: &burn
  n_envs: 16
  n_timesteps: !!float 3e6
  policy: MlpPolicy
  normalize: "dict(norm_obs=True, norm_reward=True, clip_obs=10.0, clip_reward=10.0)"
  n_steps: 150
  batch_size: 800
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  learning_rate: lin_1e-3
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"

SloshGym/Burn-v1: *burn

SloshGym/Burn-v2: *burn

SloshGym/ThrustSteering-v0: *burn

SloshGym/ThrustSteering-v1: *burn

SloshGym/PitchProgram-v0: *burn

SloshGym/PitchProgram-v1: *burn

SloshGym/SpinNutation-v0: &spin
  n_envs: 16
  n_timesteps: !!float 3e6
  policy: MlpPolicy
  normalize: "dict(norm_obs=True, norm_reward=True, clip_obs=10.0, clip_reward=10.0)"
  n_steps: 1024
  batch_size: 4096
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  learning_rate: lin_1e-3
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"

SloshGym/SpinNutationBurn-v0: *spin
