# mrp_pd_ff gains (with the rate feed-forward, on by default) for SloshGym/PitchProgram-v0
# (kick_stage, sloshing; RCS allocation): the best of the gain search on tuning seeds 0..19:
#   python benchmarks/tune_baselines.py pitch --seeds 20      (w_c = 4.0 rad/s, z = 0.8)
# Input shaping loses here: a shaped ramp lags the programme by its rate times the shaper's mean
# delay (ZV: ~3 s, 2.4 deg at 0.75 deg/s); the best ZV and ZVD candidates leave ~2.0 and ~3.7 deg RMS.
# These stiff gains drive the slosh mass to ~22 deg peak swings and end the burn still turning
# (~0.27 deg/s on held-out seeds 10000..10019, README): the search ranks by the programme RMS only.
name: pitch_slosh
K: 226966.9
P: 22696.7
thruster_max_torque: 140.0
gyroscopic: true
thrusters: true
