"""Equations of motion of the coupled spacecraft: hub + slosh pendulums + tanks + thrusters.

``equations_of_motion`` gathers each effector's mass properties and back-substitution
contributions, lets the hub solve for (rDDot_BN, omegaDot_BN), then lets each effector
write its own state derivatives — Basilisk's state-effector pattern over flat arrays.
"""

from __future__ import annotations

import numpy as np

from slosh_gym.dynamics import hub, pendulum, tank, thruster
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.attitude import mrp_rate, mrp_to_dcm
from slosh_gym.dynamics.jit import inline, jit, kernel
from slosh_gym.dynamics.layout import (
    IP_COUPLED,
    P_THR_R,
    U_THROTTLE,
    U_TORQUE_B,
    X_OMEGA_BN_B,
    X_PEND_MASS,
    X_R_BN_N,
    X_SIGMA_BN,
    X_TANK_MASS,
    X_V_BN_N,
    n_pend,
    n_tank,
    n_thr,
    p_pend,
    p_tank,
    p_thr,
    pend_tank,
    tank_model,
    thr_tank,
    x_pend,
    x_tank,
)
from slosh_gym.dynamics.pendulum import W_PEND_SIZE


@jit
def work_size(n_pendulums: int, n_tanks: int) -> int:
    """Length of the scratch array ``w`` used by ``equations_of_motion``."""
    return n_pendulums * W_PEND_SIZE + n_tanks * (3 + tank.W_TANK_SIZE)


@inline
def w_tank(ip, i):
    """Offset of tank i's scratch (after the pendulums' and the three per-tank flow blocks)."""
    return n_pend(ip) * W_PEND_SIZE + 3 * n_tank(ip) + i * tank.W_TANK_SIZE


@inline
def propellant_flows(p, ip, x, u, w):
    """Per tank: outflow to its thrusters (w[f+i], kg/s >= 0) and its total propellant M_i
    (w[f+n_tank+i]: own mass plus attached slosh masses). Returns f. (w[f+2 n_tank+i] is left
    for the integrator's burnout flag.)"""
    f = n_pend(ip) * W_PEND_SIZE
    nt = n_tank(ip)
    for i in range(nt):
        w[f + i] = 0.0
        w[f + nt + i] = x[x_tank(ip, i) + X_TANK_MASS]
    for j in range(n_pend(ip)):
        i = pend_tank(ip, j)
        if i >= 0:
            w[f + nt + i] += x[x_pend(ip, j) + X_PEND_MASS]
    for k in range(n_thr(ip)):
        w[f + thr_tank(ip, k)] += thruster.flow(p, p_thr(ip, k), u[U_THROTTLE + k])
    return f


@inline
def share_rate(w, f, nt, i, m):
    """dm/dt of a part of mass m of tank i: the tank's outflow split by mass (NOTES.md)."""
    if i < 0 or w[f + nt + i] <= 0.0:
        return 0.0
    return -w[f + i] * m / w[f + nt + i]


@inline
def system_mass_props(p, ip, x, w, f, coupled):
    """(m_sc, m_sc c, (m_sc c)', [I_sc,B], [I_sc,B]') summed over hub, pendulums and tanks
    (memo 000 Eqs. 3, 22-24; memo 001 Eqs. 18-19, 42-46). Mass rates enter only when
    ``coupled``; w/f are the flows from ``propellant_flows``."""
    npd = n_pend(ip)
    nt = n_tank(ip)
    m_sc, s, i_sc = hub.mass_props(p)
    s_p = v.ZERO3
    i_sc_p = v.ZERO33
    for j in range(npd):
        xo = x_pend(ip, j)
        mdot = share_rate(w, f, nt, pend_tank(ip, j), x[xo + X_PEND_MASS]) if coupled else 0.0
        pendulum.cache_kinematics(p, p_pend(ip, j), x, xo, w, j * W_PEND_SIZE)
        m, sj, sjp, ij, ijp = pendulum.mass_props(x, xo, w, j * W_PEND_SIZE, mdot)
        m_sc += m
        s = v.add(s, sj)
        s_p = v.add(s_p, sjp)
        i_sc = v.madd(i_sc, ij)
        i_sc_p = v.madd(i_sc_p, ijp)
    for i in range(nt):
        xo = x_tank(ip, i)
        mdot = share_rate(w, f, nt, i, x[xo + X_TANK_MASS]) if coupled else 0.0
        m, si, sip, ii, iip = tank.mass_props(p, p_tank(ip, i), tank_model(ip, i), x, xo, mdot, w, w_tank(ip, i))
        m_sc += m
        s = v.add(s, si)
        s_p = v.add(s_p, sip)
        i_sc = v.madd(i_sc, ii)
        i_sc_p = v.madd(i_sc_p, iip)
    return m_sc, s, s_p, i_sc, i_sc_p


