"""Compiled per-step logic of the environments: action -> inputs, observation, reward.

Each function works on one spacecraft; the ``*_batch`` versions run it over the rows of a
batch. The single environments and the vector environment call the same functions, so the
logic exists once: ``step`` (``step_one``, ``step_batch``) is a whole env step in one compiled
call — apply_action, desaturate, the RK4 sub-steps, evaluate — over scratch the env owns
(``step_scratch_size``), so a step allocates nothing. A new observable, reward term or
termination code is a change to ``evaluate``'s helpers (``OBSERVABLES``, ``reward``,
``termination``) alone. Arrays per spacecraft: ``p, ip, x, u`` of the core, ``a`` (the clipped
action), ``obs`` (float32), ``slosh`` (each pendulum's rod angle from its rest axis [deg]);
records (numpy structured scalars, fields by name): ``ep`` (this episode's values,
``EPISODE``) and ``out`` (reward, its terms and the diagnostics, ``OUTPUT``: its field
names are the info keys). Task constants: ``tc``, a one-element ``TASK`` array (a record
array, since numba's parallel kernels take records only inside arrays), ``agent_thr``
(indices of the thrusters the agent throttles) and ``rest`` (each pendulum's rest axis
pHat_01 in B, flattened).

The observation is written entry by entry at the offsets ``tc["o_<entry>"]`` (-1: not
observed) that the task's observation table (``slosh_gym.envs.observation``) sets: a task
chooses and orders the entries of ``OBSERVABLES``, the kernels never assume an order. Likewise
the action: its entries (of ``ACTUATIONS``) sit at the offsets ``tc["a_<entry>"]`` (-1: not in
the action) that the action table (``slosh_gym.envs.action``) sets, and each component drives the
input ``u[tc["action_u"][k]]``, an offset the table takes from the layout (``layout.u_of``).

The helpers live beside it, one job each: the record types and codes (``records``), the action
into the inputs (``actuation``), the momentum desaturation (``desaturation``), the guidance of the
thrust tasks (``guidance``), the gyro errors (``sensing``); quaternion and MRP maths
(``slosh_gym.dynamics.attitude``). This module holds the observation, reward, termination and
diagnostics (``evaluate``), the step and their batches.

Threads: unless ``NUMBA_THREADING_LAYER`` is set, importing this module selects numba's
``workqueue`` threading layer for the parallel batch kernels (effective if no parallel kernel
has run yet in the process). The default OpenMP layer spin-waits between parallel regions;
when the cores are shared (torch's OpenMP pool in the same training process, other
processes) each region then waits for a time slice, and a vector step at 64-256 envs on
2 cores was measured 5-20x slower. ``workqueue`` must not be entered from two threads at once.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numba as nb
import numpy as np

from slosh_gym.dynamics import pendulum, thruster
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics._cache_guard import CORE_DIR, drop_stale_cache
from slosh_gym.dynamics.attitude import angle_between, load4, mrp_to_quat, quat_conj, quat_mul, quat_rotate, quat_to_mrp
from slosh_gym.dynamics.equations import energy_momentum, propellant_flows
from slosh_gym.dynamics.integrator import OK, all_finite, rk4_run, scratch_size
from slosh_gym.dynamics.jit import inline, jit, pjit
from slosh_gym.dynamics.layout import IP_N_U, X_OMEGA_BN_B, X_SIGMA_BN, c_of, count, link, p_of, work_size, x_of
from slosh_gym.dynamics.pendulum import P_PEND_D
from slosh_gym.dynamics.reaction_wheel import P_RW_OMEGA_MAX, X_RW_OMEGA
from slosh_gym.dynamics.registry import PENDULUM, REACTION_WHEEL, TANK, THRUSTER
from slosh_gym.dynamics.tank import P_TANK_CAPACITY
from slosh_gym.dynamics.vec3 import clip
from slosh_gym.envs.actuation import allocate_rcs, apply_action, minimum_impulse, rcs_work_size
from slosh_gym.envs.desaturation import desaturate
from slosh_gym.envs.guidance import commanded_direction, commanded_rate
from slosh_gym.envs.records import (
    ACTION_NOT_FINITE,
    ALLOCATION_LIMIT,
    ATTITUDE,
    BURN_COMPLETE,
    DIVERGED,
    NOT_DONE,
    NUTATION_LIMIT,
    PROPELLANT_EXHAUSTED,
    RATE_LIMIT,
    SPIN_AXIS,
    STEPPED,
)
from slosh_gym.envs.sensing import measured_rate, walk_gyro_bias

# the kernels inline the core and call the allocator: their cache is dropped when the envs', the core's
# or the allocator's source changes
drop_stale_cache(Path(__file__).resolve().parent, [*CORE_DIR.glob("*.py"), CORE_DIR.parent / "allocation.py"], "envs")
if "NUMBA_THREADING_LAYER" not in os.environ:
    nb.config.THREADING_LAYER = "workqueue"  # type: ignore[attr-defined]  # numba.config has no stubs for its options

RAD2DEG = 180.0 / math.pi


# ---- per spacecraft -----------------------------------------------------------------------


@jit
def propellant_total(p, ip, x):
    """Propellant on board [kg]: every tank's own mass plus its slosh masses."""
    nt = count(ip, TANK)
    w = np.empty(work_size(ip))
    f = propellant_flows(p, ip, x, np.zeros(ip[IP_N_U]), w)
    total = 0.0
    for i in range(nt):
        total += w[f + nt + i]
    return total


