"""RCS thruster allocation: each thruster's torque (and force) at full throttle, and bounded
throttles for a torque (or wrench) command that reach the thrusters' full authority.

For a command c (a torque L about the centre of mass, or a wrench [L; F]) and the matrix W of
the thrusters' contributions at full throttle (``rcs_torque_matrix``, stacked with
``rcs_force_matrix`` for a wrench), ``allocate`` solves two linear programmes over the
throttles u in [0, 1]^n:

1. the largest scale s in [0, 1] with W u = s c: s = 1 inside the attainable set (the
   command is met exactly), otherwise the point where the command's ray leaves the set, so an
   infeasible command is scaled down with its direction kept (the flight-software convention
   for RCS torque commands);
2. among the throttles that give W u = s c, those of least propellant, sum_k mdot_k u_k
   (``propellant_rates``: F_max,k / (Isp_k g0); equal costs when none are given).

Both are solved by a compiled bounded-variable primal simplex with Bland's rule (m <= 6
equality rows, artificial columns fixed at zero as the starting basis, the basic values
recomputed from the basis after every pivot so W u = s c holds to round-off); the test suite
checks both optima against ``scipy.optimize.linprog`` (HiGHS). An unconstrained least-squares
solve with the result scaled down, as before, reached only the single thrusters' authority
(for ``kick_stage`` 79 N m in pitch where its couples give 144 N m).

``torque_envelope`` reports the attainable torque per axis and sense. The classical baselines
(``agents.baselines``) allocate their torque commands with ``allocate``, and the environments'
``rcs_torque`` action mode with the same compiled solver (``slosh_gym.envs.kernels.allocate_rcs``);
their momentum desaturation (``slosh_gym.envs.desaturation``) builds its couples with ``nnls``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slosh_gym.dynamics.jit import jit

G0 = 9.80665  # standard gravity [m/s^2], as in the thruster's mass flow F / (Isp g0)
MAX_ROWS = 6  # a wrench: 3 torque + 3 force components
_TOL = 1e-10  # reduced-cost (relative to its terms) and pivot tolerance on the normalised problem
_STATUS = {0: "optimal", 1: "iteration limit"}


def nnls(A: np.ndarray, b: np.ndarray, max_iter: int = 100) -> np.ndarray:
    """argmin_{x >= 0} |A x - b| (Lawson-Hanson active set; small problems)."""
    m, n = A.shape
    x = np.zeros(n)
    passive = np.zeros(n, dtype=bool)
    w = A.T @ (b - A @ x)
    tol = 1e-10 * max(1.0, np.abs(A).max()) * max(1.0, np.abs(b).max())
    for _ in range(max_iter):
        if passive.all() or w[~passive].max(initial=-np.inf) <= tol:
            break
        j = np.flatnonzero(~passive)[np.argmax(w[~passive])]
        passive[j] = True
        while True:
            z = np.zeros(n)
            z[passive] = np.linalg.lstsq(A[:, passive], b, rcond=None)[0]
            if (z[passive] > 0).all():
                x = z
                break
            neg = passive & (z <= 0)
            alpha = np.min(x[neg] / (x[neg] - z[neg]))
            x = x + alpha * (z - x)
            passive &= x > 1e-12
            x[~passive] = 0.0
        w = A.T @ (b - A @ x)
    return np.maximum(x, 0.0)


def rcs_torque_matrix(thrusters: list[Any], r_C: np.ndarray) -> np.ndarray:
    """(3, n): torque about the point r_C (B components) of each thruster at full throttle."""
    cols = [np.cross(np.asarray(t.r_ThB_B) - r_C, t.max_thrust * np.asarray(t.direction)) for t in thrusters]
    return np.array(cols, dtype=float).reshape(-1, 3).T


def rcs_force_matrix(thrusters: list[Any]) -> np.ndarray:
    """(3, n): force (B components) of each thruster at full throttle."""
    cols = [t.max_thrust * np.asarray(t.direction, dtype=float) for t in thrusters]
    return np.array(cols, dtype=float).reshape(-1, 3).T


def propellant_rates(thrusters: list[Any]) -> np.ndarray:
    """(n,): each thruster's propellant mass flow at full throttle, F_max / (Isp g0) [kg/s]."""
    return np.array([t.max_thrust / (t.isp * G0) for t in thrusters], dtype=float)