@inline
def feed_line_torque(p, ip, x, w, f, k, omega, q):
    """Rate of the angular momentum of the propellant flowing to thruster k (not in memo 001).

    Memo 001 keeps the linear momentum of the propellant on its way from a source p (the tank's
    fuel CoM, each attached slosh mass) to the nozzle, q_p (r_N - r_p), in Eq. 28 but leaves its
    angular momentum about B, q_p r_p x r_N for a straight feed line, out of H (Eq. 39); without
    it the fully coupled equations depend on where B is placed. Its rate enters Eq. 53 as

        dL = -sum_p q_p (r_p' x r_N + w x (r_p x r_N)),   q_p = q m_p / M_tank   (derived)

    With it, accelerations are invariant under moving B (tests/test_basilisk_validation.py)."""
    i = thr_tank(ip, k)
    nt = n_tank(ip)
    total = w[f + nt + i]
    if total <= 0.0:
        return v.ZERO3
    r_n = v.load3(p, p_thr(ip, k) + P_THR_R)
    xo = x_tank(ip, i)
    m = x[xo + X_TANK_MASS]
    r, rp, _ = tank.cached_motion(w, w_tank(ip, i))
    h_rate = v.scale(m, v.add(v.cross(rp, r_n), v.cross(omega, v.cross(r, r_n))))
    for j in range(n_pend(ip)):
        if pend_tank(ip, j) == i:
            m = x[x_pend(ip, j) + X_PEND_MASS]
            _, _, _, _, _, r, rp, _ = pendulum.cached_kinematics(w, j * W_PEND_SIZE)
            h_rate = v.add(h_rate, v.scale(m, v.add(v.cross(rp, r_n), v.cross(omega, v.cross(r, r_n)))))
    return v.scale(-q / total, h_rate)


@kernel
def equations_of_motion(p, ip, x, u, xdot, w):
    """xdot = f(x, u) for one spacecraft; w is scratch of length ``work_size``."""
    npd = n_pend(ip)
    nt = n_tank(ip)
    coupled = ip[IP_COUPLED] == 1
    omega = v.load3(x, X_OMEGA_BN_B)
    sigma = v.load3(x, X_SIGMA_BN)
    f = propellant_flows(p, ip, x, u, w)

    m_sc, s, s_p, i_sc, i_sc_p = system_mass_props(p, ip, x, w, f, coupled)

    # back-substitution system (memo 000 Eqs. 68-74)
    A, B, C, D, vT, vR = hub.system_terms(m_sc, s, s_p, i_sc, i_sc_p, omega, v.load3(u, U_TORQUE_B))
    for j in range(npd):
        xo = x_pend(ip, j)
        mdot = share_rate(w, f, nt, pend_tank(ip, j), x[xo + X_PEND_MASS]) if coupled else 0.0
        dA, dB, dC, dD, dvT, dvR = pendulum.contributions(
            p, p_pend(ip, j), x, xo, omega, mdot, w, j * W_PEND_SIZE
        )
        A = v.madd(A, dA)
        B = v.madd(B, dB)
        C = v.madd(C, dC)
        D = v.madd(D, dD)
        vT = v.add(vT, dvT)
        vR = v.add(vR, dvR)
    if coupled:
        for i in range(nt):
            xo = x_tank(ip, i)
            mdot = share_rate(w, f, nt, i, x[xo + X_TANK_MASS])
            if mdot != 0.0:  # the terms vanish without flow
                dvT, dvR = tank.contributions(x, xo, omega, mdot, w, w_tank(ip, i))
                vT = v.add(vT, dvT)
                vR = v.add(vR, dvR)
    for k in range(n_thr(ip)):
        throttle = u[U_THROTTLE + k]
        if throttle > 0.0:  # an idle thruster contributes nothing
            dvT, dvR = thruster.contributions(p, p_thr(ip, k), throttle, omega, coupled)
            vT = v.add(vT, dvT)
            vR = v.add(vR, dvR)
            if coupled:
                q = thruster.flow(p, p_thr(ip, k), throttle)
                vR = v.add(vR, feed_line_torque(p, ip, x, w, f, k, omega, q))

    r_ddot, omega_dot = hub.solve(A, B, C, D, vT, vR)

    # state derivatives: hub, then each effector integrates its own states
    dcm_BN = mrp_to_dcm(sigma)
    v.store3(xdot, X_R_BN_N, v.load3(x, X_V_BN_N))
    v.store3(xdot, X_V_BN_N, v.mtv(dcm_BN, r_ddot))
    v.store3(xdot, X_SIGMA_BN, mrp_rate(sigma, omega))
    v.store3(xdot, X_OMEGA_BN_B, omega_dot)
    for j in range(npd):
        xo = x_pend(ip, j)
        mdot = share_rate(w, f, nt, pend_tank(ip, j), x[xo + X_PEND_MASS])
        pendulum.derivatives(x, xo, w, j * W_PEND_SIZE, r_ddot, omega_dot, mdot, xdot)
    for i in range(nt):
        xo = x_tank(ip, i)
        xdot[xo + X_TANK_MASS] = share_rate(w, f, nt, i, x[xo + X_TANK_MASS])
    return r_ddot, omega_dot