@jit
def eval_work_size(ip):
    """Length of the scratch array ``w`` of ``evaluate`` (and ``com_velocity``): the equations'
    work array, then ``energy_momentum``'s 12 outputs."""
    return work_size(ip) + 12


@jit
def com_velocity(p, ip, x, u, w):
    """Velocity of the system CoM in N [m/s], lin_mom_N / m_sc from ``energy_momentum`` (``u``:
    the inputs, whose throttles set the outflow; ``w``: scratch of ``eval_work_size``)."""
    n = work_size(ip)
    em = w[n:n + 12]
    energy_momentum(p, ip, x, u, w[:n], em)
    return em[8] / em[11], em[9] / em[11], em[10] / em[11]


@inline
def steering_error(t, ep, q_bn, d_n, obs):
    """Error angle [rad] of what the task steers; observes the error (ATTITUDE: sigma_BR) or
    the commanded direction in B (THRUST_AXIS)."""
    if t.target == ATTITUDE:
        s_br = quat_to_mrp(quat_mul(quat_conj(load4(ep.q_RN, 0)), q_bn))
        if t.o_attitude_error >= 0:
            v.store3(obs, t.o_attitude_error, s_br)
        return 4.0 * math.atan(math.sqrt(v.dot(s_br, s_br)))
    d_b = quat_rotate(quat_conj(q_bn), d_n)
    if t.o_commanded_direction >= 0:
        v.store3(obs, t.o_commanded_direction, d_b)
    return angle_between(v.load3(t.axis, 0), d_b)


@inline
def observe_spin(t, p, ip, x, u, q_bn, omega, obs, w):
    """Nutation angle [rad] of b3 from the angular momentum about the system CoM; observes the
    transverse and spin rates and the flight computer's nutation estimate from the rates and the
    nominal inertia, atan(I_t |omega_t| / (I_3 omega_3)) (exact for an axisymmetric rigid body);
    ``omega``: the rate gyros' body rates (``measured_rate``); ``w``: scratch of ``eval_work_size``,
    overwritten."""
    n = work_size(ip)
    em = w[n:n + 12]
    energy_momentum(p, ip, x, u, w[:n], em)
    h_b = quat_rotate(quat_conj(q_bn), (em[5], em[6], em[7]))
    transverse = math.hypot(omega[0], omega[1])
    if t.o_transverse_rate >= 0:
        for k in range(2):
            obs[t.o_transverse_rate + k] = clip(omega[k] / t.transverse_scale, -1.0, 1.0)
    if t.o_spin_rate >= 0:
        obs[t.o_spin_rate] = clip(omega[2] / t.spin_scale, -1.0, 1.0)
    if t.o_nutation_estimate >= 0:
        estimate = math.atan2(t.spin_inertia[0] * transverse, t.spin_inertia[1] * omega[2])
        obs[t.o_nutation_estimate] = clip(estimate / t.max_nutation, -1.0, 1.0)
    return math.atan2(math.hypot(h_b[0], h_b[1]), h_b[2])


