# mrp_pd_ff gains (with the rate feed-forward, on by default) for the rigid equivalent of
# SloshGym/PitchProgram-v0 (slosh: false): the best of the gain search on tuning seeds 0..19
# among the candidates that end every burn settled (within 1 deg and 0.05 deg/s):
#   python benchmarks/tune_baselines.py pitch --rigid --seeds 20      (w_c = 1.0 rad/s, z = 0.8, 140 N m)
# Stiffer gains (w_c >= 1.2 rad/s) leave the rigid vehicle turning at the end of the burn as well.
name: pitch_rigid
K: 14988.9
P: 5995.6
thruster_max_torque: 140.0
gyroscopic: true
thrusters: true
