"""Rigid hub: its own mass properties, the system terms of the back-substitution and the
3x3 solve (memo 000 Eqs. 74-76).

The hub knows nothing about slosh or tanks: it receives the summed mass properties and the
summed back-substitution contributions of all effectors.
"""

from __future__ import annotations

from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit
from slosh_gym.dynamics.layout import P_HUB_I_BC, P_HUB_MASS, P_HUB_R_BCB


@jit
def mass_props(p):
    """(m_hub, m_hub r_BcB, [I_hub,B]) — Eq. 22."""
    m = p[P_HUB_MASS]
    r = v.load3(p, P_HUB_R_BCB)
    return m, v.scale(m, r), v.madd(v.load33(p, P_HUB_I_BC), v.mscale(m, v.tilde_tilde_t(r)))


@jit
def system_terms(m_sc, s, s_prime, i_sc, i_sc_prime, omega, torque_B):
    """Terms of the whole spacecraft in Eqs. 68-73 (memo 001 Eqs. 31, 53):

    A = m_sc [I], B = -m_sc [c~], C = m_sc [c~], D = [I_sc,B],
    vTrans = -2 [w~] (m_sc c)' - [w~][w~] m_sc c,   vRot = L_B - [w~][I_sc,B] w - [I_sc,B]' w.

    (m_sc c)' = m_sc c' + mdot_sc c (memo 001 Eq. 22); the effectors add their own terms."""
    st = v.tilde(s)
    A = v.mscale(m_sc, v.EYE33)
    B = v.mscale(-1.0, st)
    vT = v.sub(v.scale(-2.0, v.cross(omega, s_prime)), v.cross(omega, v.cross(omega, s)))
    vR = v.sub(v.sub(torque_B, v.cross(omega, v.mv(i_sc, omega))), v.mv(i_sc_prime, omega))
    return A, B, st, i_sc, vT, vR


@jit
def solve(A, B, C, D, vT, vR):
    """omegaDot = (D - C A^-1 B)^-1 (vRot - C A^-1 vTrans); rDDot = A^-1 (vTrans - B omegaDot)
    (Eqs. 75, 76)."""
    a_inv = v.inv(A)
    ca = v.mm(C, a_inv)
    omega_dot = v.mv(v.inv(v.msub(D, v.mm(ca, B))), v.sub(vR, v.mv(ca, vT)))
    r_ddot = v.mv(a_inv, v.sub(vT, v.mv(B, omega_dot)))
    return r_ddot, omega_dot


@jit
def momentum_terms(p, omega):
    """(m, m r_BcB, (m r)' = 0, H_hub about B, 2 T_hub) for memo 000 Eqs. 79-87."""
    m = p[P_HUB_MASS]
    r = v.load3(p, P_HUB_R_BCB)
    i_bc = v.load33(p, P_HUB_I_BC)
    rdot = v.cross(omega, r)
    h = v.add(v.mv(i_bc, omega), v.scale(m, v.cross(r, rdot)))
    return m, v.scale(m, r), v.ZERO3, h, v.dot(omega, v.mv(i_bc, omega)) + m * v.dot(rdot, rdot)
