"""The record types and codes the env kernels share: task constants (``TASK``), an episode's
values (``EPISODE``), a step's reward terms and diagnostics (``OUTPUT``, whose field names are
the info keys), what a task can observe (``OBSERVABLES``) and actuate (``ACTUATIONS``), the
targets, step statuses and termination codes.

The kernels (``slosh_gym.envs.kernels`` and the modules it inlines) read these records by field
name; Python builds them (``slosh_gym.envs.core``) and hands out their fields.
"""

from __future__ import annotations

import numpy as np

from slosh_gym.envs.task import MAX_ACTION, MAX_DESATURATION_THRUSTERS, MAX_MANOEUVRES, MAX_RCS_THRUSTERS, MAX_WHEELS

# what the task steers: B onto a target attitude R, the thrust axis onto a commanded direction, or the
# spin axis b3 onto the angular momentum (nutation control)
ATTITUDE, THRUST_AXIS, SPIN_AXIS = 0, 1, 2
# how a thruster's action component a in [-1, 1] becomes its throttle
AFFINE, POSITIVE = 0, 1  # (a + 1) / 2 (-1 is off; v0 tasks) | max(a, 0) (0 and below are off)
THRUSTER_ACTIONS = {"affine": AFFINE, "positive": POSITIVE}

# status of one env step (``step``)
STEPPED, ACTION_NOT_FINITE, DIVERGED, ALLOCATION_LIMIT = 0, 1, 2, 3

# termination codes; TERMINATIONS[code] is the name reported in info["termination"]
NOT_DONE, RATE_LIMIT, PROPELLANT_EXHAUSTED, BURN_COMPLETE, NUTATION_LIMIT = 0, 1, 2, 3, 4
TERMINATIONS = ("", "rate_limit", "propellant_exhausted", "burn_complete", "nutation_limit")

# what the kernels can observe; a task's observation table picks from these by name
OBSERVABLES = (
    "attitude_error",  # (3) sigma_BR, MRP of B relative to the target R (short rotation)
    "commanded_direction",  # (3) commanded thrust direction in B, unit vector
    "commanded_rate",  # (3) the guidance's angular rate of the commanded direction in B / max_rate, clipped
    "rate",  # (3) omega_BN_B / max_rate, clipped
    "fuel",  # (T) per tank: (its propellant + its slosh masses) / capacity
    "burn_remaining",  # (1) burn time remaining / duration
    "previous_action",  # (A) the clipped action of the last step (zeros after a reset)
    "slosh",  # (6P) privileged: per pendulum, rod direction in B, rod rate / (length slosh_rate)
    "wheel_speeds",  # (W) per reaction wheel: speed relative to B / max speed, clipped
    "transverse_rate",  # (2) omega_1, omega_2 / transverse_scale, clipped (SPIN_AXIS tasks)
    "spin_rate",  # (1) omega_3 / spin_scale, clipped
    "nutation_estimate",  # (1) atan(I_t |omega_t| / (I_3 omega_3)) / max_nutation, nominal inertia, clipped
)

# what the kernels can map an action entry to; a task's action table picks from these by name
ACTUATIONS = (
    "torque_B",  # (3) external torque a_i * ep.torque_max_i about b_i [N m]
    "rcs_torque_B",  # (3) body torque a_i * rcs_scale_i, allocated to the agent's thrusters (allocate_rcs)
    "throttles",  # (n_thr_action) the agent's thrusters' throttles (``throttle``)
    "wheel_torques",  # (n_wheels) reaction-wheel motor torques a_k * wheel_torque_max_k [N m]
)

