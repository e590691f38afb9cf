"""SloshGym/Pointing-v0: slew to and hold a target attitude while the propellant sloshes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from slosh_gym.envs import records
from slosh_gym.envs.core import SloshEnv, TaskModel, TaskSpec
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
    """Pointing-v0's observation table."""
    return (
        Entry("attitude_error", 3, -1.0, 1.0, 1.0, "sigma_BR, MRP of B relative to the target R (short rotation)"),
        rate_entry(m.task),
        fuel_entry(m.n_tank),
        previous_action_entry(m.n_action),
        *wheel_entries(m.spacecraft_config),
        *slosh_entries(m.task, m.n_pend),
    )


SPEC = TaskSpec(env_id="SloshGym/Pointing-v0", default_task="pointing", target=records.ATTITUDE, burn=False,
                observation=observation)


class PointingEnv(SloshEnv):
    """
    ## Description

    Slew a spacecraft to a target attitude and hold it there. The default spacecraft is the
    `geo_sat_2000kg` preset: a 1500 kg hub, two spherical propellant tanks with two slosh
    pendulums each, a main engine and twelve RCS thrusters. The slosh masses keep moving and
    push the hub around; propellant burnt by the RCS thrusters drains the tanks and their slosh
    masses, which moves the centre of mass. The controller has to settle the hub anyway.

    What slosh does here: there is no gravity and no thrust, so nothing pulls a pendulum back
    to its rest axis. Each slosh mass is a free moving mass on its rod (it drifts, only the
    rod damping couples it to the hub); it exchanges momentum with the hub while the hub
    turns, but there is no slosh mode and no frequency for a controller to fight. For slosh
    as an oscillator inside the control bandwidth see `ThrustSteeringEnv`.
    Measured with the strongest classical baseline (`eigenaxis_slew`, each vehicle's best
    tuned gains; `python benchmarks/slosh_vs_rigid.py`, 100 held-out seeds, paired 95 % CI,
    the rigid reference with its slosh masses locked at rest; settling to 0.1 deg), slosh/rigid:
    settling time x1.00 [0.99, 1.00], RMS error x1.00 [1.00, 1.00]; only the final error grows,
    from 7e-7 to 1.1e-4 deg.

    ## Dynamics

    The physics core (`slosh_gym.dynamics`): a rigid hub with spherical-pendulum slosh masses,
    depleting tanks and thrusters, integrated by fixed-step RK4 (`integrator_dt`, default
    0.2 s) with the inputs held over each control period (`control_period`, default 0.2 s).
    There is no gravity or orbit: only the spacecraft's own forces and torques act.
    Numerical limit: a slosh mass m with damping D relaxes at the rate D / m, so a nearly
    empty tank (m below about D * integrator_dt / 2.8, ~0.1 kg at the defaults) makes RK4
    unstable, which shows as a runaway rate (ended by the rate bound); episodes that drain a
    tank need a smaller `integrator_dt` or `slosh: false`.

    ## Action Space

    `Box(-1, 1, (n,), float32)`, declared once per `action_mode` as a table of named entries
    (`slosh_gym.envs.task.ACTION_MODES`; `env.unwrapped.model.action` reads, writes and maps an
    entry by name, e.g. `action.write(a, "throttles", action.action_of("throttles", 0.0))`):

    | mode         | entries                       | physical input                                      |
    |--------------|-------------------------------|-----------------------------------------------------|
    | `torque`     | `torque_B` (3)                | torque L_B,i = a_i * max_torque_i [N m] about b_i   |
    | `thrusters`  | `throttles` (one per agent thruster) | throttle per `thruster_action` (below)       |
    | `both`       | `torque_B`, then `throttles`  | as above                                            |
    | `wheels`     | `wheel_torques` (one per reaction wheel) | motor torque u_k = a_k * max_torque_k [N m] of wheel k |
    | `rcs_torque` | `rcs_torque_B` (3)            | body torque allocated to the agent's thrusters (ThrustSteering-v1)|

    `thruster_action` (task field): `affine` (this env's default, v0 semantics), throttle =
    (a_k + 1) / 2, so -1 is off; `positive`, throttle = max(a_k, 0), so 0 is off and
    exploration noise about 0 leaves half the jets off instead of all at half throttle.
    The agent's thrusters are the spacecraft's thrusters whose names match the task's
    `thrusters` glob (default `"rcs_*"`), in the spacecraft's order
    (`env.unwrapped.model.agent_thruster_names`). Their propellant is real: it leaves the
    tanks that feed them. `wheels` needs a spacecraft with reaction wheels (e.g. the
    `geo_sat_2000kg_wheels` preset); the wheels' own limits (speed, friction) act in the
    dynamics, and nothing else torques the hub unless the task's `desaturation` is enabled:
    then, once a wheel's |speed| reaches `start_fraction` of its max speed, RCS couples about
    each body axis (thrusters matching `desaturation.thrusters`; pure torques, no net force)
    fire the torque -`gain` H_w against the wheels' momentum H_w (relative to B), and that torque
    is fed forward to the wheels (u_ff = G^+ L_rcs, added to the action's motor torques and
    bounded to `wheel_torque_fraction` of each wheel's max torque), so the momentum drains while
    the attitude is held; it stops when every wheel is at or below `stop_fraction`
    (`slosh_gym.envs.desaturation`). Actions outside [-1, 1] are clipped; a NaN or infinite
    component raises `ValueError` before anything is changed.

    ## Observation Space

    `Box(float32)` with finite bounds, declared once as a table of named entries (module
    function `observation`; `env.unwrapped.model.observation.read(obs, name)` reads an entry
    in physical units); T tanks, A action components, P slosh pendulums (default: 11
    components, T = 2, A = 3, no slosh block):

    | index      | observation                                                     | range   |
    |------------|-----------------------------------------------------------------|---------|
    | 0-2        | sigma_BR, attitude error (a)                                    | [-1, 1] |
    | 3-5        | omega_BR_B / max_rate, clipped (b)                              | [-1, 1] |
    | 6..5+T     | fuel fraction per tank: (its propellant + its slosh masses) / capacity | [0, 1] |
    | next A     | previous action, clipped (zeros after a reset)                  | [-1, 1] |
    | next W     | only with W reaction wheels: each wheel's speed / its max speed, clipped | [-1, 1] |
    | next 6P    | only with `observe_slosh`: per pendulum, rod direction, rod rate (c) | [-1, 1] |

    (a) The MRP of B relative to the target frame R for the short rotation (from the
    quaternion with q0 >= 0): tan(angle / 4) along the rotation axis, so |sigma_BR| <= 1.
    (b) omega_BR_B = omega_BN_B (R is fixed in N) [rad/s] divided by max_rate
    (`max_rate_deg_s`, default 5 deg/s, in rad/s).
    (c) The rod's unit vector in B, then its body-frame rate [1/s] divided by
    `slosh_rate_scale_deg_s` (default 10 deg/s, in rad/s) and clipped. This is privileged
    information (not measurable on a real spacecraft), meant for asymmetric critics.

    ## Rewards

    With theta the principal rotation angle of B from R [rad], omega = |omega_BR| [rad/s]:

    *r = w_att (1 - theta / pi) - w_rate (omega / max_rate)^2 - w_effort e - w_prop m
    + w_prec ln(pi / max(theta, floor)) / ln(pi / floor) + bonus [theta < tolerance]
    - penalty [unrecoverable]*

    - e: mean over the action of torque and wheel components a_i^2 and thruster throttles^2,
      in [0, 1];
    - m: propellant commanded to the agent's thrusters this step [kg],
      sum_k throttle_k F_max,k / (Isp_k g0) * control_period;
    - the precision term (`precision_weight`, `precision_floor_deg`) earns the same for each
      tenfold reduction of theta down to the floor, so it keeps paying below the bonus
      tolerance; it is in [0, w_prec];
    - [.] is 1 when the condition holds, else 0; "unrecoverable" is a termination below.

    Defaults (`task.reward`): w_att 1, w_rate 0.1, w_effort 0.01, w_prop 10 per kg, w_prec 0
    (floor 0.01 deg), bonus 1, tolerance 1 deg, penalty 10, so a step earns at most 2 (on
    target, at rest, no effort). Every term is in `info` as `reward_attitude`, `reward_rate`,
    `reward_effort`, `reward_propellant`, `reward_precision`, `reward_bonus`,
    `reward_termination`; they sum to the reward.

    ## Starting State

    Drawn from `self.np_random` at every reset (`task.initial`): a uniformly random target
    attitude R; B rotated from R by an angle uniform in [0, max_error_deg] (default 90) about
    a random axis; omega_BN_B of magnitude uniform in [0, max_rate_deg_s] (default 0.5 deg/s)
    along a random direction; each pendulum's angles phi, theta uniform in
    [-slosh_angle_deg, slosh_angle_deg] (default 20) and rates uniform in
    [-slosh_rate_deg_s, slosh_rate_deg_s] (default 2 deg/s). Domain randomisation
    (`task.randomization`, uniform ranges, each may be null): tank fill fractions, slosh
    masses, rod lengths and damping, hub inertia and CoM offset, max torque per axis and max
    thrust per thruster. The spacecraft config's translational state (r_BN_N, v_BN_N) is kept.
    `reset(seed=s)` makes the episode reproducible bit for bit.

    ## Episode End

    - Termination (unrecoverable, with the penalty): |omega_BN| > max_rate_deg_s
      (`info["termination"] == "rate_limit"`); in `thrusters` mode, every tank feeding the
      agent's thrusters is empty (`"propellant_exhausted"`).
    - Truncation: the time limit, 600 steps (120 s) by default (`max_episode_steps`, applied
      by `gymnasium.make`'s `TimeLimit` wrapper; the vector env applies it itself).

    ## Arguments

    ```python
    import gymnasium as gym
    import slosh_gym

    env = gym.make("SloshGym/Pointing-v0", render_mode=None, spacecraft=None, task=None, **overrides)
    ```

    - `spacecraft`: a preset name (`configs/spacecraft/`), a YAML path, a dict or a
      `SpacecraftConfig`; default: the task's (`geo_sat_2000kg`).
    - `task`: a task name (`configs/tasks/`: `pointing`, `pointing_easy`), a YAML path or a
      dict, merged over its `base` task (default `pointing`); `configs/tasks/pointing.yaml`
      documents every field.
    - `**overrides`: task fields, merged last; sections merge key by key, e.g.
      `action_mode="both", reward={"bonus": 2.0}, randomization={"inertia_scale": None}`.
    - `render_mode`: `"rgb_array"` (frames of the hub against the target frame, the tanks and
      the slosh masses; a fast 2-D projection) or `"human"` (the same in a matplotlib 3D window).

    Invalid values raise `ValueError` naming the field, e.g.
    `task.reward.rate_weight: must be >= 0 (got -1.0)`.

    ## Info

    Every step and reset: `attitude_error_deg` (theta in degrees), `rate_deg_s`
    (|omega_BR|), `propellant_used_kg` (since the reset, all thrusters), `slosh_angles_deg`
    (per pendulum: angle of the rod from its rest axis pHat_01). Steps add the reward terms,
    and `termination` (the reason) when they terminate. With `desaturation` enabled, also
    `desaturating` (1 while it fires, for this step's inputs) and `desaturation_propellant_kg`
    (commanded to its thrusters since the reset; it is in `propellant_used_kg` too, and not in
    the reward's propellant term, which counts the agent's thrusters). Diagnostics of the physics:
    `env.unwrapped.spacecraft.energy_momentum()`, `.mass_properties()`, `.slosh_positions()`.

    ## Version History

    * v0: Initial version. Later additions keep v0's defaults bit for bit: the
      `thruster_action` and `precision_*` task fields (defaults `affine` and 0) and the
      `reward_precision` info key (0 by default).
    * v1 (`PointingV1Env`, default task `pointing_v1`): the same dynamics, observation and
      starting state; in thruster modes throttle = max(a, 0) (`thruster_action: positive`, so
      action 0 is off instead of half throttle), RCS propellant costs 100 per kg (one thruster
      at full throttle 0.09 per step; v0: 10) and the precision term is on (w_prec 1, floor
      0.01 deg), so a policy keeps earning for error reductions below the 1 deg bonus
      tolerance. v0 stays registered with its semantics (the shipped `pointing_ppo` is a v0
      policy).
    """

    task_spec = SPEC


class PointingVectorEnv(SloshVectorEnv):
    """N ``PointingEnv`` spacecraft in one batch (``gym.make_vec("SloshGym/Pointing-v0")``)."""

    task_spec = SPEC


SPEC_V1 = replace(SPEC, env_id="SloshGym/Pointing-v1", default_task="pointing_v1")


class PointingV1Env(PointingEnv):
    """``PointingEnv`` with v1's default task ``pointing_v1`` (see its Version History)."""

    task_spec = SPEC_V1


class PointingV1VectorEnv(SloshVectorEnv):
    """N ``PointingV1Env`` spacecraft in one batch (``gym.make_vec("SloshGym/Pointing-v1")``)."""

    task_spec = SPEC_V1