@inline
def observe_fuel(t, p, ip, w, f, obs):
    """Propellant on board [kg]; observes each tank's fill fraction. ``w[f + nt + i]`` is tank
    i's propellant (own mass plus its slosh masses) from ``propellant_flows``."""
    nt = count(ip, TANK)
    prop = 0.0
    for i in range(nt):
        prop += w[f + nt + i]
        if t.o_fuel >= 0:
            obs[t.o_fuel + i] = clip(w[f + nt + i] / p[p_of(ip, TANK, i) + P_TANK_CAPACITY], 0.0, 1.0)
    return prop


@inline
def observe_slosh(t, p, ip, x, rest, obs, slosh):
    """Each rod's angle from its rest axis into ``slosh``; observes rod direction and rate
    (privileged) when the task asks for them."""
    for j in range(count(ip, PENDULUM)):
        po = p_of(ip, PENDULUM, j)
        length, _, _, _, _, r, lp, _ = pendulum.kinematics(p, po, x, x_of(ip, PENDULUM, j), c_of(ip, PENDULUM, j))
        lhat = v.scale(1.0 / length, v.sub(r, v.load3(p, po + P_PEND_D)))
        slosh[j] = RAD2DEG * angle_between(lhat, v.load3(rest, 3 * j))
        if t.o_slosh >= 0:
            o = t.o_slosh + 6 * j
            v.store3(obs, o, lhat)
            k = 1.0 / (length * t.slosh_rate)
            for c in range(3):
                obs[o + 3 + c] = clip(k * lp[c], -1.0, 1.0)


@inline
def effort_propellant(t, p, ip, u, a, agent_thr):
    """Effort (torque and wheel actions squared and throttles squared, averaged over the
    action) and the propellant commanded to the agent's thrusters this step [kg]."""
    effort = 0.0
    for o in (t.a_torque_B, t.a_rcs_torque_B):
        if o >= 0:
            for i in range(3):
                effort += a[o + i] * a[o + i]
    for k in range(t.n_wheels):
        effort += a[t.a_wheel_torques + k] * a[t.a_wheel_torques + k]
    commanded = 0.0
    for k in range(agent_thr.shape[0]):
        th = u[t.agent_u[k]]
        if k < t.n_thr_action:  # the throttles that are action components (not allocated ones)
            effort += th * th
        commanded += thruster.flow(p, p_of(ip, THRUSTER, agent_thr[k]), th) * t.period
    return effort / a.shape[0], commanded


@inline
def termination(t, ip, w, f, agent_thr, rate, step, angle):
    """Termination code of the current state (``angle``: the error, for SPIN_AXIS the nutation)."""
    nt = count(ip, TANK)
    dry = True
    for k in range(agent_thr.shape[0]):
        if w[f + nt + link(ip, THRUSTER, agent_thr[k])] > 0.0:
            dry = False
    if rate > t.max_rate:
        return RATE_LIMIT
    if t.target == SPIN_AXIS and angle > t.max_nutation:
        return NUTATION_LIMIT
    if t.burn_steps > 0 and step >= t.burn_steps:
        return BURN_COMPLETE
    if (t.dry_ends == 1 and dry) or (t.engine >= 0 and w[f + nt + link(ip, THRUSTER, t.engine)] <= 0.0):
        return PROPELLANT_EXHAUSTED
    return NOT_DONE


@inline
def reward(t, out, angle, rate, effort, commanded, code):
    """The reward terms and their sum into out."""
    scale = t.max_nutation if t.target == SPIN_AXIS else math.pi  # the error's range
    out.reward_attitude = t.w_attitude * (1.0 - angle / scale)
    out.reward_rate = -t.w_rate * (rate / t.max_rate) ** 2
    out.reward_effort = -t.w_effort * effort
    out.reward_propellant = -t.w_propellant * commanded
    floor = t.precision_floor
    out.reward_precision = t.w_precision * math.log(scale / max(angle, floor)) / math.log(scale / floor)
    out.reward_bonus = t.bonus if angle < t.tolerance else 0.0
    out.reward_termination = (-t.penalty if code == RATE_LIMIT or code == PROPELLANT_EXHAUSTED or code == NUTATION_LIMIT
                              else 0.0)
    out.reward = (0.0 + out.reward_attitude + out.reward_rate + out.reward_effort + out.reward_propellant
                  + out.reward_precision + out.reward_bonus + out.reward_termination)


