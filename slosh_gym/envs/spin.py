"""SloshGym/SpinNutation-v0: keep a spinning stage's nutation down while its propellant drains
the spin's energy (active nutation control); SloshGym/SpinNutationBurn-v0: the same through a
spinning burn of its main engine."""

from __future__ import annotations

import math
from collections.abc import Sequence

from slosh_gym.envs import records
from slosh_gym.envs.core import RPM, SloshEnv, TaskModel, TaskSpec
from slosh_gym.envs.observation import Entry, fuel_entry, previous_action_entry, slosh_entries
from slosh_gym.envs.vector import SloshVectorEnv


def observation(m: TaskModel) -> Sequence[Entry]:
    """SpinNutation-v0's observation table: what a flight computer has (rate gyros, the nutation
    estimated from them, the propellant gauges, its last command)."""
    spin = m.task.spin
    assert spin is not None, "SpinNutation's task has a spin section (TaskSpec.spin)"
    return (
        Entry("transverse_rate", 2, -1.0, 1.0, math.radians(spin.transverse_rate_scale_deg_s),
              "omega_1, omega_2 / transverse_rate_scale, clipped [rad/s]"),
        Entry("spin_rate", 1, -1.0, 1.0, spin.spin_rate_scale_rpm * RPM, "omega_3 / spin_rate_scale, clipped [rad/s]"),
        Entry("nutation_estimate", 1, 0.0, 1.0, math.radians(spin.max_nutation_deg),
              "atan(I_t |omega_t| / (I_3 omega_3)) / max_nutation, nominal inertia, clipped [rad]"),
        fuel_entry(m.n_tank),
        previous_action_entry(m.n_action),
        *slosh_entries(m.task, m.n_pend),
    )


SPEC = TaskSpec(env_id="SloshGym/SpinNutation-v0", default_task="spin_nutation", target=records.SPIN_AXIS,
                burn=False, spin=True, observation=observation)


