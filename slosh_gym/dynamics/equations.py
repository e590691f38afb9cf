"""Equations of motion of the coupled spacecraft: the hub and the effectors of the registry.

``equations_of_motion`` gathers each effector's mass properties and back-substitution
contributions, lets the hub solve for (rDDot_BN, omegaDot_BN), then lets each effector
write its own state derivatives — Basilisk's state-effector pattern over flat arrays.
Dynamic effectors (the thrusters) add a force and torque and, drawing propellant, a mass flow.

Nothing here knows an effector type: the per-type loops (numba needs one per type, with its
functions known at compile time) are generated from the registry into ``assembly``
(``generate_assembly``). What depends on a tank (its outflow, the feed-line torque, burnout,
propellant accounting) loops over the tank-fed masses, whatever their type (``propellant``).
Each loop reads its table's start once (``r0``): its stores to w and xdot would otherwise make
the compiled code reload it every iteration.
"""

from __future__ import annotations

import numpy as np

from slosh_gym.dynamics import hub
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.assembly import (
    add_dynamic_terms,
    add_mass_props,
    add_momentum_terms,
    add_outflows,
    add_system_terms,
    effector_derivatives,
    effector_resets,
    empty_burnt_tanks,
    limit_effector_inputs,
    n_tanks,
    start_flows,
)
from slosh_gym.dynamics.attitude import mrp_rate, mrp_rotate_to_N, mrp_shadow_if_needed, mrp_to_dcm
from slosh_gym.dynamics.jit import inline, jit, kernel
from slosh_gym.dynamics.layout import (
    FED_P_ANCHOR,
    FED_SIZE,
    FED_TANK,
    FED_W_MOTION,
    FED_X_MASS,
    IP_COUPLED,
    IP_N_U,
    IP_W_SIZE,
    U_TORQUE_B,
    X_OMEGA_BN_B,
    X_R_BN_N,
    X_SIGMA_BN,
    X_V_BN_N,
    fed,
    n_fed,
    offset,
    w_flow,
)


@inline
def propellant_flows(p, ip, x, u, w):
    """Per tank: outflow to its consumers (w[f+i], kg/s >= 0) and its total propellant M_i
    (w[f+n_tank+i]: own mass plus its tank-fed masses). Returns f. (w[f+2 n_tank+i] is left
    for the burnout flag.)"""
    f = w_flow(ip)
    nt = n_tanks(ip)
    start_flows(ip, x, w, f, nt)
    r0 = fed(ip, 0)
    for q in range(n_fed(ip)):
        r = r0 + FED_SIZE * q
        i = ip[r + FED_TANK]
        if i >= 0:
            w[f + nt + i] += x[offset(ip, r + FED_X_MASS)]
    add_outflows(p, ip, u, w, f)
    return f


@inline
def effector_terms(p, ip, x, u, omega, w, f, coupled):
    """The hub's and every state effector's terms summed (memo 000 Eqs. 22-24, 68-73; memo 001
    Eqs. 18-19, 31, 42-46, 53): (s, s', h, h', A, B, D, vTrans, vRot) with s = m_sc c,
    h = [I_sc,B] w, h' = [I_sc,B]' w, A, B, D the blocks of the mass matrix (C = B^T) and the
    effectors' own right-hand sides. Mass rates enter only when ``coupled``; w/f are the
    flows from ``propellant_flows``."""
    return add_system_terms(p, ip, x, u, omega, w, f, n_tanks(ip), coupled, hub.system_terms(p, omega))


@kernel
def equations_of_motion(p, ip, x, u, xdot, w):
    """xdot = f(x, u) for one spacecraft; w is scratch of length ``layout.work_size``."""
    nt = n_tanks(ip)
    coupled = ip[IP_COUPLED] == 1
    omega = v.load3(x, X_OMEGA_BN_B)
    sigma = v.load3(x, X_SIGMA_BN)
    f = propellant_flows(p, ip, x, u, w)

    s, s_p, h, h_p, A, B, D, vT, vR = effector_terms(p, ip, x, u, omega, w, f, coupled)
    rigid_vT, rigid_vR = hub.rigid_rhs(s, s_p, h, h_p, omega, v.load3(u, U_TORQUE_B))
    vT = v.add(vT, rigid_vT)
    vR = v.add(vR, rigid_vR)
    vT, vR = add_dynamic_terms(p, ip, x, u, omega, w, f, nt, coupled, vT, vR)

    r_ddot, omega_dot = hub.solve(A, B, D, vT, vR)

    # state derivatives: hub, then each effector integrates its own states
    v.store3(xdot, X_R_BN_N, v.load3(x, X_V_BN_N))
    v.store3(xdot, X_V_BN_N, mrp_rotate_to_N(sigma, r_ddot))
    v.store3(xdot, X_SIGMA_BN, mrp_rate(sigma, omega))
    v.store3(xdot, X_OMEGA_BN_B, omega_dot)
    effector_derivatives(p, ip, x, u, w, f, nt, r_ddot, omega_dot, xdot)
    return r_ddot, omega_dot


