# mrp_pd_ff gains (with the rate feed-forward, on by default) for the rigid equivalent of
# SloshGym/PitchProgram-v0 (slosh: false): the best of the gain search on tuning seeds 0..19:
#   python benchmarks/tune_baselines.py pitch --rigid --seeds 20      (w_c = 4.0 rad/s, z = 0.8)
# The programme RMS error flattens above w_c ~ 2.5 rad/s (0.069 deg at 2.5, 0.068 at 3 and 4,
# 0.069 at 5): what is left is the lag at each change of the commanded rate, bounded by the RCS torque.
name: pitch_rigid
K: 239822.6
P: 23982.3
thruster_max_torque: 140.0
gyroscopic: true
thrusters: true