@kernel
def energy_momentum(p, ip, x, out):
    """Fill out[0:12] with orb_energy, rot_energy, orb_ang_mom_N(3), rot_ang_mom_C_N(3),
    lin_mom_N(3), m_sc; memo 000 Eqs. 79-87 generalised to every effector.

    orb_* use the system CoM C: orb_energy = m |v_C|^2 / 2, orb_ang_mom_N = m r_C x v_C;
    rot_* are about C: T_rot = sum T_e - m |cDot|^2 / 2 (Eq. 83),
    H_rot,C = sum H_e,B - m c x cDot (Eq. 87); all vectors in N components."""
    omega = v.load3(x, X_OMEGA_BN_B)
    m_sc, s, q, h_b, two_t = hub.momentum_terms(p, omega)
    for j in range(n_pend(ip)):
        m, sj, qj, hj, tj = pendulum.momentum_terms(p, p_pend(ip, j), x, x_pend(ip, j), omega)
        m_sc += m
        s = v.add(s, sj)
        q = v.add(q, qj)
        h_b = v.add(h_b, hj)
        two_t += tj
    for i in range(n_tank(ip)):
        m, si, qi, hi, ti = tank.momentum_terms(p, p_tank(ip, i), tank_model(ip, i), x, x_tank(ip, i), omega)
        m_sc += m
        s = v.add(s, si)
        q = v.add(q, qi)
        h_b = v.add(h_b, hi)
        two_t += ti
    c = v.scale(1.0 / m_sc, s)
    c_dot = v.add(v.scale(1.0 / m_sc, q), v.cross(omega, c))
    dcm_NB = v.transpose(mrp_to_dcm(v.load3(x, X_SIGMA_BN)))
    r_c = v.add(v.load3(x, X_R_BN_N), v.mv(dcm_NB, c))
    v_c = v.add(v.load3(x, X_V_BN_N), v.mv(dcm_NB, c_dot))
    out[0] = 0.5 * m_sc * v.dot(v_c, v_c)
    out[1] = 0.5 * two_t - 0.5 * m_sc * v.dot(c_dot, c_dot)
    v.store3(out, 2, v.scale(m_sc, v.cross(r_c, v_c)))
    v.store3(out, 5, v.mv(dcm_NB, v.sub(h_b, v.scale(m_sc, v.cross(c, c_dot)))))
    v.store3(out, 8, v.scale(m_sc, v_c))
    out[11] = m_sc


@jit
def mass_properties(p, ip, x, out):
    """Fill out[0:13] with m_sc, c_B(3) = r_CB_B and [I_sc,B](9) about point B."""
    w = np.zeros(work_size(n_pend(ip), n_tank(ip)))
    m_sc, s, _, i_sc, _ = system_mass_props(p, ip, x, w, n_pend(ip) * W_PEND_SIZE, False)
    out[0] = m_sc
    v.store3(out, 1, v.scale(1.0 / m_sc, s))
    for k in range(9):
        out[4 + k] = i_sc[k]