@jit
def work_size(m: int, n: int) -> int:
    """Length of the float64 work array of ``allocate_compiled`` for m rows and n thrusters: the
    programme (A^T, b, c, bounds, x: N = n + 1 + m columns), the basis inverse and its
    Gauss-Jordan tableau, five m-vectors, and the basis and its flags (int64 views)."""
    N = n + 1 + m
    return N * m + m + 4 * N + 3 * m * m + 6 * m + m + N


@jit
def _work(work: np.ndarray, m: int, n: int) -> tuple:
    """The blocks of a work array of ``work_size(m, n)`` (views, nothing allocated): AT (N, m),
    b, c, lo, hi, x, inv (m, m), tableau (m, 2m), cb, y, alpha, r, tmp, xb, basis, is_basic."""
    N = n + 1 + m
    AT = work[:N * m].reshape((N, m))
    o = N * m
    b = work[o:o + m]
    o += m
    c = work[o:o + N]
    lo = work[o + N:o + 2 * N]
    hi = work[o + 2 * N:o + 3 * N]
    x = work[o + 3 * N:o + 4 * N]
    o += 4 * N
    inv = work[o:o + m * m].reshape((m, m))
    o += m * m
    tableau = work[o:o + 2 * m * m].reshape((m, 2 * m))
    o += 2 * m * m
    cb = work[o:o + m]
    y = work[o + m:o + 2 * m]
    alpha = work[o + 2 * m:o + 3 * m]
    r = work[o + 3 * m:o + 4 * m]
    tmp = work[o + 4 * m:o + 5 * m]
    xb = work[o + 5 * m:o + 6 * m]
    o += 6 * m
    basis = work[o:o + m].view(np.int64)
    is_basic = work[o + m:o + m + N].view(np.int64)
    return AT, b, c, lo, hi, x, inv, tableau, cb, y, alpha, r, tmp, xb, basis, is_basic


@jit
def _inverse(AT: np.ndarray, basis: np.ndarray, inv: np.ndarray, M: np.ndarray) -> None:
    """inv = A_B^-1 (Gauss-Jordan with partial pivoting on the tableau M, (m, 2m); A_B's columns
    are the rows of AT)."""
    m = basis.size
    for i in range(m):
        for k in range(m):
            M[i, k] = AT[basis[k], i]
            M[i, m + k] = 1.0 if i == k else 0.0
    for k in range(m):
        p = k
        for i in range(k + 1, m):
            if abs(M[i, k]) > abs(M[p, k]):
                p = i
        if p != k:
            for j in range(2 * m):
                M[k, j], M[p, j] = M[p, j], M[k, j]
        pivot = M[k, k]
        for j in range(2 * m):
            M[k, j] /= pivot
        for i in range(m):
            if i != k and M[i, k] != 0.0:
                f = M[i, k]
                for j in range(2 * m):
                    M[i, j] -= f * M[k, j]
    inv[:, :] = M[:, m:]


@jit
def _basic_values(AT: np.ndarray, b: np.ndarray, x: np.ndarray, basis: np.ndarray, is_basic: np.ndarray,
                  inv: np.ndarray, r: np.ndarray, tmp: np.ndarray, xb: np.ndarray) -> None:
    """x_B = A_B^-1 (b - A_N x_N): the basic variables from the nonbasic ones (in place; r, tmp
    and xb are work m-vectors)."""
    r[:] = b
    for j in range(AT.shape[0]):
        if not is_basic[j] and x[j] != 0.0:
            np.multiply(AT[j], x[j], tmp)
            np.subtract(r, tmp, r)
    np.dot(inv, r, xb)
    for i in range(basis.size):
        x[basis[i]] = xb[i]


@jit
def _dot(a: np.ndarray, b: np.ndarray) -> float:
    """sum_i a_i b_i, in order (no BLAS call: the vectors have m <= 6 entries)."""
    total = 0.0
    for i in range(a.size):
        total += a[i] * b[i]
    return total


@jit
def _abs_sum_product(a: np.ndarray, b: np.ndarray) -> float:
    """sum_i |a_i b_i|."""
    total = 0.0
    for i in range(a.size):
        total += abs(a[i] * b[i])
    return total