class SpinNutationEnv(SloshEnv):
    """
    ## Description

    Active nutation control of a spinning upper stage. The default spacecraft, the `spin_stage`
    preset (docs/presets.md), spins at 45-90 rpm about b3, its axis of least inertia (a prolate
    vehicle: I_3 / I_t = 0.185). A rigid body spinning so keeps its nutation angle, the angle
    between b3 and the angular momentum H, for ever; the liquid of its main tank does not: it
    moves in the body and dissipates energy, and at constant |H| a prolate spinner loses energy
    only by tilting further from H, so the nutation grows exponentially (the energy-sink
    instability). Uncontrolled, 2 deg become ~9 deg in 300 s at the preset's nominal damping
    (time constant 210 s); randomised damping, fill and spin rate make the time constant
    ~40-750 s between episodes. The agent fires four 10 N axial thrusters, two couples of
    +-22 N m about b2, to keep the nutation small on as little hydrazine as it can.

    With `slosh: false` the same vehicle has its slosh masses locked at rest: its nutation
    stays constant (to < 1e-3 deg over the episode), so any growth is the liquid's doing.
    Measured with the classical ANC (`anc`, `agents/baselines/nutation.py`; each vehicle's gains from its
    own search, `python benchmarks/slosh_vs_rigid.py --episodes 40 --env
    SloshGym/SpinNutation-v0`, 40 held-out seeds, paired 95 % CI), slosh/rigid: propellant
    x1.76 [1.67, 1.86] (54.3 / 30.9 g per 600 s). The rigid vehicle spends its hydrazine on the
    capture and nothing after (its search stops the capture at 0.4 deg, so its nutation RMS is
    the larger, x0.54); the sloshing one keeps firing in a limit cycle of its deadband. With the
    sloshing vehicle's gains on both: propellant x1.43 [1.36, 1.50], nutation RMS x1.22
    [1.19, 1.25], final nutation x2.02 [1.81, 2.25].

    ## Dynamics

    The physics core (`slosh_gym.dynamics`): a rigid hub, a spherical main tank whose liquid is
    thrown against the wall by the spin (70 % of it rigid propellant, 30 % three spherical
    pendulums hinged at the tank centre with radial rods, damped), a hydrazine tank feeding the
    thrusters, in zero gravity (coast). RK4 with `integrator_dt` 0.0025 s (Omega dt = 0.024 rad
    at 90 rpm) and the inputs held over each `control_period` of 0.02 s (8 RK4 steps; 33-67
    control steps per spin revolution). Over an uncontrolled 600 s episode the energy lost
    equals the pendulums' damping work to ~6e-10 relative and the angular momentum drifts by
    ~2e-7 relative (at 0.005 s: 7e-8 and 3e-6, measured on one episode whose nutation grew
    past 30 deg).

    ## Action Space

    `Box(-1, 1, (4,), float32)`: the throttles of `anc_p1`, `anc_p2`, `anc_m1`, `anc_m2`
    (`thruster_action: positive`, throttle = max(a, 0)). `anc_p1` + `anc_p2` at full throttle
    is a +22 N m couple about b2 with no net force, `anc_m1` + `anc_m2` a -22 N m couple; any
    other combination adds a force along b3 (the stage accelerates, which the coast allows).
    The agent's thrusters are `task.thrusters` (`"anc_*"`); the other action modes of
    `PointingEnv` work too (`action_mode: torque` gives ideal body torques).

    ## Observation Space

    `Box(float32)` (`env.unwrapped.model.observation.read(obs, name)` reads an entry in
    physical units); 10 components by default:

    | index | observation | range |
    |-------|-------------|-------|
    | 0-1 | omega_1, omega_2 / `transverse_rate_scale_deg_s` (30 deg/s), clipped | [-1, 1] |
    | 2 | omega_3 / `spin_rate_scale_rpm` (120 rpm), clipped | [-1, 1] |
    | 3 | estimated nutation / `max_nutation_deg` (a) | [0, 1] |
    | 4-5 | fuel fraction per tank (main, hydrazine) | [0, 1] |
    | 6-9 | previous action (zeros after a reset) | [-1, 1] |
    | next 18 | only with `observe_slosh`: per pendulum, rod direction, rod rate (privileged) | [-1, 1] |

    (a) atan(I_t |omega_t| / (I_3 omega_3)) with the nominal vehicle's inertia about the CoM
    (exact for a rigid axisymmetric body): what a flight computer computes from its rate gyros.
    The spin rate is observed apart from the transverse rates, so neither is clipped by the
    other's scale, and no observation or termination bound applies to the spin.

    ## Optional realism (off by default)

    - Rate-gyro errors (`gyro`): the observed rates, and the nutation estimate computed from
      them, are the true omega_BN_B plus white noise of `noise_deg_s` per axis and sample (one
      per control period; 0.05 deg/s at 20 ms is an angle random walk of 0.42 deg/sqrt(h)) and a
      bias that random-walks from zero at reset by `bias_walk_deg_s_per_sqrt_s` * sqrt(period)
      per step; reward, termination and info keep the true rates. The noise is keyed by the
      reset's last draw from the env's seeded generator: a seed gives the same noise in a single
      env and in any row of a batch. Task `spin_nutation_gyro`: 0.05 deg/s and 5e-4 deg/s/sqrt(s),
      a consumer-grade MEMS gyro (docs/presets.md gives the sources).
    - Minimum impulse bit (`minimum_impulse_bit` [N s]): an agent thruster whose impulse in a
      control period (throttle * period * thrust) is below it fires nothing; a larger one fires as
      commanded. Task `spin_nutation_mib`: 0.05 N s, a 5 ms pulse of a 10 N thruster (an
      assumption; docs/presets.md).

    The ANC on the sloshing vehicle with / without each (`python benchmarks/spin_realism.py
    --episodes 40`, 40 held-out seeds, paired 95 % CI; shipped gains `anc`):

    | realism | propellant | nutation RMS | peak nutation after 60 s |
    |---------|------------|--------------|--------------------------|
    | gyro (`spin_nutation_gyro`) | x1.29 [1.11, 1.55] (70.1 / 54.3 g) | x0.94 [0.92, 0.95] | x0.37 [0.34, 0.40] |
    | gyro, re-tuned `anc@anc_gyro` | x1.07 [1.00, 1.17] (58.4 / 54.3 g) | x0.94 [0.92, 0.96] | x0.38 [0.33, 0.43] |
    | MIB (`spin_nutation_mib`) | x1.00 [1.00, 1.00] | x1.00 [1.00, 1.00] | x1.00 [1.00, 1.00] |

    The noise holds the estimate above the ANC's 0.05 deg off-threshold (its floor is ~0.054 deg
    at 60 rpm), so the deadband seldom opens and the ANC keeps firing on noise: more propellant
    for a lower nutation (0.058 against 0.156 deg peak after the capture). Its search under the
    noise (`python benchmarks/tune_baselines.py spin_gyro --seeds 8`) raises the off-threshold to
    0.1 deg (`anc_gyro`): +7 % propellant instead of +29 %. The MIB never binds
    on the ANC, which fires whole control periods at full throttle (0.19-0.21 N s per thruster);
    it binds on a policy that throttles below ~0.25.

    ## Rewards

    With theta the nutation angle (between b3 and H about the system CoM; `info["attitude_error_deg"]`) and
    theta_max = `max_nutation_deg`:

    *r = w_att (1 - theta / theta_max) + w_prec ln(theta_max / max(theta, floor)) / ln(theta_max / floor)
    - w_prop m - w_rate (|omega_t| / max_rate)^2 - w_effort e + bonus [theta < tolerance] - penalty [nutation limit]*

    Defaults: w_prec 1 (floor 0.01 deg: 0.71 per step at 0.1 deg, 0.42 at 1 deg, 0 at
    theta_max), w_prop 100 per kg of hydrazine commanded (a couple costs 0.019 per step),
    penalty 100, the other weights 0. The terms are in `info` as for `PointingEnv`.

    ## Starting State

    At every reset (`task.spin`, drawn after the randomisation): spin rate omega_3 uniform in
    [45, 90] rpm, nutation angle theta uniform in [1, 3] deg, its phase (the direction of H's
    transverse part from b1) uniform in [0, 360) deg; the body rates are solved from
    I_C omega = H for the drawn vehicle, so theta is exact. The slosh masses start at rest in
    B (rods radial). Domain randomisation: tank fills 0.35-0.9 (the ring masses stay 30 % of
    the main tank's liquid, at the preset's rod length), pendulum damping x0.5-5 (zeta
    0.01-0.1 at 60 rpm), thrust x0.95-1.05; the hub stays axisymmetric (no inertia or CoM
    randomisation), so the rigid reference's nutation is a constant of its motion. Measured
    time constants at the corners of these ranges (uncontrolled, theta0 2 deg): 743 s at
    damping x0.5 and fill 0.35 (742 s at 90 rpm), 309 s at x0.5 and 0.9, 94 s at x5 and 0.35,
    40 s at x5 and 0.9.

    ## Episode End

    - Termination (with the penalty): the nutation exceeds `max_nutation_deg` (30 deg,
      `info["termination"] == "nutation_limit"`); the transverse rate |omega_t| exceeds
      `max_rate_deg_s` (120 deg/s, `"rate_limit"`; the spin never counts); the hydrazine tank
      is empty (`"propellant_exhausted"`).
    - Truncation: 30000 steps (600 s of coast).

    ## Arguments

    ```python
    env = gym.make("SloshGym/SpinNutation-v0", spacecraft=None, task=None, **overrides)
    ```

    As for `PointingEnv`; the default task is `spin_nutation` (configs/tasks/
    spin_nutation.yaml documents every field), e.g. `spin={"spin_rate_rpm": [60, 60]}`,
    `randomization={"slosh_damping_scale": [1, 1]}` or `slosh=False` (the rigid reference).

    ## Info

    Every step and reset: `attitude_error_deg` (the nutation theta: the error of what this task
    steers, b3 onto H), `rate_deg_s` (|omega_t|, the transverse rate), `propellant_used_kg`,
    `slosh_angles_deg`; steps add the reward terms and `termination`.

    ## Version History

    * v0: Initial version (coast; the spinning burn is `SpinNutationBurnEnv`).
    """

    task_spec = SPEC