@jit
def evaluate(p, ip, x, u, ep, a, tc, agent_thr, rest, obs, out, slosh, w):
    """Observation, reward terms, diagnostics and termination code of the current state (``w``:
    scratch of ``eval_work_size``)."""
    t = tc[0]
    omega = v.load3(x, X_OMEGA_BN_B)
    measured = measured_rate(t, ep, omega)  # what the observation's rates show
    q_bn = mrp_to_quat(v.load3(x, X_SIGMA_BN))
    d_n, started = commanded_direction(t, ep)
    if t.target == SPIN_AXIS:
        angle = observe_spin(t, p, ip, x, u, q_bn, measured, obs, w)  # before the flows fill w
    else:
        angle = steering_error(t, ep, q_bn, d_n, obs)
    if t.o_commanded_rate >= 0:
        rate_b = quat_rotate(quat_conj(q_bn), commanded_rate(t, ep))
        for k in range(3):
            obs[t.o_commanded_rate + k] = clip(rate_b[k] / t.max_rate, -1.0, 1.0)
    if t.o_rate >= 0:
        for k in range(3):
            obs[t.o_rate + k] = clip(measured[k] / t.max_rate, -1.0, 1.0)
    rate = math.sqrt(v.dot(omega, omega))
    if t.target == SPIN_AXIS:  # the rate terms and bound are on the transverse rate, never on the spin
        rate = math.hypot(omega[0], omega[1])
    f = propellant_flows(p, ip, x, u, w)
    prop = observe_fuel(t, p, ip, w, f, obs)
    step = ep.step
    if t.o_burn_remaining >= 0:
        obs[t.o_burn_remaining] = clip(1.0 - step / t.burn_steps, 0.0, 1.0)
    if t.o_previous_action >= 0:
        for k in range(a.shape[0]):
            obs[t.o_previous_action + k] = a[k]
    observe_slosh(t, p, ip, x, rest, obs, slosh)
    if t.o_wheel_speeds >= 0:
        for k in range(count(ip, REACTION_WHEEL)):
            obs[t.o_wheel_speeds + k] = clip(x[x_of(ip, REACTION_WHEEL, k) + X_RW_OMEGA]
                                             / p[p_of(ip, REACTION_WHEEL, k) + P_RW_OMEGA_MAX], -1.0, 1.0)

    effort, commanded = effort_propellant(t, p, ip, u, a, agent_thr)
    code = termination(t, ip, w, f, agent_thr, rate, step, angle)
    reward(t, out, angle, rate, effort, commanded, code)
    out.attitude_error_deg = RAD2DEG * angle
    out.rate_deg_s = RAD2DEG * rate
    out.propellant_used_kg = ep.prop0 - prop
    out.manoeuvre = started
    out.desaturating = ep.desaturating
    out.desaturation_propellant_kg = ep.desat_propellant
    out.termination = code
    if t.engine >= 0:  # the last use of the flows in w: com_velocity overwrites them
        v_c = com_velocity(p, ip, x, u, w)
        dv = v.sub(v_c, v.load3(ep.v_C0, 0))
        out.delta_v_achieved = math.sqrt(v.dot(dv, dv))
        out.delta_v_direction_error_deg = RAD2DEG * angle_between(dv, d_n)
        out.delta_v_loss = count_delta_v(ep, v_c, d_n)


@inline
def count_delta_v(ep, v_c, d_n):
    """The delta-V lost to thrust misalignment so far, as a share of the delta-V gained:
    1 - sum_k (dv_k . d_k) / sum_k |dv_k| over the steps k since the reset, dv_k the CoM's
    velocity change over step k and d_k the commanded direction at its end (0 before any
    change). To second order it is the mean of theta^2 / 2 weighted by the thrust, theta the
    thrust's angle from the commanded direction. Each step is counted once, however often it
    is evaluated (``ep.dv_counted``)."""
    if ep.step > ep.dv_counted:
        dv = v.sub(v_c, v.load3(ep.v_C_last, 0))
        ep.dv_path += math.sqrt(v.dot(dv, dv))
        ep.dv_along += v.dot(dv, d_n)
        for k in range(3):
            ep.v_C_last[k] = v_c[k]
        ep.dv_counted = ep.step
    if ep.dv_path > 0.0:
        return 1.0 - ep.dv_along / ep.dv_path
    return 0.0


