"""Propellant accounting and the sums of the effectors' terms, shared by ``equations`` and the
generated per-type loops of ``assembly`` (docs/physics.md, "Propellant accounting").

The flows of one evaluation sit in the scratch w from ``f = layout.w_flow(ip)``: per tank i its
outflow w[f + i] (kg/s >= 0), its total propellant M_i = w[f + nt + i] (its own plus its tank-fed
masses) and its burnout flag w[f + 2 nt + i] (set by ``ration`` for the coming step).
"""

from __future__ import annotations

from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline
from slosh_gym.dynamics.layout import FED_SIZE, FED_TANK, FED_W_MOTION, FED_X_MASS, ROW_LINK, ROW_U, fed, n_fed, offset


@inline
def share_rate(w, f, nt, i, m):
    """dm/dt of a part of mass m of tank i: the tank's outflow split by mass."""
    if i < 0 or w[f + nt + i] <= 0.0:
        return 0.0
    return -w[f + i] * m / w[f + nt + i]


@inline
def emptied(ip, w, f, nt, r):
    """True when the tank linked in table row r burnt out in this step (flag of ``ration``)."""
    i = ip[r + ROW_LINK]
    return i >= 0 and w[f + 2 * nt + i] > 0.0


@inline
def ration(ip, u_eff, dt, w, f, nt, r):
    """Scale the input of the propellant consumer of table row r down when its tank cannot feed
    a full step of dt at the current outflow, and flag that tank to be emptied exactly after it."""
    i = ip[r + ROW_LINK]
    demand = w[f + i] * dt
    available = w[f + nt + i]
    if demand > available:
        u_eff[offset(ip, r + ROW_U)] *= available / demand
        w[f + 2 * nt + i] = 1.0


@inline
def add_terms(a, b):
    """Sum of two effector term tuples (s, s', h, h', A, B, D, vTrans, vRot)."""
    return (v.add(a[0], b[0]), v.add(a[1], b[1]), v.add(a[2], b[2]), v.add(a[3], b[3]),
            v.madd(a[4], b[4]), v.madd(a[5], b[5]), v.madd(a[6], b[6]), v.add(a[7], b[7]), v.add(a[8], b[8]))


@inline
def momentum_sum(acc, terms):
    """Sum of two (m, m r, (m r)', H about B, 2 T) tuples."""
    return (acc[0] + terms[0], v.add(acc[1], terms[1]), v.add(acc[2], terms[2]), v.add(acc[3], terms[3]),
            acc[4] + terms[4])


@inline
def mass_sum(acc, terms):
    """Sum of two (m, m r, [I]) tuples."""
    return acc[0] + terms[0], v.add(acc[1], terms[1]), v.madd(acc[2], terms[2])


@inline
def feed_line_torque(ip, x, w, f, nt, i, m, r, rp, r_n, omega, q):
    """Rate of the angular momentum of the propellant flowing from tank i to a nozzle at r_n at
    the mass flow q (not in memo 001); m, r, r': the tank's own propellant and its CoM's motion.

    Memo 001 keeps the linear momentum of the propellant on its way from a source s (the tank's
    fuel CoM, each of its tank-fed masses) to the nozzle, q_s (r_N - r_s), in Eq. 28 but leaves
    its angular momentum about B, q_s r_s x r_N for a straight feed line, out of H (Eq. 39);
    without it the fully coupled equations depend on where B is placed. Its rate enters Eq. 53 as

        dL = -sum_s q_s (r_s' x r_N + w x (r_s x r_N)),   q_s = q m_s / M_tank   (derived)

    With it, accelerations are invariant under moving B (tests/validation/test_basilisk_validation.py)."""
    total = w[f + nt + i]
    if total <= 0.0:
        return v.ZERO3
    h_rate = v.scale(m, v.add(v.cross(rp, r_n), v.cross(omega, v.cross(r, r_n))))
    r0 = fed(ip, 0)
    for s in range(n_fed(ip)):
        rs = r0 + FED_SIZE * s
        if ip[rs + FED_TANK] == i:
            m = x[offset(ip, rs + FED_X_MASS)]
            r = v.load3(w, offset(ip, rs + FED_W_MOTION))
            rp = v.load3(w, offset(ip, rs + FED_W_MOTION) + 3)
            h_rate = v.add(h_rate, v.scale(m, v.add(v.cross(rp, r_n), v.cross(omega, v.cross(r, r_n)))))
    return v.scale(-q / total, h_rate)
