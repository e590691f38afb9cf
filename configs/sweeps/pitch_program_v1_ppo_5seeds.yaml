# The pitch_program_v1_ppo run config trained with 5 seeds (one configuration, no searched field): the
# training of the shipped pitch_program_v1_ppo model (slosh_gym/models/pitch_program_v1_ppo) and of the
# learned_controllers benchmark's PitchProgram-v1 task.
#   slosh-gym sweep pitch_program_v1_ppo_5seeds --output runs/pitch_program_v1_ppo_5seeds [--address auto]
name: pitch_program_v1_ppo_5seeds
base: pitch_program_v1_ppo
parameters: {}
seeds: [1, 2, 3, 4, 5]
evaluation: {episodes: 100, seed: 10_000}
metric: mean_final_error_deg
output_dir: runs/pitch_program_v1_ppo_5seeds
