"""Fixed-step RK4 over the equations of motion, for one spacecraft and for a batch.

One call advances ``n_steps`` full RK4 steps of ``dt`` with the inputs held. Before each
full step the inputs are limited (``equations.limit_inputs``: propellant, wheel torque and
speed limits); after it (never inside the RK4 stages) the states that are re-based are reset
(``equations.post_step``): the MRP switches to its shadow set when |sigma| > 1, each pendulum
frame is re-based when |cos(theta)| < sqrt(2)/2 (docs/physics.md, "Frame resets").

Burnout: thrust and mass flow do not depend on the state, so within one step each tank's
outflow is constant and RK4 integrates it exactly. When a tank holds less than one step's
demand, that step's throttles of its thrusters are scaled so the tank delivers exactly what
is left: propellant used equals the integral of F / (Isp g0), the tank ends at zero and
thrust stops from the next step on.
"""

from __future__ import annotations

import numba as nb

from slosh_gym.dynamics.equations import equations_of_motion, limit_inputs, post_step
from slosh_gym.dynamics.jit import inline, jit, kernel, pjit
from slosh_gym.dynamics.layout import n_integrated, work_size

OK = 0
NON_FINITE = 1  # the state stopped being finite; the call stops at the last finite step
MAX_FLOAT = 1.7976931348623157e308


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
    return 5 * n_x + n_u + work_size(ip)


@kernel
def rk4_run(p, ip, x, u, dt, n_steps, s):
    """Advance x in place by n_steps RK4 steps of dt with inputs u held, over caller-owned
    scratch s (length ``scratch_size``; no allocation); returns a status.

    Only x[:n_integrated] is integrated; the carried states after it (pendulum frames) go into the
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
        limit_inputs(p, ip, x, u, u_eff, dt, w)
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


@pjit
def rk4_advance_batch(P, ip, X, U, dt, n_steps, status, S):
    """``rk4_run`` for each row of X (parameters P[e], inputs U[e], scratch S[e] of length
    ``scratch_size``) in parallel."""
    for e in nb.prange(X.shape[0]):
        status[e] = rk4_run(P[e], ip, X[e], U[e], dt, n_steps, S[e])
