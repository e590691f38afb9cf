# mrp_pd_ff_zv (agents/baselines/thrust.py): MRP-PD + engine torque feed-forward + ZV input shaping
# at the slosh frequency, RCS allocation. Gains: the best ZV candidate of the gain search on
# SloshGym/ThrustSteering-v0 (kick_stage, sloshing), tuning seeds 0..9, settling to 0.1 deg:
#   python benchmarks/tune_baselines.py steering      (w_c = 1.0 rad/s, z = 0.8, 140 N m)
name: mrp_pd_ff_zv
K: 14185.4
P: 5674.2
thruster_max_torque: 140.0
gyroscopic: true
thrusters: true
shaper_frequency_scale: 1.1