class SpinNutationVectorEnv(SloshVectorEnv):
    """N ``SpinNutationEnv`` spacecraft in one batch (``gym.make_vec("SloshGym/SpinNutation-v0")``)."""

    task_spec = SPEC


SPEC_BURN = TaskSpec(env_id="SloshGym/SpinNutationBurn-v0", default_task="spin_nutation_burn",
                     target=records.SPIN_AXIS, burn=True, spin=True, observation=observation)


class SpinNutationBurnEnv(SpinNutationEnv):
    """
    ## Description

    `SpinNutationEnv` through a spinning burn: the `spin_stage`'s 1000 N main engine
    (`task.burn.engine`, Isp 290 s, fed from the main tank) fires for the whole episode
    (`task.burn.duration`, 100 s: 35.16 kg of the main tank's propellant, 0.66 m/s^2 at the
    start) with its thrust line 5 mm off the spin axis, a 5 N m torque about b2 that turns with
    the body. The thrust tilts the ring pendulums aft of their radial rest (by
    a / (Omega^2 k) = 0.045 rad at 60 rpm) and drains them with their tank. Uncontrolled at the
    nominal damping, fill and 60 rpm from 2 deg, the sloshing vehicle ends the burn at 3.19 deg,
    its rigid reference at 1.95 deg (the misalignment torque's doing). The agent keeps the
    nutation down with the same four ANC thrusters.

    ## Dynamics, Action Space, Observation Space, Rewards, Starting State

    As `SpinNutationEnv` (same observation and reward; the engine's propellant is not in the
    reward's propellant term, which counts the agent's thrusters, but is in
    `propellant_used_kg`). The starting state adds the engine firing from the reset.

    ## Episode End

    - Termination: as `SpinNutationEnv`, plus the burn's end (`"burn_complete"`, no penalty)
      and an empty main tank (`"propellant_exhausted"`).
    - Truncation: 5000 steps (the burn's 100 s).

    ## Arguments

    `gym.make("SloshGym/SpinNutationBurn-v0", ...)`, default task `spin_nutation_burn`
    (configs/tasks/spin_nutation_burn.yaml: `spin_nutation` with a `burn` section).

    ## Version History

    * v0: Initial version.
    """

    task_spec = SPEC_BURN


class SpinNutationBurnVectorEnv(SloshVectorEnv):
    """N ``SpinNutationBurnEnv`` spacecraft in one batch (``gym.make_vec("SloshGym/SpinNutationBurn-v0")``)."""

    task_spec = SPEC_BURN
