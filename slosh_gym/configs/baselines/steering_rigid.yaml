# mrp_pd_ff gains for the rigid equivalent of SloshGym/ThrustSteering-v0 (slosh: false): the best
# of the gain search on tuning seeds 0..9, settling to 0.1 deg:
#   python benchmarks/tune_baselines.py steering --rigid      (w_c = 1.0 rad/s, z = 1.0, 79 N m)
# (the torque limit searched up to the allocator's 144 N m: at 140 N m these gains trip the rate
# limit in 5 of 10 tuning episodes)
name: steering_rigid
K: 14988.9
P: 7494.5
thruster_max_torque: 79.0
gyroscopic: true
thrusters: true
