"""From an action to the core's inputs, compiled: clipping, the action table's entries into
``u`` (``apply_action``), the thrusters' throttle mapping, the ``rcs_torque`` mode's allocation
to the agent's thrusters (``allocate_rcs``) and the optional minimum impulse bit.
"""

from __future__ import annotations

from slosh_gym.allocation import allocate_compiled
from slosh_gym.allocation import iterations as allocation_iterations
from slosh_gym.allocation import work_size as allocation_work_size
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.equations import mass_properties
from slosh_gym.dynamics.integrator import all_finite
from slosh_gym.dynamics.jit import inline, jit
from slosh_gym.dynamics.layout import count, p_of
from slosh_gym.dynamics.registry import THRUSTER
from slosh_gym.dynamics.thruster import P_THR_FMAX
from slosh_gym.dynamics.vec3 import clip
from slosh_gym.envs.records import POSITIVE


@inline
def minimum_impulse(p, ip, u, agent_thr, tc):
    """The agent's thrusters whose impulse this control period, throttle * period * thrust, is
    below the minimum impulse bit fire nothing; the others fire as commanded."""
    t = tc[0]
    if t.min_impulse == 0.0:
        return
    for k in range(agent_thr.shape[0]):
        i = t.agent_u[k]
        if u[i] * t.period * p[p_of(ip, THRUSTER, agent_thr[k]) + P_THR_FMAX] < t.min_impulse:
            u[i] = 0.0


@inline
def throttle(t, a):
    """The throttle in [0, 1] of a thruster action component a in [-1, 1]."""
    if t.thruster_action == POSITIVE:
        return max(a, 0.0)
    return 0.5 * (a + 1.0)


@jit
def apply_action(action, a, u, ep, agent_thr, tc):
    """a = clip(action, -1, 1); each entry into the inputs its components drive (``action_u``):
    torques a_i * max_i, the throttles and the wheels' motor torques a_k * max_k (an rcs_torque_B
    entry is allocate_rcs's); one more step in ep. Returns False, writing nothing, when the action
    is not finite."""
    if not all_finite(action, action.shape[0]):
        return False
    t = tc[0]
    for k in range(action.shape[0]):
        a[k] = clip(action[k], -1.0, 1.0)
    if t.a_torque_B >= 0:
        for i in range(3):
            o = t.a_torque_B + i
            u[t.action_u[o]] = a[o] * ep.torque_max[i]
    for k in range(t.n_thr_action):
        o = t.a_throttles + k
        u[t.action_u[o]] = throttle(t, a[o])
    for k in range(t.n_wheels):
        o = t.a_wheel_torques + k
        u[t.action_u[o]] = a[o] * t.wheel_torque_max[k]
    ep.step += 1.0
    return True


RCS_ROWS = 6  # rows of allocate_rcs's matrix at most: the torque, then the net force (rcs_zero_force)


@jit
def rcs_work_size(ip):
    """Length of allocate_rcs's scratch: the mass properties (13), the matrix W (up to 6 rows, n
    columns), the command (6), the throttles (n) and the allocator's work, for n = all the
    thrusters (the agent's RCS thrusters are some of them)."""
    n = count(ip, THRUSTER)
    return 13 + RCS_ROWS * n + RCS_ROWS + n + allocation_work_size(RCS_ROWS, n)


@jit
def allocate_rcs(p, ip, x, u, a, agent_thr, tc, s):
    """rcs_torque action mode, after apply_action: the torque command L_i = a_i * rcs_scale_i
    allocated to the agent's thrusters about the current centre of mass by
    ``slosh_gym.allocation`` (the classical baselines' allocator: met exactly inside the RCS
    envelope, scaled down with its direction kept outside it, least propellant), from their
    nominal positions, forces and flows; with ``rcs_zero_force`` their net force is zero too
    (three more rows of W, their commands 0: couples only). The throttles into u. s: scratch of
    ``rcs_work_size`` (nothing is allocated). Returns the allocator's status (0: optimal)."""
    t = tc[0]
    if t.a_rcs_torque_B < 0:
        return 0
    n = agent_thr.shape[0]
    m = RCS_ROWS if t.rcs_zero_force else 3
    mp = s[:13]
    W = s[13:13 + m * n].reshape((m, n))
    command = s[13 + RCS_ROWS * n:13 + RCS_ROWS * n + m]
    thr = s[13 + RCS_ROWS * (n + 1):13 + RCS_ROWS * (n + 1) + n]
    start = 13 + RCS_ROWS * (n + 1) + n
    work = s[start:start + allocation_work_size(m, n)]
    mass_properties(p, ip, x, mp)
    r_c = v.load3(mp, 1)
    for k in range(n):
        col = v.cross(v.sub(v.load3(t.rcs_r[k], 0), r_c), v.load3(t.rcs_f[k], 0))
        for i in range(3):
            W[i, k] = col[i]
            if m == RCS_ROWS:
                W[3 + i, k] = t.rcs_f[k][i]
    for i in range(3):
        command[i] = a[t.a_rcs_torque_B + i] * t.rcs_scale[i]
    for i in range(3, m):
        command[i] = 0.0
    _, status = allocate_compiled(W, command, t.rcs_cost[:n], allocation_iterations(m, n), thr, work)
    for k in range(n):
        u[t.agent_u[k]] = thr[k]
    return status
