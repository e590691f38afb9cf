# SloshGym/PitchProgram-v1's default task: PitchProgram-v0's (pitch_program), the agent commanding a
# body torque that the env allocates to the 12 RCS thrusters (action_mode rcs_torque) with the classical
# baselines' allocator, about the current centre of mass, at least propellant.
name: pitch_program_v1
base: pitch_program
action_mode: rcs_torque
# torque of action 1: 140 / 144 of the couples' pure-torque authority (144, 144, 64 N m) = (140, 140,
# 62.2) N m: the 140 N m torque limit of the strongest classical baseline's gain search
# (mrp_pd_ff@pitch_slosh), so the learned controller and the baseline have the same authority
rcs_torque_fraction: 0.9722222222222222