# task constants, by name
TASK = np.dtype([
    ("target", np.int64),  # ATTITUDE or THRUST_AXIS
    ("max_rate", np.float64),  # [rad/s] omega scale and termination bound
    ("slosh_rate", np.float64),  # [rad/s] rod-rate scale
    ("tolerance", np.float64),  # [rad] bonus tolerance
    ("w_attitude", np.float64),
    ("w_rate", np.float64),
    ("w_effort", np.float64),
    ("w_propellant", np.float64),  # per kg
    ("w_precision", np.float64),
    ("precision_floor", np.float64),  # [rad] the precision term's full-score error
    ("bonus", np.float64),
    ("penalty", np.float64),
    ("period", np.float64),  # [s] control period
    ("dt", np.float64),  # [s] RK4 step
    ("substeps", np.int64),  # RK4 steps per env step
    ("axis", np.float64, 3),  # thrust axis in B (THRUST_AXIS tasks)
    ("thruster_action", np.int64),  # AFFINE or POSITIVE
    ("dry_ends", np.int64),  # 1: thrusters are the only actuator, all their tanks empty ends the episode
    ("engine", np.int64),  # thruster index of the burn engine, -1 for none
    ("n_wheels", np.int64),  # wheels the action commands (its wheel_torques entry)
    ("wheel_torque_max", np.float64, MAX_WHEELS),  # [N m] its torque for action 1
    ("burn_steps", np.int64),  # env steps of the burn, 0 for none
    ("n_manoeuvres", np.int64),  # steps or ramps of the commanded direction (at most MAX_MANOEUVRES)
    ("manoeuvre_step", np.int64, MAX_MANOEUVRES),  # env step at which manoeuvre k starts
    ("manoeuvre_angle", np.float64, MAX_MANOEUVRES),  # [rad] its turn about ep.turn_axis_N
    ("manoeuvre_ramp", np.int64, MAX_MANOEUVRES),  # env steps of its constant-rate ramp, 0: a step
    # momentum desaturation (slosh_gym.envs.desaturation; the wheels are the n_wheels above)
    ("desaturation", np.int64),  # 1: on
    ("desat_start", np.float64),  # wheel speed fraction that starts it
    ("desat_stop", np.float64),  # ... and stops it
    ("desat_gain", np.float64),  # [1/s]
    ("desat_wheel_share", np.float64),  # the feed-forward's bound, share of each wheel's max torque
    ("n_desat_thr", np.int64),  # thrusters it fires
    ("desat_thr", np.int64, MAX_DESATURATION_THRUSTERS),  # their thruster indices
    ("desat_u", np.int64, MAX_DESATURATION_THRUSTERS),  # their throttles' offsets in u
    ("desat_couple", np.float64, (6, MAX_DESATURATION_THRUSTERS)),  # row 2 i + s: throttles of the couple about
    # +b_i (s = 0) or -b_i (s = 1), peak 1
    ("desat_couple_torque", np.float64, 6),  # [N m] that couple's torque about its axis
    ("desat_torque", np.float64, (3, MAX_DESATURATION_THRUSTERS)),  # [N m] each thruster's at full throttle
    ("wheel_pinv", np.float64, (MAX_WHEELS, 3)),  # G^+ of the spin axes
    # the action (slosh_gym.envs.action): where each component drives u, the agent's thrusters' inputs
    ("action_u", np.int64, MAX_ACTION),  # offset in u of the input action component k drives (-1: allocated)
    ("agent_u", np.int64, MAX_ACTION),  # offset in u of agent thruster k's throttle (agent_thr order)
    ("n_thr_action", np.int64),  # action components that are throttles (the throttles entry)
    # rcs_torque_B entry: the torque action a_i * rcs_scale_i allocated to the agent's thrusters
    ("rcs_scale", np.float64, 3),  # [N m] torque of action 1 per body axis
    ("rcs_r", np.float64, (MAX_RCS_THRUSTERS, 3)),  # [m] agent thruster k's position in B (nominal)
    ("rcs_f", np.float64, (MAX_RCS_THRUSTERS, 3)),  # [N] its force at full throttle in B (nominal)
    ("rcs_cost", np.float64, MAX_RCS_THRUSTERS),  # [kg/s] its propellant flow at full throttle (nominal)
    ("rcs_zero_force", np.bool_),  # the allocation also makes the net force of the agent's thrusters zero
    # nutation control (SPIN_AXIS tasks)
    ("max_nutation", np.float64),  # [rad] termination bound and the attitude term's scale
    ("transverse_scale", np.float64),  # [rad/s] observation scale of omega_1, omega_2
    ("spin_scale", np.float64),  # [rad/s] observation scale of omega_3
    ("spin_inertia", np.float64, 2),  # [kg m^2] nominal transverse and spin moments about the CoM (the estimate's)
    # optional realism (0: off)
    ("gyro_noise", np.float64),  # [rad/s] sigma per axis of the white noise on each observed body-rate sample
    ("gyro_walk", np.float64),  # [rad/s] sigma per axis of the gyro bias's increment per env step
    ("min_impulse", np.float64),  # [N s] minimum impulse bit of the agent's thrusters
    *((f"o_{name}", np.int64) for name in OBSERVABLES),  # offset of the entry in obs, -1: not observed
    *((f"a_{name}", np.int64) for name in ACTUATIONS),  # offset of the entry in the action, -1: not in it
])

