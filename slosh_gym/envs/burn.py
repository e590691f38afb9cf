"""SloshGym/Burn-v0: hold the thrust axis on the commanded delta-V through a main-engine burn."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from slosh_gym.envs import records
from slosh_gym.envs.core import DIAGNOSTICS, SloshEnv, TaskModel, TaskSpec
from slosh_gym.envs.observation import (
    Entry,
    fuel_entry,
    previous_action_entry,
    rate_entry,
    slosh_entries,
    wheel_entries,
)
from slosh_gym.envs.vector import SloshVectorEnv


def observation(m: TaskModel) -> Sequence[Entry]:
    """Burn-v0's observation table."""
    burn = m.task.burn
    assert burn is not None, "Burn's task has a burn section (TaskSpec.burn)"
    return (
        Entry("commanded_direction", 3, -1.0, 1.0, 1.0, "commanded delta-V direction in B, unit vector"),
        rate_entry(m.task),
        fuel_entry(m.n_tank),
        Entry("burn_remaining", 1, 0.0, 1.0, burn.duration, "burn time remaining / duration [s]"),
        previous_action_entry(m.n_action),
        *wheel_entries(m.spacecraft_config),
        *slosh_entries(m.task, m.n_pend),
    )


SPEC = TaskSpec(env_id="SloshGym/Burn-v0", default_task="burn", target=records.THRUST_AXIS, burn=True,
                observation=observation,
                diagnostics=(*DIAGNOSTICS, "delta_v_achieved", "delta_v_direction_error_deg", "delta_v_loss"))


class BurnEnv(SloshEnv):
    """
    ## Description

    A delta-V burn. The main engine (`task.burn.engine`, default `main_engine` of the
    `geo_sat_2000kg` preset, 400 N along +b3) fires for `task.burn.duration` (default 60 s,
    about 13 m/s). The agent keeps the thrust axis on the commanded delta-V direction with
    torque actuators and/or the RCS thrusters while the thrust acceleration drives the slosh
    masses and the engine's depletion of its tank moves the centre of mass off the thrust
    line (the engine's torque grows through the burn; a fill imbalance between the tanks
    already offsets it at the start). The achieved delta-V and its direction error are
    reported every step, so they are there at the end of the episode.

    Slosh barely matters here with the default spacecraft (6 % slosh masses hinged at the
    CoM's height): measured with the strongest classical baselines (`python
    benchmarks/slosh_vs_rigid.py`, 100 held-out seeds, paired 95 % CI, the rigid reference
    with its slosh masses locked at rest), the best baseline for the sloshing vehicle
    (`mrp_pd_ff@burn_slosh`, full-authority RCS allocation) is also the best for its rigid
    reference (`burn_rigid` has the same gains): delta-V direction error x1.11 [1.02, 1.22]
    (0.0426 / 0.0383 deg).

    ## Dynamics

    As `PointingEnv`: the physics core (`slosh_gym.dynamics`), RK4 at `integrator_dt`
    (default 0.2 s), inputs held over each `control_period` (default 0.2 s), no gravity.
    The engine's throttle is `task.burn.throttle` for the whole episode.

    ## Action Space

    `Box(-1, 1, (n,), float32)` as in `PointingEnv` (`torque`, `thrusters` or `both`;
    default `thruster_action: affine`, throttle = (a + 1) / 2, so -1 is off; `positive`
    makes 0 off). The default mode is `both`: 3 torques (max 2 N m)
    then the 12 RCS throttles (`thrusters: "rcs_*"`, which must not match the engine), 15
    components; the all-off action is `[0, 0, 0, -1, ..., -1]`. Actions outside [-1, 1] are
    clipped; NaN or infinite components raise `ValueError`.

    ## Observation Space

    `Box(float32)` with finite bounds, the table of named entries in the module function
    `observation` (read entries with `env.unwrapped.model.observation.read(obs, name)`);
    T tanks, A action components, P pendulums (default 24 components):

    | index      | observation                                                     | range   |
    |------------|-----------------------------------------------------------------|---------|
    | 0-2        | commanded delta-V direction in B, unit vector (on target: the thrust axis) | [-1, 1] |
    | 3-5        | omega_BN_B / max_rate, clipped                                  | [-1, 1] |
    | 6..5+T     | fuel fraction per tank: (its propellant + its slosh masses) / capacity | [0, 1] |
    | 6+T        | burn time remaining / duration                                  | [0, 1]  |
    | next A     | previous action, clipped (zeros after a reset)                  | [-1, 1] |
    | next 6P    | only with `observe_slosh`: per pendulum, rod direction, rod rate | [-1, 1] |

    Scales as in `PointingEnv` (max_rate: `max_rate_deg_s`, default 3 deg/s here).
    Roll about the thrust axis is free: the observation and the reward do not depend on it.

    ## Rewards

    As `PointingEnv` with theta the angle between the thrust axis and the commanded delta-V
    direction [rad]:

    *r = w_att (1 - theta / pi) - w_rate (omega / max_rate)^2 - w_effort e - w_prop m
    + w_prec ln(pi / max(theta, floor)) / ln(pi / floor) + bonus [theta < tolerance]
    - penalty [unrecoverable]*

    where m counts only the agent's thrusters (not the engine). Burn defaults: tolerance
    0.5 deg, the other weights as Pointing's (w_prec 0). Every term is in `info` (`reward_*`).

    ## Starting State

    Drawn from `self.np_random` at every reset: a uniformly random frame R and the commanded
    direction d_N = R's image of the thrust axis; B rotated from R by an angle uniform in
    [0, max_error_deg] (default 5) about a random axis, so the thrust axis starts at most that
    far off d_N; body rates up to 0.2 deg/s; slosh angles up to 10 deg and rates up to
    1 deg/s; domain randomisation as Pointing's with tank fills in [0.5, 0.8] and a hub CoM
    offset of up to 5 mm per axis.

    ## Episode End

    - Termination: the burn is complete after duration / control_period steps (300 by
      default; `info["termination"] == "burn_complete"`, no penalty); or unrecoverable, with
      the penalty: |omega_BN| > max_rate_deg_s (default 3 deg/s, `"rate_limit"`), the
      engine's tank is empty or, in `thrusters` mode, every tank feeding the agent's thrusters
      is (`"propellant_exhausted"`).
    - Truncation: the time limit of 1000 steps (`max_episode_steps`), a safety net for long
      burns; raise it for burns longer than 200 s.

    ## Arguments

    ```python
    env = gym.make("SloshGym/Burn-v0", render_mode=None, spacecraft=None, task=None, **overrides)
    ```

    As `PointingEnv`; the default task is `burn` (`configs/tasks/burn.yaml`, based on
    `pointing`), and a task for this env must have a `burn` section (`engine`, `duration`
    [s, a whole number of control periods], `throttle` in (0, 1]). Frames (`rgb_array`,
    `human`) show the thrust axis and the commanded direction instead of the target axes.

    ## Info

    As `PointingEnv` (`attitude_error_deg` is theta), plus every step and reset:
    `delta_v_achieved` (|v_C - v_C0| [m/s], the inertial velocity change of the centre of mass
    since the reset) and `delta_v_direction_error_deg` (angle of that change from the
    commanded direction; 0 before any change) and `delta_v_loss`, what the burn pays for: the
    share of the delta-V gained so far that did not go along the commanded direction,
    1 - sum_k dv_k . d / sum_k |dv_k| over the steps k (dv_k the CoM's velocity change in
    step k), to second order the thrust-weighted mean of theta^2 / 2 (`delta_v_loss` 3e-5 is
    a 0.45 deg RMS error). It heads the task's evaluation tables
    (`agents.evaluation.comparison.headline_metrics`).

    ## Version History

    * v0: Initial version. Later additions keep v0's defaults bit for bit, as in
      `PointingEnv` (`thruster_action`, `precision_*`, `reward_precision`).
    * v1 (`BurnV1Env`, default task `burn_v1`): v0's burn, dynamics, observation and
      starting state; throttle = max(a, 0) for the RCS (`thruster_action: positive`: the
      all-off action is all zeros, where v0's (a + 1) / 2 put every jet at half throttle for
      a zero-mean policy and let opposing jets cancel), RCS propellant 100 per kg (v0: 10) and
      the precision term on (w_prec 1, floor 0.01 deg). v0 stays registered with its
      semantics (the shipped `burn_ppo` is a v0 policy).
    * v2 (`BurnV2Env`, default task `burn_v2`): v1's task with the action a body torque that
      the env allocates to the RCS (see `BurnV2Env`).
    """

    task_spec = SPEC


