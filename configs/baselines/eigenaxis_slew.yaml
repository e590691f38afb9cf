# eigenaxis_slew (agents/baselines/slew.py) for SloshGym/Pointing-v0 (torque actuation): MRP-PD tracking a
# bang-coast-bang eigenaxis slew. Gains: the best of the gain search on the default Pointing task
# (geo_sat_2000kg, sloshing), tuning seeds 0..9, settling to 0.1 deg:
#   python benchmarks/tune_baselines.py pointing      (w_c = 0.4 rad/s, z = 0.8; no coast limit)
name: eigenaxis_slew
K: 806.1
P: 806.1
gyroscopic: true
slew_rate_deg_s: null
slew_accel_fraction: 0.8