@jit
def _simplex(work: np.ndarray, m: int, n: int, max_iter: int) -> int:
    """min c x s.t. A x = b, lo <= x <= hi from the feasible basis (basis, x) of the work array
    (``_work``); bounded-variable primal simplex, Bland's rule (first improving column enters,
    ties leave by smallest index). ``AT``: A transposed (a column of A per row). Updates x,
    basis and is_basic in place; 0 when optimal, 1 at the iteration limit."""
    AT, b, c, lo, hi, x, inv, tableau, cb, y, alpha, r, tmp, xb, basis, is_basic = _work(work, m, n)
    N = AT.shape[0]
    _inverse(AT, basis, inv, tableau)
    _basic_values(AT, b, x, basis, is_basic, inv, r, tmp, xb)
    for _ in range(max_iter):
        for i in range(m):
            cb[i] = c[basis[i]]
        np.dot(inv.T, cb, y)
        enter, direction = -1, 0.0
        for j in range(N):
            if is_basic[j] or hi[j] <= lo[j]:
                continue
            d = c[j] - _dot(y, AT[j])
            tol = _TOL * (1.0 + _abs_sum_product(y, AT[j]))  # the round-off of d: opposed columns tie
            if x[j] <= lo[j] and d < -tol:
                enter, direction = j, 1.0
                break
            if x[j] >= hi[j] and d > tol:
                enter, direction = j, -1.0
                break
        if enter < 0:
            return 0
        np.dot(inv, AT[enter], alpha)
        step, leave, leave_at = hi[enter] - lo[enter], -1, 0.0  # a bound flip unless a basic variable blocks
        for i in range(m):
            k = basis[i]
            delta = -direction * alpha[i]  # d x_k / d t
            if delta < -_TOL:
                t, bound = (x[k] - lo[k]) / -delta, lo[k]
            elif delta > _TOL:
                t, bound = (hi[k] - x[k]) / delta, hi[k]
            else:
                continue
            t = max(t, 0.0)
            if t < step - _TOL or (t <= step + _TOL and (leave < 0 or k < basis[leave])):  # ties: Bland
                step, leave, leave_at = t, i, bound
        x[enter] += direction * step
        if leave < 0:
            x[enter] = hi[enter] if direction > 0.0 else lo[enter]
        else:
            k = basis[leave]
            x[k] = leave_at
            is_basic[k] = 0
            basis[leave] = enter
            is_basic[enter] = 1
            _inverse(AT, basis, inv, tableau)
        _basic_values(AT, b, x, basis, is_basic, inv, r, tmp, xb)
    return 1


@jit
def iterations(m: int, n: int) -> int:
    """The simplex's iteration limit for m rows and n thrusters (each programme)."""
    return 50 * (n + 2 * m + 1)


@jit
def _max_abs(a: np.ndarray) -> float:
    """max |a_i| over a 1-D or 2-D array."""
    largest = 0.0
    for value in a.flat:
        largest = max(largest, abs(value))
    return largest