@kernel
def energy_momentum(p, ip, x, u, w, out):
    """Fill out[0:12] with orb_energy, rot_energy, orb_ang_mom_N(3), rot_ang_mom_C_N(3),
    lin_mom_N(3), m_sc; memo 000 Eqs. 79-87 generalised to every effector.

    In fully coupled mode a tank's propellant CoM moves in B at the rate the equations of
    motion give it for the outflow commanded by ``u`` (its throttles; ``w``: scratch of
    ``work_size``, for the flows); update-only: at rest in B.

    orb_* use the system CoM C: orb_energy = m |v_C|^2 / 2, orb_ang_mom_N = m r_C x v_C;
    rot_* are about C: T_rot = sum T_e - m |cDot|^2 / 2 (Eq. 83),
    H_rot,C = sum H_e,B - m c x cDot (Eq. 87); all vectors in N components."""
    omega = v.load3(x, X_OMEGA_BN_B)
    nt = n_tanks(ip)
    coupled = ip[IP_COUPLED] == 1
    f = propellant_flows(p, ip, x, u, w) if coupled else 0
    acc = add_momentum_terms(p, ip, x, omega, w, f, nt, coupled, hub.momentum_terms(p, omega))
    m_sc, s, q, h_b, two_t = acc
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
    m_sc, s, i_sc = add_mass_props(p, ip, x, n_tanks(ip), hub.mass_props(p))
    out[0] = m_sc
    v.store3(out, 1, v.scale(1.0 / m_sc, s))
    for k in range(9):
        out[4 + k] = i_sc[k]


@inline
def limit_inputs(p, ip, x, u, u_eff, dt, w):
    """u_eff = u limited for the coming step: each tank's consumers (thrusters) scaled down when
    the tank cannot feed a full step (such a tank is flagged, w[f + 2 n_tank + i] = 1, to be
    emptied exactly after the step), each effector's own limits (``limit_input``: the wheels')."""
    for k in range(u.shape[0]):
        u_eff[k] = u[k]
    f = propellant_flows(p, ip, x, u, w)
    nt = n_tanks(ip)
    for i in range(nt):
        w[f + 2 * nt + i] = 0.0
    limit_effector_inputs(p, ip, x, u_eff, dt, w, f, nt)


@inline
def post_step(p, ip, x, w):
    """Resets after a full step: tanks that burnt out are exactly empty (also their tank-fed
    masses; rounding would leave ~1e-17 kg), the effectors' own resets, the MRP shadow set."""
    nt = n_tanks(ip)
    f = w_flow(ip)
    empty_burnt_tanks(ip, x, w, f, nt)
    r0 = fed(ip, 0)
    for q in range(n_fed(ip)):
        r = r0 + FED_SIZE * q
        i = ip[r + FED_TANK]
        if i >= 0 and w[f + 2 * nt + i] > 0.0:
            x[offset(ip, r + FED_X_MASS)] = 0.0
    effector_resets(p, ip, x, w, f, nt)
    mrp_shadow_if_needed(x, X_SIGMA_BN)


@jit
def fed_mass_points(p, ip, x, out):
    """out[q] = (anchor, position r) of tank-fed mass q in B, (n_fed, 2, 3): the hinge or rest
    point it moves about and where it is (for drawing)."""
    w = np.empty(ip[IP_W_SIZE])
    xdot = np.empty(x.shape[0])
    equations_of_motion(p, ip, x, np.zeros(ip[IP_N_U]), xdot, w)
    r0 = fed(ip, 0)
    for q in range(n_fed(ip)):
        r = r0 + FED_SIZE * q
        for c in range(3):
            out[q, 0, c] = p[offset(ip, r + FED_P_ANCHOR) + c]
            out[q, 1, c] = w[offset(ip, r + FED_W_MOTION) + c]
