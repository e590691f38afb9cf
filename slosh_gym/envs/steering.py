"""SloshGym/ThrustSteering-v0 and -v1: steer the thrust axis through commanded direction steps
while the main engine fires and the propellant sloshes (v1: torque actions allocated to the RCS)."""

from __future__ import annotations

from dataclasses import replace

from slosh_gym.envs import burn, records
from slosh_gym.envs.core import DIAGNOSTICS, SloshEnv, TaskSpec
from slosh_gym.envs.vector import SloshVectorEnv

SPEC = TaskSpec(env_id="SloshGym/ThrustSteering-v0", default_task="thrust_steering", target=records.THRUST_AXIS,
                burn=True, steering=True, observation=burn.observation,
                diagnostics=(*DIAGNOSTICS, "delta_v_achieved", "delta_v_loss", "manoeuvre"))
SPEC_V1 = replace(SPEC, env_id="SloshGym/ThrustSteering-v1", default_task="thrust_steering_v1")


class ThrustSteeringEnv(SloshEnv):
    """
    ## Description

    Thrust-vector steering of a kick stage. The main engine (`task.burn.engine`, default the
    150 N `main_engine` of the `kick_stage` preset, along +b3) fires for the whole episode
    (`task.burn.duration`, default 60 s) while the commanded thrust direction steps: by
    15 deg at t = 10 s and by another 15 deg at t = 30 s (`task.steering.manoeuvres`), both
    about one axis normal to the initial direction (drawn at every reset), like a pitch
    programme. The agent turns the vehicle with its 12 RCS thrusters to follow.

    This is the task where slosh changes the control problem. The thrust acceleration
    a = F / m gives each slosh pendulum a restoring force, so it is an oscillator of angular
    frequency sqrt(a / l): for the default spacecraft 150 N / 1940.5 kg = 0.0773 m/s^2 and
    the first-mode rod l = 0.331 m give sqrt(a / l) = 0.48 rad/s (a 13 s period), inside the
    bandwidth an RCS attitude loop needs to follow a 15 deg step within tens of seconds. The
    pendulum carries 18 % of the vehicle's mass and hangs from a hinge 1.2 m ahead of the
    CoM, so its swing pushes the thrust axis around; every slew excites it.

    Measured with the strongest classical baselines (`python benchmarks/slosh_vs_rigid.py`,
    100 held-out seeds, paired 95 % CI, settling to 0.1 deg; full-authority RCS allocation; the
    rigid reference with its slosh masses locked at rest): the best baseline for the sloshing
    vehicle (`mrp_pd_ff`, MRP-PD + engine feed-forward; input shaping settles later) on both
    vehicles leaves x3.98 [3.60, 4.39] the residual error per manoeuvre with slosh (0.0239 /
    0.0060 deg), settling x1.00 [1.00, 1.00]; against the best for the rigid vehicle
    (`steering_rigid`, tuned for settling, which it does x1.06 [1.01, 1.11] faster on 2.0x the
    propellant, less precisely): residual x0.65 [0.57, 0.75].

    ## Dynamics

    As `PointingEnv`: the physics core (`slosh_gym.dynamics`), RK4 at `integrator_dt`
    (default 0.2 s), inputs held over each `control_period` (default 0.2 s), no gravity.
    The engine's throttle is `task.burn.throttle` for the whole episode; its propellant and
    the RCS's leave the one tank, which drains the slosh mass with it.

    ## Action Space

    `Box(-1, 1, (n,), float32)`. The default mode is `thrusters`: one component per RCS
    thruster (`thrusters: "rcs_*"`, 12), with throttle = max(a_k, 0) (`thruster_action:
    positive`): action 0 commands zero thrust, so the all-zero action is all-off and a policy
    that does nothing wastes nothing. (`thruster_action: affine` gives v0's (a + 1) / 2.)
    `torque` and `both` modes are as in `PointingEnv`. Actions outside [-1, 1] are clipped;
    NaN or infinite components raise `ValueError`.

    ## Observation Space

    `Burn-v0`'s table (`env.unwrapped.model.observation`; read entries by name with
    `.read(obs, name)`), default 20 components with T = 1 tank, A = 12 thrusters:

    | entry                 | size | observation                                               | range  |
    |-----------------------|------|-----------------------------------------------------------|--------|
    | `commanded_direction` | 3    | the current commanded thrust direction in B, unit vector  | [-1, 1] |
    | `rate`                | 3    | omega_BN_B / max_rate (`max_rate_deg_s`, default 5 deg/s), clipped | [-1, 1] |
    | `fuel`                | T    | per tank: (its propellant + its slosh masses) / capacity  | [0, 1] |
    | `burn_remaining`      | 1    | burn time remaining / duration                            | [0, 1] |
    | `previous_action`     | A    | previous action, clipped (zeros after a reset)            | [-1, 1] |
    | `slosh`               | 6P   | privileged, only with `observe_slosh`: rod direction, rod rate | [-1, 1] |

    Everything but `slosh` is what a flight computer has (attitude and rate from its
    sensors, the guidance command, gauged propellant, its own last command).

    ## Rewards

    With theta the angle between the thrust axis and the current commanded direction [rad]:

    *r = w_att (1 - theta / pi) - w_rate (omega / max_rate)^2 - w_effort e - w_prop m
    + w_prec ln(pi / max(theta, floor)) / ln(pi / floor) + bonus [theta < tolerance]
    - penalty [unrecoverable]*

    with e and m as in `PointingEnv` (m: RCS propellant commanded this step [kg]). Defaults:
    w_prop 50 per kg (one RCS thruster at full throttle costs 0.18 per step, all twelve more
    than the attitude term can earn), w_prec 1 with floor 0.01 deg (each tenfold reduction of
    the error earns the same, down to 0.01 deg), bonus 1 below 0.5 deg, the rest as Pointing.
    Every term is in `info` (`reward_*`).

    ## Starting State

    As `BurnEnv`, with the thrust axis within 1 deg of the initial commanded direction, body
    rates up to 0.05 deg/s, slosh angles up to 2 deg and rates up to 0.2 deg/s; the turn
    axis of the manoeuvres is a uniformly random direction normal to the initial command.
    Randomised: tank fill in [0.7, 0.9] of capacity, slosh mass and rod length within 10 %,
    damping, hub inertia, hub CoM offset up to 5 mm per axis, thrust within 5 %.

    ## Episode End

    - Termination: the burn is complete (300 steps by default, `"burn_complete"`, no
      penalty); or, with the penalty, |omega_BN| > max_rate_deg_s (`"rate_limit"`) or the
      tank is empty (`"propellant_exhausted"`).
    - Truncation: the time limit of 1000 steps (`max_episode_steps`).

    ## Arguments

    ```python
    env = gym.make("SloshGym/ThrustSteering-v0", render_mode=None, spacecraft=None, task=None, **overrides)
    ```

    As `BurnEnv`; the default task is `thrust_steering` (`configs/tasks/thrust_steering.yaml`,
    based on `burn`). A task for this env needs a `burn` section and a `steering` section:
    `manoeuvres`, 1 to 8 entries `{time, angle_deg}` in time order, each time a whole number of
    control periods before the end of the burn, each angle in [-90, 90] deg.

    ## Info

    As `PointingEnv` (`attitude_error_deg` is theta), plus every step and reset:
    `delta_v_achieved` (|v_C - v_C0| [m/s]), `delta_v_loss` (the share of the delta-V gained
    that did not go along the commanded direction of its step, as in `BurnEnv`) and `manoeuvre`
    (how many manoeuvres have started). The headline metric is `delta_v_loss`, what the
    steering costs the burn; then per manoeuvre the settling time after each step and the
    residual error before the next (`agents.evaluation.rollout`); the whole-episode RMS error is
    dominated by the commanded steps themselves.

    ## Version History

    * v0: Initial version.
    * v1: `ThrustSteeringV1Env`, the agent commands a body torque that the env allocates to the RCS.
    """

    task_spec = SPEC


