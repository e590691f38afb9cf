# MRP PD with gyroscopic compensation through RCS thruster allocation (agents/baselines/mrp.py):
# run it on a task with action_mode: thrusters (or both), e.g. --env-kwargs '{"action_mode": "thrusters"}'
name: mrp_pd_thrusters
K: 120.0                   # N m per unit MRP
P: 350.0                  # N m s / rad
thruster_max_torque: 2.0   # N m saturation of the command before allocation (the couples give up to ~18 N m)
gyroscopic: true
thrusters: true