class BurnVectorEnv(SloshVectorEnv):
    """N ``BurnEnv`` spacecraft in one batch (``gym.make_vec("SloshGym/Burn-v0")``)."""

    task_spec = SPEC


SPEC_V1 = replace(SPEC, env_id="SloshGym/Burn-v1", default_task="burn_v1")


class BurnV1Env(BurnEnv):
    """``BurnEnv`` with v1's default task ``burn_v1`` (see its Version History)."""

    task_spec = SPEC_V1


class BurnV1VectorEnv(SloshVectorEnv):
    """N ``BurnV1Env`` spacecraft in one batch (``gym.make_vec("SloshGym/Burn-v1")``)."""

    task_spec = SPEC_V1


SPEC_V2 = replace(SPEC, env_id="SloshGym/Burn-v2", default_task="burn_v2")


class BurnV2Env(BurnEnv):
    """
    ## Description

    `Burn-v1`'s task (the same vehicle, burn, reward, starting state and randomisation), with
    the action a body torque instead of 3 wheel torques and 12 throttles: the env allocates it
    to the RCS as flight software does, so a policy learns attitude control, not thruster
    allocation (as `ThrustSteering-v1` does for `ThrustSteering-v0`).

    ## Action Space

    `Box(-1, 1, (3,), float32)` (`action_mode: rcs_torque`): the torque command L_i = a_i * s_i
    about body axis i, s = `rcs_torque_fraction` (default 1) of the RCS's pure-torque authority
    about the nominal centre of mass, (18, 18, 18) N m for `geo_sat_2000kg`
    (`env.unwrapped.model.rcs_torque_scale`), the torque limit of the strongest classical
    baseline (`mrp_pd_ff@burn_slosh`). Each step the env allocates L to the thrusters about the
    current centre of mass with the classical baselines' allocator (`slosh_gym.allocation`):
    met exactly inside the envelope, scaled down with its direction kept outside it, at least
    propellant, from the thrusters' nominal positions, thrust and flow. The allocated throttles
    drain the tank. The reaction wheels are not commanded.

    ## Observation Space

    As v1, with `previous_action` the previous torque action (3 components).

    ## Rewards

    As v1; the effort term e is the mean of the squared torque actions (the throttles' cost is
    the propellant term).

    ## Version History

    * v2: Initial version (torque actions allocated to the RCS).
    """

    task_spec = SPEC_V2


class BurnV2VectorEnv(SloshVectorEnv):
    """N ``BurnV2Env`` spacecraft in one batch (``gym.make_vec("SloshGym/Burn-v2")``)."""

    task_spec = SPEC_V2