class ThrustSteeringV1Env(ThrustSteeringEnv):
    """
    ## Description

    `ThrustSteering-v0`'s task (the same vehicle, burn, manoeuvres, reward, starting state and
    randomisation), with the action a body torque instead of twelve throttles: the env
    allocates it to the RCS as flight software does, so a policy learns attitude control, not
    thruster allocation.

    ## Action Space

    `Box(-1, 1, (3,), float32)` (`action_mode: rcs_torque`): the torque command
    L_i = a_i * s_i about body axis i, with s a share (`rcs_torque_fraction`, default 0.55) of the
    RCS's pure-torque authority about the nominal centre of mass (the couples' (144, 144, 64) N m
    for `kick_stage`), so s = (79.2, 79.2, 35.2) N m (`env.unwrapped.model.rcs_torque_scale`): the
    torque limit of the classical baseline's search (`mrp_pd_ff`, 79 N m; 110 and 140 N m trip
    the rate limit). Each step the env allocates L to the thrusters (`task.thrusters`) about the
    current centre of mass with the classical baselines' allocator (`slosh_gym.allocation`, the
    compiled `slosh_gym.envs.actuation.allocate_rcs`): met exactly inside the envelope, scaled
    down with its direction kept outside it, at least propellant, from the thrusters' nominal
    positions, thrust and flow (a randomised thrust scale makes the delivered torque differ,
    as on a real vehicle). The propellant is real: the allocated throttles drain the tank.

    ## Observation Space

    As v0, with `previous_action` the previous torque action (3 components), so 11 components.

    ## Rewards

    As v0; the effort term e is the mean of the squared torque actions (the throttles' cost is
    the propellant term).

    ## Version History

    * v1: Initial version (torque actions allocated to the RCS).
    """

    task_spec = SPEC_V1


class ThrustSteeringVectorEnv(SloshVectorEnv):
    """N ``ThrustSteeringEnv`` spacecraft in one batch (``gym.make_vec("SloshGym/ThrustSteering-v0")``)."""

    task_spec = SPEC


class ThrustSteeringV1VectorEnv(SloshVectorEnv):
    """N ``ThrustSteeringV1Env`` spacecraft in one batch (``gym.make_vec("SloshGym/ThrustSteering-v1")``)."""

    task_spec = SPEC_V1