@jit
def step_scratch_size(ip, n_x, n_u):
    """Length of the scratch array of ``step``: ``rk4_run``'s, ``allocate_rcs``'s, then ``evaluate``'s."""
    return scratch_size(ip, n_x, n_u) + rcs_work_size(ip) + eval_work_size(ip)


@inline
def eval_work(ip, s):
    """evaluate's part of a scratch array of ``step_scratch_size`` (its end)."""
    return s[s.shape[0] - eval_work_size(ip):]


@inline
def rcs_work(ip, s):
    """allocate_rcs's part of a scratch array of ``step_scratch_size`` (before evaluate's)."""
    end = s.shape[0] - eval_work_size(ip)
    return s[end - rcs_work_size(ip):end]


@jit
def step(action, p, ip, x, u, ep, a, tc, agent_thr, rest, obs, out, slosh, s, evaluated):
    """One env step of one spacecraft: apply_action, desaturate (a task with it on), allocate_rcs
    (the rcs_torque mode), minimum_impulse and walk_gyro_bias (tasks with them on), ``rk4_run``
    of tc's substeps and dt, then (``evaluated``) evaluate, over the scratch s (length
    ``step_scratch_size``). Returns STEPPED; ACTION_NOT_FINITE, writing nothing; ALLOCATION_LIMIT,
    the allocator stopped at its iteration limit, nothing integrated; DIVERGED, x at the last
    finite state and nothing evaluated. ``evaluated`` False leaves the evaluation to the caller,
    who checks the new state first (the spring masses' step limits)."""
    t = tc[0]
    if not apply_action(action, a, u, ep, agent_thr, tc):
        return ACTION_NOT_FINITE
    desaturate(p, ip, x, u, ep, tc)
    if t.a_rcs_torque_B >= 0 and allocate_rcs(p, ip, x, u, a, agent_thr, tc, rcs_work(ip, s)) != 0:
        return ALLOCATION_LIMIT
    minimum_impulse(p, ip, u, agent_thr, tc)
    walk_gyro_bias(t, ep)
    if rk4_run(p, ip, x, u, t.dt, t.substeps, s[:s.shape[0] - eval_work_size(ip) - rcs_work_size(ip)]) != OK:
        return DIVERGED
    if evaluated:
        evaluate(p, ip, x, u, ep, a, tc, agent_thr, rest, obs, out, slosh, eval_work(ip, s))
    return STEPPED


@jit
def step_one(action, p, ip, x, u, ep, a, tc, agent_thr, rest, obs, out, slosh, s, evaluated):
    """step for a single env, whose records ep and out come as one-element arrays (a numpy record
    costs ~1 us more than an array to pass into a compiled call)."""
    return step(action, p, ip, x, u, ep[0], a, tc, agent_thr, rest, obs, out[0], slosh, s, evaluated)


# ---- batches (rows of P, X, U, EP, A, OBS, OUT, SLOSH) -------------------------------------


@jit
def first_not_finite(actions):
    """The first row of actions that is not finite, or -1."""
    for e in range(actions.shape[0]):
        if not all_finite(actions[e], actions.shape[1]):
            return e
    return -1


@pjit
def step_batch(actions, P, ip, X, U, EP, A, tc, agent_thr, rest, OBS, OUT, SLOSH, S, evaluated, status):
    """step for every row, in parallel (S: the rows' scratch; its status into status[e]);
    returns -1, or the first row whose action is not finite (then nothing is written)."""
    bad = first_not_finite(actions)
    if bad >= 0:
        return bad
    for e in nb.prange(X.shape[0]):
        status[e] = step(actions[e], P[e], ip, X[e], U[e], EP[e], A[e], tc, agent_thr, rest, OBS[e], OUT[e],
                         SLOSH[e], S[e], evaluated)
    return -1


@pjit
def evaluate_batch(P, ip, X, U, EP, A, tc, agent_thr, rest, OBS, OUT, SLOSH, S):
    """evaluate for every row, in parallel (S: the rows' scratch of ``step_scratch_size``)."""
    for e in nb.prange(X.shape[0]):
        evaluate(P[e], ip, X[e], U[e], EP[e], A[e], tc, agent_thr, rest, OBS[e], OUT[e], SLOSH[e],
                 eval_work(ip, S[e]))