@jit
def allocate_compiled(W: np.ndarray, command: np.ndarray, cost: np.ndarray, max_iter: int, u: np.ndarray,
                      work: np.ndarray) -> tuple[float, int]:
    """Throttles into u (n,), and the scale s and status of the two programmes of the module doc
    (normalised inside: W and the command by the largest |W|, the cost by its largest entry),
    over the caller's work array (length ``work_size(m, n)``): nothing is allocated."""
    m, n = W.shape
    scale = max(_max_abs(W), 1e-300)
    size = _max_abs(command)
    if size == 0.0:
        u[:] = 0.0
        return 1.0, 0
    cscale = max(_max_abs(cost), 1e-300)
    # Normalised so that the solution is of order one whatever the command's size k = size / scale
    # (a few thrusters' worth when k ~ 1): v = u / a, t = s k / a with a = min(k, 1), and
    # W v / scale - t command / size = 0; v <= 1 / a, t <= k / a. Artificial columns last.
    k = size / scale
    a = min(k, 1.0)
    AT, b, c, lo, hi, x, _, _, _, _, _, _, _, _, basis, is_basic = _work(work, m, n)
    AT[:, :] = 0.0  # A transposed: one column of A per row
    for j in range(n):
        for i in range(m):
            AT[j, i] = W[i, j] / scale
    for i in range(m):
        AT[n, i] = -command[i] / size
        AT[n + 1 + i, i] = 1.0
    b[:] = 0.0
    lo[:] = 0.0
    hi[:] = 0.0
    hi[:n] = 1.0 / a
    hi[n] = k / a  # s <= 1; artificials fixed at zero: feasible at x = 0, never re-enter once out
    x[:] = 0.0
    for i in range(m):
        basis[i] = n + 1 + i
    is_basic[:] = 0
    is_basic[n + 1:] = 1
    c[:] = 0.0
    c[n] = -1.0  # 1: the largest s
    status = _simplex(work, m, n, max_iter)
    full = x[n] >= hi[n]  # the whole command: s = 1 exactly
    t = min(max(float(x[n]), 0.0), float(hi[n]))
    lo[n] = t  # 2: least propellant at that s
    hi[n] = t
    x[n] = t
    c[n] = 0.0
    for j in range(n):
        c[j] = cost[j] / cscale
    status = max(status, _simplex(work, m, n, max_iter))
    s = 1.0 if full else min(t * a / k, 1.0)
    for j in range(n):
        u[j] = np.minimum(np.maximum(x[j] * a, 0.0), 1.0)
    return s, status


def allocate_scaled(W: np.ndarray, command: np.ndarray, cost: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """Throttles u in [0, 1]^n and the scale s in [0, 1] with W u = s command (module doc).

    ``W``: (m, n) contributions at full throttle, m <= 6 (torque rows, or torque and force rows);
    ``command``: (m,); ``cost``: (n,) non-negative cost per unit throttle (default: equal)."""
    W = np.ascontiguousarray(W, dtype=float)
    command = np.ascontiguousarray(command, dtype=float).reshape(-1)
    if W.ndim != 2 or not 1 <= W.shape[0] <= MAX_ROWS or command.shape != (W.shape[0],):
        raise ValueError(f"allocate: W must be (m, n) with 1 <= m <= {MAX_ROWS} and the command (m,) "
                         f"(got W {W.shape}, command {command.shape})")
    if not (np.isfinite(W).all() and np.isfinite(command).all()):
        raise ValueError("allocate: W and the command must be finite")
    n = W.shape[1]
    cost = np.ones(n) if cost is None else np.ascontiguousarray(cost, dtype=float)
    if cost.shape != (n,) or not np.isfinite(cost).all() or (cost < 0).any():
        raise ValueError(f"allocate: cost must be {n} finite non-negative values (got {cost!r})")
    if n == 0:
        return np.zeros(0), float(not command.any())
    u = np.empty(n)
    s, status = allocate_compiled(W, command, cost, iterations(W.shape[0], n), u, np.empty(work_size(W.shape[0], n)))
    if status:
        raise RuntimeError(f"allocate: simplex stopped at its {_STATUS[status]} (W {W.shape})")
    return u, s


def allocate(W: np.ndarray, command: np.ndarray, cost: np.ndarray | None = None) -> np.ndarray:
    """Throttles in [0, 1] for a command: exactly met inside the thrusters' envelope, scaled down
    with its direction kept outside it, least propellant among the throttles that do so."""
    return allocate_scaled(W, command, cost)[0]


def torque_envelope(thrusters: list[Any], r_C: np.ndarray, pure: bool = False) -> np.ndarray:
    """(3, 2) largest torque [N m] about each body axis (rows x, y, z) in the + and - sense
    (columns) that the thrusters give about r_C at throttles in [0, 1], with no torque about
    the other axes; ``pure``: with no net force too (couples only)."""
    W = rcs_torque_matrix(thrusters, np.asarray(r_C, dtype=float))
    if pure:
        W = np.vstack([W, rcs_force_matrix(thrusters)])
    probe = 1e3 * max(np.abs(W).sum(axis=1).max(initial=0.0), 1.0)  # beyond any attainable torque
    out = np.zeros((3, 2))
    for i in range(3):
        for k, sense in enumerate((1.0, -1.0)):
            command = np.zeros(W.shape[0])
            command[i] = sense * probe
            out[i, k] = allocate_scaled(W, command)[1] * probe
    return out
