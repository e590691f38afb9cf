# MRP PD with gyroscopic compensation, torque actuation (agents/baselines/mrp.py), tuned for geo_sat_2000kg
name: mrp_pd
K: 120.0           # N m per unit MRP
P: 350.0          # N m s / rad
max_torque: null   # N m saturation; null: the task's max_torque
gyroscopic: true
thrusters: false
