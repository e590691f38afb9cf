"""SloshGym/PitchProgram-v0 and -v1: follow a guidance pitch programme (constant-rate turns of the
commanded thrust direction) while the main engine fires and the propellant sloshes (v1: torque
actions allocated to the RCS)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from slosh_gym.envs import burn, records
from slosh_gym.envs.core import DIAGNOSTICS, SloshEnv, TaskModel, TaskSpec
from slosh_gym.envs.observation import Entry, rate_entry
from slosh_gym.envs.vector import SloshVectorEnv


def observation(m: TaskModel) -> Sequence[Entry]:
    """PitchProgram-v0's observation table: Burn-v0's with the guidance's commanded rate after
    the commanded direction."""
    rate = rate_entry(m.task)
    commanded_rate = Entry("commanded_rate", 3, -1.0, 1.0, rate.scale,
                           "the guidance's angular rate of the commanded direction in B / max_rate, clipped [rad/s]")
    first, *rest = burn.observation(m)
    return (first, commanded_rate, *rest)


SPEC = TaskSpec(env_id="SloshGym/PitchProgram-v0", default_task="pitch_program", target=records.THRUST_AXIS,
                burn=True, steering=True, observation=observation,
                diagnostics=(*DIAGNOSTICS, "delta_v_achieved", "delta_v_loss", "manoeuvre"))
SPEC_V1 = replace(SPEC, env_id="SloshGym/PitchProgram-v1", default_task="pitch_program_v1")


class PitchProgramEnv(SloshEnv):
    """
    ## Description

    A kick stage flying a guidance pitch programme during its burn. The main engine
    (`task.burn.engine`, default the 150 N `main_engine` of the `kick_stage` preset, along
    +b3) fires for the whole episode (`task.burn.duration`, default 60 s) while the commanded
    thrust direction turns continuously, in constant-rate segments like a launcher's pitch
    programme (`task.steering.manoeuvres` with a `duration`): 15 deg at 0.75 deg/s from
    t = 5 s, 5 deg at 0.5 deg/s from t = 25 s, then back by 10 deg at 1 deg/s from t = 40 s
    (a reversal) and a hold to the end of the burn, all about one axis normal to the initial
    direction (drawn at every reset). The agent follows with its 12 RCS thrusters; the
    guidance's commanded rate is observed, as a flight computer has its guidance's rate.

    The thrust acceleration a = F / m gives each slosh pendulum a restoring force, so it is an
    oscillator of angular frequency sqrt(a / l): for the default spacecraft 150 N / 1940.5 kg
    = 0.0773 m/s^2 and the first-mode rod l = 0.331 m give sqrt(a / l) = 0.48 rad/s (a 13 s
    period), inside the bandwidth an RCS loop needs to track the programme. Each change of the
    commanded rate is a step of angular acceleration of the tracking vehicle, which swings the
    pendulum (18 % of the vehicle's mass, hinged 1.2 m ahead of the CoM), and its swing pushes
    the thrust axis off the programme while the programme runs.

    Measured with the strongest classical baselines (`python benchmarks/slosh_vs_rigid.py --env
    SloshGym/PitchProgram-v0`, 100 held-out seeds, paired 95 % CI, the rigid reference with its
    slosh masses locked at rest): the best baseline for the sloshing vehicle
    (`mrp_pd_ff@pitch_slosh`: MRP-PD + engine, rate and angular-acceleration feed-forward,
    w_c = 0.85 rad/s; input shaping lags the ramps) is also the best for its rigid reference
    (`pitch_rigid` has the same gains), both from a gain search that keeps only loops ending
    every burn settled, at the RCS's full 140 N m (on the rigid vehicle w_c = 1.0 rad/s leaves 2
    of 20 tuning burns still turning at z = 0.8, all 20 at z = 1): programme RMS error x1.01
    [1.01, 1.01] (0.0961 / 0.0952 deg), peak x0.99 [0.99, 1.00], final error x6.71 [6.04, 7.45]
    (0.0399 / 0.0060 deg).
    While the programme runs, the error of both vehicles is mostly the lag after each change of
    the commanded rate, which the RCS torque bounds; at the bandwidth both vehicles' searches
    keep, slosh shows at the end of the hold, where the swinging mass leaves the sloshing vehicle
    ~7x the rigid one's error.

    ## Dynamics

    As `ThrustSteeringEnv`: the physics core (`slosh_gym.dynamics`), RK4 at `integrator_dt`
    (default 0.2 s), inputs held over each `control_period` (default 0.2 s), no gravity; the
    engine at `task.burn.throttle` for the whole episode, its propellant and the RCS's leaving
    the one tank, which drains the slosh mass with it.

    ## Action Space

    As `ThrustSteeringEnv`: `Box(-1, 1, (12,), float32)`, one component per RCS thruster
    (`thrusters: "rcs_*"`), throttle = max(a_k, 0) (`thruster_action: positive`, action 0 is
    off). Actions outside [-1, 1] are clipped; NaN or infinite components raise `ValueError`.

    ## Observation Space

    `Burn-v0`'s table with `commanded_rate` after `commanded_direction`
    (`env.unwrapped.model.observation`; read entries by name with `.read(obs, name)`),
    default 23 components with T = 1 tank, A = 12 thrusters:

    | entry                 | size | observation                                               | range  |
    |-----------------------|------|-----------------------------------------------------------|--------|
    | `commanded_direction` | 3    | the current commanded thrust direction in B, unit vector  | [-1, 1] |
    | `commanded_rate`      | 3    | guidance rate of that direction (next period) in B / max_rate, clipped | [-1, 1] |
    | `rate`                | 3    | omega_BN_B / max_rate (`max_rate_deg_s`, default 5 deg/s), clipped | [-1, 1] |
    | `fuel`                | T    | per tank: (its propellant + its slosh masses) / capacity  | [0, 1] |
    | `burn_remaining`      | 1    | burn time remaining / duration                            | [0, 1] |
    | `previous_action`     | A    | previous action, clipped (zeros after a reset)            | [-1, 1] |
    | `slosh`               | 6P   | privileged, only with `observe_slosh`: rod direction, rod rate | [-1, 1] |

    `commanded_rate` is zero outside the ramps. Everything but `slosh` is what a flight
    computer has (attitude and rate from its sensors, the guidance's command and rate, gauged
    propellant, its own last command).

    ## Rewards

    As `ThrustSteeringEnv`, with theta the angle between the thrust axis and the current
    commanded direction [rad]:

    *r = w_att (1 - theta / pi) - w_rate (omega / max_rate)^2 - w_effort e - w_prop m
    + w_prec ln(pi / max(theta, floor)) / ln(pi / floor) + bonus [theta < tolerance]
    - penalty [unrecoverable]*

    with the same defaults (w_prop 50 per kg of RCS propellant, w_prec 1 with floor
    0.01 deg, bonus 1 below 0.5 deg). Every term is in `info` (`reward_*`).

    ## Starting State

    As `ThrustSteeringEnv`: the thrust axis within 1 deg of the initial commanded direction,
    body rates up to 0.05 deg/s, slosh angles up to 2 deg and rates up to 0.2 deg/s, a turn
    axis uniformly random normal to the initial command; randomised tank fill in [0.7, 0.9]
    of capacity, slosh mass and rod length within 10 %, damping, hub inertia, hub CoM offset
    up to 5 mm per axis, thrust within 5 %.

    ## Episode End

    As `ThrustSteeringEnv`: the episode terminates when the burn is complete (300 steps by
    default, `"burn_complete"`), or with the penalty on a rate beyond max_rate_deg_s or an empty
    tank; the time limit of 1000 steps truncates it.

    ## Arguments

    ```python
    env = gym.make("SloshGym/PitchProgram-v0", render_mode=None, spacecraft=None, task=None, **overrides)
    ```

    As `ThrustSteeringEnv`; the default task is `pitch_program`
    (`configs/tasks/pitch_program.yaml`, based on `thrust_steering`). A task for this
    env needs a `burn` and a `steering` section: `manoeuvres`, 1 to 8 entries
    `{time, angle_deg, duration}` in time order: the commanded direction turns by
    angle_deg * clip((t - time) / duration, 0, 1) (a step at `time` for `duration` 0, the
    default); times and durations are whole numbers of control periods, a manoeuvre starts no
    earlier than the ramp before it ends, and each ramp ends before the end of the burn.

    ## Info

    As `ThrustSteeringEnv` (`attitude_error_deg` is theta; `delta_v_achieved`; `delta_v_loss`;
    `manoeuvre`: how many segments of the programme have started). The headline metric is
    `delta_v_loss`, measured from the CoM's velocity over the whole burn; then the programme's
    tracking error: the RMS and the peak of theta from the start of the first ramp to the end
    of the burn (`agents.evaluation.manoeuvres.programme_metrics`). The two agree: a thrust-axis error
    theta wastes the fraction 1 - cos(theta) ~ theta^2 / 2 of the thrust, so the steering
    loss is mean(theta^2) / 2 = RMS^2 / 2.

    ## Version History

    * v0: Initial version.
    * v1: `PitchProgramV1Env`, the agent commands a body torque that the env allocates to the RCS.
    """

    task_spec = SPEC


class PitchProgramV1Env(PitchProgramEnv):
    """
    ## Description

    `PitchProgram-v0`'s task (the same vehicle, burn, pitch programme, reward, starting state and
    randomisation), with the action a body torque instead of twelve throttles: the env allocates
    it to the RCS as flight software does during a burn, with couples only, so a policy learns
    attitude control, not thruster allocation (as `ThrustSteering-v1` does for `ThrustSteering-v0`),
    and the RCS does not push the vehicle off its path.

    ## Action Space

    `Box(-1, 1, (3,), float32)` (`action_mode: rcs_torque`): the torque command L_i = a_i * s_i
    about body axis i, with s the share `rcs_torque_fraction` (default 140 / 144) of the RCS's
    pure-torque authority about the nominal centre of mass (the couples' (144, 144, 64) N m for
    `kick_stage`), so s = (140, 140, 62.2) N m (`env.unwrapped.model.rcs_torque_scale`): the
    140 N m torque limit of the strongest classical baseline's gain search
    (`mrp_pd_ff@pitch_slosh`). Each step the env allocates L to the thrusters about the current
    centre of mass with the classical baselines' allocator (`slosh_gym.allocation`) and a net RCS
    force of zero (`rcs_zero_force: true`: couples only): met exactly inside the envelope, scaled
    down with its direction kept outside it, at least propellant, from the thrusters' nominal
    positions, thrust and flow. The allocated throttles drain the tank.

    Why couples: the least-propellant allocation of a torque alone fires single thrusters about
    the offset CoM, and their side force is what the burn loses. For `mrp_pd_ff@pitch_slosh` so
    allocated (`rcs_zero_force: false`) the delta-V lost is 0.053 % (100 episodes, seeds
    60000..60099), nearly all of it the RCS's side force ((F_side / F)^2 / 2 over the burn: 0.061 %
    of 0.064 % on 5 of them) and almost none its thrust-axis error (0.0002 %); with couples only
    it loses 0.0005 % for 0.011 kg more propellant (3.039 against 3.028 kg, the engine's included).

    ## Observation Space

    As v0, with `previous_action` the previous torque action (3 components), so 14 components.

    ## Rewards

    As v0; the effort term e is the mean of the squared torque actions (the throttles' cost is
    the propellant term).

    ## Version History

    * v1: Initial version (torque actions allocated to the RCS).
    """

    task_spec = SPEC_V1


class PitchProgramVectorEnv(SloshVectorEnv):
    """N ``PitchProgramEnv`` spacecraft in one batch (``gym.make_vec("SloshGym/PitchProgram-v0")``)."""

    task_spec = SPEC


class PitchProgramV1VectorEnv(SloshVectorEnv):
    """N ``PitchProgramV1Env`` spacecraft in one batch (``gym.make_vec("SloshGym/PitchProgram-v1")``)."""

    task_spec = SPEC_V1
