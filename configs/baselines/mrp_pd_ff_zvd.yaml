# mrp_pd_ff_zvd (agents/baselines/thrust.py): as mrp_pd_ff_zv with a ZVD shaper. Gains: the best ZVD
# candidate of the gain search on SloshGym/ThrustSteering-v0 (kick_stage, sloshing), tuning seeds
# 0..9, settling to 0.1 deg:
#   python benchmarks/tune_baselines.py steering      (w_c = 1.0 rad/s, z = 0.8, 110 N m)
name: mrp_pd_ff_zvd
K: 14185.4
P: 5674.2
thruster_max_torque: 110.0
gyroscopic: true
thrusters: true
shaper_frequency_scale: 1.0
