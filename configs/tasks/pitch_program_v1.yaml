# SloshGym/PitchProgram-v1's default task: PitchProgram-v0's (pitch_program), the agent commanding a
# body torque that the env allocates to the 12 RCS thrusters (action_mode rcs_torque) with the classical
# baselines' allocator, about the current centre of mass, at least propellant, with couples only.
name: pitch_program_v1
base: pitch_program
action_mode: rcs_torque
# torque of action 1: 140 / 144 of the couples' pure-torque authority (144, 144, 64 N m) = (140, 140,
# 62.2) N m: the 140 N m torque limit of the strongest classical baseline's gain search
# (mrp_pd_ff@pitch_slosh), so the learned controller and the baseline have the same authority
rcs_torque_fraction: 0.9722222222222222
# couples only: the least-propellant allocation of a torque alone fires single thrusters about an offset
# CoM, and their side force is what the burn loses (mrp_pd_ff@pitch_slosh so allocated, 5 episodes: (F_side / F)^2 / 2
# over the burn is 0.061 % against 0.064 % of delta-V lost; its thrust-axis error accounts for 0.0002 %)
rcs_zero_force: true
