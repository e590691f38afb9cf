# SloshGym/Pointing-v0's default task and the root of every task: it sets every field.
# Other tasks name a `base` task and state only what differs (slosh_gym/envs/task.py).
name: pointing
base: null
spacecraft: geo_sat_2000kg          # preset name, YAML path or dict (configs/spacecraft/)
action_mode: torque                 # torque | thrusters | both | wheels | rcs_torque (a torque the env allocates to the RCS)
max_torque: 2.0                     # N m per body axis (torque modes)
thrusters: "rcs_*"                  # glob of the thruster names the agent throttles (thruster modes)
rcs_torque_fraction: 1.0            # rcs_torque: torque of action 1 = this share of the RCS's pure-torque authority
rcs_zero_force: false               # rcs_torque: allocate couples only (no net RCS force: nothing pushes the path)
thruster_action: affine             # throttle = (a + 1) / 2 (affine, -1 is off) | max(a, 0) (positive, 0 is off)
control_period: 0.2                 # s per env step; inputs are held over it
integrator_dt: 0.2                  # s per RK4 step; control_period must be a whole multiple
max_rate_deg_s: 5.0                 # omega observation scale and termination bound
observe_slosh: false                # append rod directions and rates (privileged critics)
slosh_rate_scale_deg_s: 10.0        # observation scale of the rod rates
slosh: true                         # false: slosh masses locked at rest (the rigid reference, same mass properties)
initial:                            # drawn at every reset
  max_error_deg: 90.0               # rotation of B from the target R: uniform angle, random axis
  max_rate_deg_s: 0.5               # |omega_BN|: uniform magnitude, random direction
  slosh_angle_deg: 20.0             # each pendulum's phi and theta: uniform in [-max, max]
  slosh_rate_deg_s: 2.0             # each pendulum's phi_dot and theta_dot: uniform in [-max, max]
reward:
  attitude_weight: 1.0              # w_att (1 - angle / pi)
  rate_weight: 0.1                  # - w_rate (|omega| / max_rate)^2
  effort_weight: 0.01               # - w_effort mean(torque action^2, throttle^2)
  propellant_weight: 10.0           # - w_prop * kg commanded to the agent's thrusters this step
  precision_weight: 0.0             # + w_prec ln(pi / max(angle, floor)) / ln(pi / floor), in [0, w_prec]
  precision_floor_deg: 0.01         # the error at which the precision term is full
  bonus: 1.0                        # + bonus while the attitude error is below tolerance_deg
  tolerance_deg: 1.0
  termination_penalty: 10.0         # - once when an unrecoverable state ends the episode
randomization:                      # uniform [lo, hi] drawn at every reset, or null (off)
  fill_fraction: [0.3, 0.9]         # per tank: propellant / capacity
  slosh_mass_scale: [0.8, 1.2]      # per pendulum: its share of the tank's propellant
  slosh_length_scale: [0.8, 1.2]    # per pendulum: rod length
  slosh_damping_scale: [0.5, 2.0]   # per pendulum: damping matrix
  inertia_scale: [0.95, 1.05]       # per body axis: hub inertia
  com_offset_m: [-0.01, 0.01]       # per body axis: added to the hub CoM [m]
  torque_scale: [0.9, 1.1]          # per body axis: max torque
  thrust_scale: [0.95, 1.05]        # per thruster: max thrust
desaturation:                       # RCS momentum unloading of the reaction wheels (action_mode: wheels)
  enabled: false
  thrusters: "rcs_*"                # glob of the RCS thrusters it fires (never the burn engine)
  start_fraction: 0.8               # starts when a wheel's |speed| / max speed reaches this
  stop_fraction: 0.3                # stops when every wheel's is at or below this (hysteresis)
  gain: 0.05                        # 1/s: RCS torque -gain * wheel momentum, fed forward to the wheels
  wheel_torque_fraction: 0.5        # the feed-forward stays within this share of each wheel's max torque
gyro:                               # rate-gyro errors on the observed body rates (never on the truth); 0: off
  noise_deg_s: 0.0                  # white noise: sigma per axis of each sample (one per control_period)
  bias_walk_deg_s_per_sqrt_s: 0.0   # bias random walk from 0 at reset: each step adds sigma this * sqrt(control_period)
minimum_impulse_bit: 0.0            # N s: an agent thruster whose throttle * control_period * thrust is below this fires nothing
