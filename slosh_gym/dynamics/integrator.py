"""Fixed-step RK4 over the equations of motion, for one spacecraft and for a batch.

One call advances ``n_steps`` full RK4 steps of ``dt`` with the inputs held. After each
full step (never inside the RK4 stages) the states that are re-based are reset: the MRP
switches to its shadow set when |sigma| > 1 and each pendulum frame is re-based when
|cos(theta)| < sqrt(2)/2 (NOTES.md).

Burnout: thrust and mass flow do not depend on the state, so within one step each tank's
outflow is constant and RK4 integrates it exactly. When a tank holds less than one step's
demand, that step's throttles of its thrusters are scaled so the tank delivers exactly what
is left: propellant used equals the integral of F / (Isp g0), the tank ends at zero and
thrust stops from the next step on.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from slosh_gym.dynamics import pendulum
from slosh_gym.dynamics.attitude import mrp_shadow_if_needed
from slosh_gym.dynamics.equations import equations_of_motion, propellant_flows, work_size
from slosh_gym.dynamics.jit import inline, jit, kernel, pjit
from slosh_gym.dynamics.layout import (
    U_THROTTLE,
    X_PEND_MASS,
    X_SIGMA_BN,
    X_TANK_MASS,
    n_integrated,
    n_pend,
    n_tank,
    n_thr,
    p_pend,
    pend_tank,
    thr_tank,
    x_frame,
    x_pend,
    x_tank,
)

OK = 0
NON_FINITE = 1  # the state stopped being finite; the call stops at the last finite step
MAX_FLOAT = 1.7976931348623157e308



@inline
def limit_throttle_to_propellant(p, ip, x, u, u_eff, dt, w):
    """u_eff = u with each tank's thrusters scaled down when the tank cannot feed a full step;
    such a tank is flagged (w[f + 2 n_tank + i] = 1) to be emptied exactly after the step."""
    for k in range(u.shape[0]):
        u_eff[k] = u[k]
    f = propellant_flows(p, ip, x, u, w)
    nt = n_tank(ip)
    for i in range(nt):
        w[f + 2 * nt + i] = 0.0
    for k in range(n_thr(ip)):
        i = thr_tank(ip, k)
        demand = w[f + i] * dt
        available = w[f + nt + i]
        if demand > available:
            u_eff[U_THROTTLE + k] *= available / demand
            w[f + 2 * nt + i] = 1.0


@inline
def post_step(p, ip, x, w):
    """Resets after a full step: tanks that burnt out are exactly empty (also their slosh
    masses; rounding would leave ~1e-17 kg), MRP shadow set, pendulum frames."""
    nt = n_tank(ip)
    f = n_pend(ip) * pendulum.W_PEND_SIZE
    for i in range(nt):
        if w[f + 2 * nt + i] > 0.0:
            x[x_tank(ip, i) + X_TANK_MASS] = 0.0
    for j in range(n_pend(ip)):
        xo = x_pend(ip, j)
        i = pend_tank(ip, j)
        if i >= 0 and w[f + 2 * nt + i] > 0.0:
            x[xo + X_PEND_MASS] = 0.0
        pendulum.reset_frame(p, p_pend(ip, j), x, xo, x_frame(ip, j))
    mrp_shadow_if_needed(x, X_SIGMA_BN)


@inline
def all_finite(x, n):
    """True when x[:n] holds no NaN or infinity (one vectorisable pass, no early exit)."""
    ok = True
    for k in range(n):
        ok &= abs(x[k]) <= MAX_FLOAT
    return ok


@jit
def scratch_size(ip, n_x, n_u):
    """Length of the scratch array of ``rk4_run``: five state-sized stage arrays, the held
    inputs and the equations' work array."""
    return 5 * n_x + n_u + work_size(n_pend(ip), n_tank(ip))


@kernel
def rk4_run(p, ip, x, u, dt, n_steps, s):
    """Advance x in place by n_steps RK4 steps of dt with inputs u held, over caller-owned
    scratch s (length ``scratch_size``; no allocation); returns a status.

    Only x[:n_integrated] is integrated; the pendulum frames after it are carried into the
    stage state and changed by the resets alone. On NON_FINITE, x holds the last finite state
    (the failing step is discarded)."""
    nx = x.shape[0]
    ni = n_integrated(ip)
    nu = u.shape[0]
    k1 = s[0:nx]
    k2 = s[nx:2 * nx]
    k3 = s[2 * nx:3 * nx]
    k4 = s[3 * nx:4 * nx]
    xt = s[4 * nx:5 * nx]
    u_eff = s[5 * nx:5 * nx + nu]
    w = s[5 * nx + nu:]
    h2 = 0.5 * dt
    h6 = dt / 6.0
    for _ in range(n_steps):
        for k in range(ni, nx):
            xt[k] = x[k]
        limit_throttle_to_propellant(p, ip, x, u, u_eff, dt, w)
        equations_of_motion(p, ip, x, u_eff, k1, w)
        for k in range(ni):
            xt[k] = x[k] + h2 * k1[k]
        equations_of_motion(p, ip, xt, u_eff, k2, w)
        for k in range(ni):
            xt[k] = x[k] + h2 * k2[k]
        equations_of_motion(p, ip, xt, u_eff, k3, w)
        for k in range(ni):
            xt[k] = x[k] + dt * k3[k]
        equations_of_motion(p, ip, xt, u_eff, k4, w)
        for k in range(ni):
            xt[k] = x[k] + h6 * (k1[k] + 2.0 * (k2[k] + k3[k]) + k4[k])
        if not all_finite(xt, ni):
            return NON_FINITE
        for k in range(ni):
            x[k] = xt[k]
        post_step(p, ip, x, w)
    return OK


@jit
def rk4_advance(p, ip, x, u, dt, n_steps):
    """``rk4_run`` with its scratch allocated here (convenient; hot loops hold their own)."""
    return rk4_run(p, ip, x, u, dt, n_steps, np.empty(scratch_size(ip, x.shape[0], u.shape[0])))


@pjit
def rk4_advance_batch(P, ip, X, U, dt, n_steps, status, S):
    """``rk4_run`` for each row of X (parameters P[e], inputs U[e], scratch S[e] of length
    ``scratch_size``) in parallel."""
    for e in nb.prange(X.shape[0]):
        status[e] = rk4_run(P[e], ip, X[e], U[e], dt, n_steps, S[e])