# this episode's values, by name
EPISODE = np.dtype([
    ("torque_max", np.float64, 3),  # max torque per body axis [N m]
    ("q_RN", np.float64, 4),  # target attitude (THRUST_AXIS tasks: any frame whose thrust axis is on d_N)
    ("d_N", np.float64, 3),  # commanded direction in N at the start (THRUST_AXIS tasks)
    ("turn_axis_N", np.float64, 3),  # the manoeuvres turn d_N about this unit vector, normal to it
    ("v_C0", np.float64, 3),  # CoM velocity at reset [m/s, N]
    ("v_C_last", np.float64, 3),  # CoM velocity at the last step whose delta-V was counted [m/s, N]
    ("dv_path", np.float64),  # sum over steps of |delta-V of the step| [m/s]
    ("dv_along", np.float64),  # sum over steps of (delta-V of the step) . (commanded direction) [m/s]
    ("dv_counted", np.float64),  # the last step counted into dv_path and dv_along
    ("prop0", np.float64),  # propellant at reset [kg]
    ("step", np.float64),  # env steps taken
    ("desaturating", np.float64),  # 1 while the momentum desaturation fires
    ("desat_propellant", np.float64),  # [kg] commanded to its thrusters since reset
    ("gyro_key", np.float64),  # this episode's key of the gyro noise (an integer < 2^53, drawn at reset)
    ("gyro_bias", np.float64, 3),  # [rad/s] the gyro bias now (a random walk from zero)
])

# the episode values that depend on the slosh masses' motion (CoM velocities include their share), the
# ones a rigid reference's replayed episode does not share with its sloshing vehicle
SLOSH_DEPENDENT_EPISODE_FIELDS = ("v_C0", "v_C_last")

# reward terms (summed in this order) and diagnostics, by name: the info keys
REWARD_TERMS = ("reward_attitude", "reward_rate", "reward_effort", "reward_propellant", "reward_precision",
                "reward_bonus", "reward_termination")
OUTPUT = np.dtype([
    ("reward", np.float64),
    *((name, np.float64) for name in REWARD_TERMS),
    ("attitude_error_deg", np.float64),  # attitude (THRUST_AXIS: thrust-axis; SPIN_AXIS: nutation) error [deg]
    ("rate_deg_s", np.float64),  # |omega_BR| (SPIN_AXIS: |omega_1, omega_2|) [deg/s]
    ("propellant_used_kg", np.float64),  # since reset, all thrusters
    ("delta_v_achieved", np.float64),  # |delta-V| of the CoM since reset [m/s] (tasks with a burn)
    ("delta_v_direction_error_deg", np.float64),  # angle of delta-V from the commanded direction [deg]
    ("delta_v_loss", np.float64),  # share of the delta-V gained not along the commanded direction (count_delta_v)
    ("manoeuvre", np.float64),  # manoeuvres of the commanded direction started so far
    ("desaturating", np.float64),  # 1 while the momentum desaturation fires (this step's inputs)
    ("desaturation_propellant_kg", np.float64),  # commanded to its thrusters since reset
    ("termination", np.int64),  # termination code
])


def field_names(record: np.dtype) -> tuple[str, ...]:
    """The field names of a record type (a structured dtype), in order."""
    if record.names is None:
        raise TypeError(f"record: {record} is not a structured dtype (it has no fields)")
    return record.names


EPISODE_FIELDS = field_names(EPISODE)
OUTPUT_FIELDS = field_names(OUTPUT)
