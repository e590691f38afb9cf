# mrp_pd_ff (agents/baselines/thrust.py): MRP-PD + main-engine torque feed-forward through RCS
# allocation, for the thrust tasks. Gains: the best of the gain search on
# SloshGym/ThrustSteering-v0 (kick_stage, sloshing), tuning seeds 0..9, settling to 0.1 deg:
#   python benchmarks/tune_baselines.py steering      (w_c = 0.85 rad/s, z = 0.8, 79 N m)
# The search includes the torque limit since the allocator reaches the RCS envelope (144 N m in
# pitch/yaw, `slosh-gym envelope kick_stage`): with 110 or 140 N m the same loop slews faster,
# swings the slosh mass and trips the 5 deg/s rate limit in 4 and 9 of the 10 tuning episodes.
name: mrp_pd_ff
K: 10249.0
P: 4823.0
thruster_max_torque: 79.0
gyroscopic: true
thrusters: true
