"""Spherical-pendulum fuel-slosh effector (memo 000).

Each slosh mass m_j hangs from the hinge point d_j (the tank centre T) on a massless rod of
length l_j. Its direction is given by two angles in the pendulum frame P0_j
(pHat_01 along the rod at phi = theta = 0):

    l_j = l_j [cos(phi) cos(theta), sin(phi) cos(theta), -sin(theta)]_P0        (Eq. 36)

The memo's component expressions are written here in vector form with

    e_phi = dl/dphi / l   = -sin(phi) cos(theta) p1 + cos(phi) cos(theta) p2
    e_th  = dl/dtheta / l = -cos(phi) sin(theta) p1 - sin(phi) sin(theta) p2 - cos(theta) p3

so that l' = l (phiDot e_phi + thetaDot e_th) (Eq. 37). The memo's projection of the slosh
mass's angular-momentum equation on p3 and p2' (Eqs. 43, 45) is the projection of Newton's
law for the mass on l e_phi and l e_th (p3 x l = l e_phi, p2' x l = l e_th), which gives
Eqs. 52-61 with e_phi.e_phi = cos^2(theta), e_th.e_th = 1, e_phi.e_th = 0.

Damping follows the erratum of Eq. 32 (dimensionally wrong as printed; docs/physics.md): the damping force on
the mass is F_d = -(m_j / m_j,ref) [D_B] l'_j with [D_B] the symmetric PSD damping matrix in B
components given for the configured mass m_j,ref. While a slosh mass depletes its damping
scales with it (the mode keeps its damping ratio); a fixed D would make the mode's rate D/m_j
unbounded as m_j -> 0 and any fixed-step integrator unstable near burnout. Without depletion
m_j = m_j,ref and this is exactly the erratum's form.

A locked pendulum (``locked``, the rigid reference of a task's ``slosh: false``) holds its mass
at rest on pHat_01 (phi = theta = 0): a point mass fixed in B that still depletes with its tank,
so the two vehicles have the same mass properties at every fill. Its angles never move (zero
a, b, c in Eqs. 77, 78) and it adds the full point-mass blocks to the hub's mass matrix.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from slosh_gym.checks import (
    check_at_rest_if_locked,
    check_bool,
    check_damping,
    check_frame,
    check_keys,
    check_name,
    check_number,
    check_positive,
    check_vec3,
    field_error,
)
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics import moving_mass
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit

CONFIG_FIELD = "pendulums"  # the SpacecraftConfig section of this effector type
TANK_FED = True  # its mass is propellant of the tank it links to, and depletes with it
# p: l, d(3) = r_HB_B (hinge = tank centre T), D_B(9) damping matrix in B [N s/m] at the
# reference (configured) slosh mass, that reference mass [kg], locked (1.0: held at rest in B)
P_PEND_L = 0
P_PEND_D = 1
P_PEND_DAMP = 4
P_PEND_MASS_REF = 13
P_PEND_LOCKED = 14
P_SIZE = 15
P_ANCHOR = P_PEND_D  # the point the slosh mass moves about (drawn by the renderer)
# x: phi, theta, phiDot, thetaDot, mass
X_PEND_PHI = 0
X_PEND_THETA = 1
X_PEND_PHIDOT = 2
X_PEND_THETADOT = 3
X_PEND_MASS = 4
X_SIZE = 5
X_MASS = X_PEND_MASS
# carried state: the pendulum frame, rows of [P0 B] (pHat_01, pHat_02, pHat_03 in B). It is
# state (the frame resets re-base it after full steps) but has no derivative, so the
# integrator carries it without integrating it.
C_SIZE = 9
U_SIZE = 0
# scratch: a_phi(3), b_phi(3), c_phi, a_th(3), b_th(3), c_th (Eqs. 52, 58), then r_PcB and l'
# of the current evaluation (for the feed-line torque)
W_MOTION = 14
W_SIZE = 20
RESET_COS = math.sqrt(0.5)  # reset P0 when |cos(theta)| < sqrt(2)/2 (memo §7, docs/physics.md)


@jit
def kinematics(p, po, x, xo, fo):
    """Rod geometry in B: (l, cos th, sin th, e_phi, e_th, r_PcB, l', l'' at zero angular
    accelerations), Eqs. 6-8 / 36-38."""
    length = p[po + P_PEND_L]
    phi = x[xo + X_PEND_PHI]
    th = x[xo + X_PEND_THETA]
    phid = x[xo + X_PEND_PHIDOT]
    thd = x[xo + X_PEND_THETADOT]
    p1 = v.load3(x, fo)
    p2 = v.load3(x, fo + 3)
    p3 = v.load3(x, fo + 6)
    cf = math.cos(phi)
    sf = math.sin(phi)
    ct = math.cos(th)
    st = math.sin(th)
    lhat = v.add(v.scale(cf * ct, p1), v.add(v.scale(sf * ct, p2), v.scale(-st, p3)))
    e_phi = v.add(v.scale(-sf * ct, p1), v.scale(cf * ct, p2))
    e_th = v.add(v.scale(-cf * st, p1), v.add(v.scale(-sf * st, p2), v.scale(-ct, p3)))
    # second partials: d e_phi/d phi, d e_phi/d theta, d e_th/d theta (= -lhat)
    e_pp = v.add(v.scale(-cf * ct, p1), v.scale(-sf * ct, p2))
    e_pt = v.add(v.scale(sf * st, p1), v.scale(-cf * st, p2))
    l_vec = v.scale(length, lhat)
    l_prime = v.scale(length, v.add(v.scale(phid, e_phi), v.scale(thd, e_th)))
    l_pp0 = v.scale(
        length,
        v.add(v.scale(phid * phid, e_pp), v.add(v.scale(2.0 * phid * thd, e_pt), v.scale(-thd * thd, lhat))),
    )
    r_PcB = v.add(v.load3(p, po + P_PEND_D), l_vec)
    return length, ct, st, e_phi, e_th, r_PcB, l_prime, l_pp0


@jit
def mass_props(p, po, x, xo, co, link):
    """(m, m r_PcB, [I_B]) of the slosh mass as a point mass (Eqs. 3, 22)."""
    m = x[xo + X_PEND_MASS]
    r = kinematics(p, po, x, xo, co)[5]
    return m, v.scale(m, r), v.mscale(m, v.tilde_tilde_t(r))


@jit
def system_terms(p, po, x, xo, co, link, u, uo, omega, mdot, w, wo):
    """Everything the slosh mass adds to the hub's system, in one pass; stores a, b, c of
    Eqs. 52/58 (and r_PcB, l') in w[wo:].

    Returns (s, s', h, h', A, B, D, vTrans, vRot): its first moment m r about B and the
    B-frame derivative (m r)' (Eqs. 23-24), [I_B] w and [I_B]' w (Eq. 22 and its derivative,
    as vectors), its blocks of the mass matrix (C = B^T) and its right-hand sides (Eqs. 72, 73)."""
    m = x[xo + X_PEND_MASS]
    length, ct, st, e_phi, e_th, r, lp, lpp0 = kinematics(p, po, x, xo, co)
    if p[po + P_PEND_LOCKED] != 0.0:
        return locked_terms(m, mdot, r, omega, w, wo)
    phid = x[xo + X_PEND_PHIDOT]
    # acceleration of the mass at zero rDDot_BN, omegaDot: [w~][w~] r_PcB + 2 [w~] l' (Eq. 35, 47;
    # erratum, docs/physics.md: the centripetal term of Eqs. 55/61 is [w~][w~] l_j, not [w~] l_j)
    acc0 = v.add(v.cross(omega, v.cross(omega, r)), v.scale(2.0, v.cross(omega, lp)))
    # damping acceleration F_d / m_j (see the module docstring)
    f_damp = v.scale(-1.0 / p[po + P_PEND_MASS_REF], v.mv(v.load33(p, po + P_PEND_DAMP), lp))
    k_phi = 1.0 / (length * ct * ct)
    c_phi = k_phi * (  # Eq. 55
        v.dot(e_phi, f_damp) - v.dot(e_phi, acc0) + 2.0 * length * phid * x[xo + X_PEND_THETADOT] * ct * st
    )
    k_th = 1.0 / length
    c_th = k_th * (v.dot(e_th, f_damp) - v.dot(e_th, acc0) - length * phid * phid * st * ct)  # Eq. 61
    v.store3(w, wo, v.scale(-k_phi, e_phi))  # a_phi, Eq. 53
    v.store3(w, wo + 3, v.scale(k_phi, v.cross(e_phi, r)))  # b_phi, Eq. 54
    w[wo + 6] = c_phi
    v.store3(w, wo + 7, v.scale(-k_th, e_th))  # a_th, Eq. 59
    v.store3(w, wo + 10, v.scale(k_th, v.cross(e_th, r)))  # b_th, Eq. 60
    w[wo + 13] = c_th
    v.store3(w, wo + W_MOTION, r)
    v.store3(w, wo + W_MOTION + 3, lp)

    s, sp, h, hp = moving_mass.hub_terms(m, mdot, r, lp, omega)
    # Mass-matrix blocks (derived, not in the memo): the hub's share of this mass (m [I],
    # -m [r~], m [r~][r~]^T in Eq. 68's A, B, D) plus Eqs. 68-71's dA, dB, dD. With the
    # orthonormal triad (lhat, e_phi / cos th, e_th) the sums over the two coordinates collapse
    # onto P = [I] - lhat lhat^T: dA = -m P, dB = m ([r~] - lhat n^T), dD = m (n n^T - [r~][r~]^T),
    # n = lhat x r, and the totals are rank one: the rod carries the mass only along lhat.
    lhat = v.scale(1.0 / length, v.sub(r, v.load3(p, po + P_PEND_D)))
    A, B, D = moving_mass.axial_blocks(m, lhat, r)
    # relative acceleration r''_PcB left when rDDot_BN = omegaDot = 0 (Eqs. 72, 73)
    rpp0 = v.add(lpp0, v.scale(length, v.add(v.scale(c_phi, e_phi), v.scale(c_th, e_th))))
    dvT, dvR = moving_mass.relative_motion_rhs(m, mdot, r, lp, rpp0, omega)
    return s, sp, h, hp, A, B, D, dvT, dvR


@jit
def locked_terms(m, mdot, r, omega, w, wo):
    """``system_terms`` of a locked pendulum: a point mass at r fixed in B (l' = l'' = 0), zero
    a, b, c so that its angles stay put."""
    for k in range(W_MOTION):
        w[wo + k] = 0.0
    v.store3(w, wo + W_MOTION, r)
    v.store3(w, wo + W_MOTION + 3, v.ZERO3)
    s, sp, h, hp = moving_mass.hub_terms(m, mdot, r, v.ZERO3, omega)
    A, B, D = moving_mass.point_blocks(m, r)
    return s, sp, h, hp, A, B, D, v.ZERO3, v.ZERO3


@jit
def derivatives(p, po, x, xo, co, link, u, uo, w, wo, rDDot_BN_B, omegaDot_BN_B, mdot, xdot):
    """Pendulum state derivatives from the hub accelerations (Eqs. 77, 78)."""
    xdot[xo + X_PEND_PHI] = x[xo + X_PEND_PHIDOT]
    xdot[xo + X_PEND_THETA] = x[xo + X_PEND_THETADOT]
    xdot[xo + X_PEND_PHIDOT] = (
        v.dot(v.load3(w, wo), rDDot_BN_B) + v.dot(v.load3(w, wo + 3), omegaDot_BN_B) + w[wo + 6]
    )
    xdot[xo + X_PEND_THETADOT] = (
        v.dot(v.load3(w, wo + 7), rDDot_BN_B) + v.dot(v.load3(w, wo + 10), omegaDot_BN_B) + w[wo + 13]
    )
    xdot[xo + X_PEND_MASS] = mdot


@jit
def momentum_terms(p, po, x, xo, co, link, omega, mdot):
    """(m, m r, m r', H about B, 2 T) of the slosh mass for Eqs. 83 and 87 (its r' is its state's)."""
    _, _, _, _, _, r, rp, _ = kinematics(p, po, x, xo, co)
    return moving_mass.momentum_terms(x[xo + X_PEND_MASS], r, rp, omega)


@jit
def unit(a):
    return v.scale(1.0 / math.sqrt(v.norm2(a)), a)


@jit
def reset_frame(p, po, x, xo, fo):
    """Re-base P0 on the rod when |cos(theta)| < sqrt(2)/2 (memo §7, Eqs. 88-89).

    The new frame is the old one turned by phi about p3 and theta about p2', so its first
    axis lies along l_j; phi = theta = 0 afterwards and the rates are recomputed from l'_j,
    which (with l_j) is continuous across the reset. The new axes are re-orthonormalised
    (Gram-Schmidt): built from the old ones alone, each reset would add the old frame's
    rounding to the new one's, and over hundreds of resets the frame would drift away from
    orthonormal (observed: 1e-9 after 120 s of the memo case). Returns True when a reset
    happened."""
    if abs(math.cos(x[xo + X_PEND_THETA])) >= RESET_COS:
        return False
    length, ct, st, e_phi, e_th, r, lp, _ = kinematics(p, po, x, xo, fo)
    cf = math.cos(x[xo + X_PEND_PHI])
    sf = math.sin(x[xo + X_PEND_PHI])
    p1 = v.load3(x, fo)
    p2 = v.load3(x, fo + 3)
    p3 = v.load3(x, fo + 6)
    n1 = unit(v.add(v.scale(cf * ct, p1), v.add(v.scale(sf * ct, p2), v.scale(-st, p3))))
    n2 = v.add(v.scale(-sf, p1), v.scale(cf, p2))
    n2 = unit(v.sub(n2, v.scale(v.dot(n2, n1), n1)))
    n3 = v.cross(n1, n2)
    v.store3(x, fo, n1)
    v.store3(x, fo + 3, n2)
    v.store3(x, fo + 6, n3)
    x[xo + X_PEND_PHI] = 0.0
    x[xo + X_PEND_THETA] = 0.0
    # at phi = theta = 0: l' = l (phiDot p2 - thetaDot p3)  (Eqs. 88, 89)
    x[xo + X_PEND_PHIDOT] = v.dot(lp, n2) / length
    x[xo + X_PEND_THETADOT] = -v.dot(lp, n3) / length
    return True



@jit
def post_step(p, po, x, xo, co, emptied):
    """After a full step: the frame reset (an emptied slosh mass keeps its kinematics)."""
    reset_frame(p, po, x, xo, co)


# --- inspection (Python): ``Spacecraft.<view>()`` --------------------------------------------------
VIEWS = ("pendulum_states", "pendulum_frames", "slosh_positions")


def pendulum_states(p: np.ndarray, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(N, 5): phi, theta [rad], phiDot, thetaDot [rad/s], mass [kg]."""
    return x[L.block(rows, L.ROW_X, X_SIZE)]


def pendulum_frames(p: np.ndarray, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(N, 3, 3): current P0 frames, rows pHat_01..03 in B (re-based by frame resets)."""
    return x[L.block(rows, L.ROW_C, C_SIZE)].reshape(-1, 3, 3)


def slosh_positions(p: np.ndarray, x: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(l_j, l'_j): each slosh mass's position relative to its hinge and its body-frame
    velocity, (N, 3) in B components — continuous across frame resets (Eqs. 36, 37)."""
    st = pendulum_states(p, x, rows)
    frames = pendulum_frames(p, x, rows)
    lengths = p[rows[:, L.ROW_P] + P_PEND_L]
    pos = np.zeros((len(rows), 3))
    vel = np.zeros((len(rows), 3))
    for j in range(len(rows)):
        phi, th, phid, thd = st[j, :4]
        lhat = np.array([math.cos(phi) * math.cos(th), math.sin(phi) * math.cos(th), -math.sin(th)])
        e_phi = np.array([-math.sin(phi) * math.cos(th), math.cos(phi) * math.cos(th), 0.0])
        e_th = np.array([-math.cos(phi) * math.sin(th), -math.sin(phi) * math.sin(th), -math.cos(th)])
        pos[j] = lengths[j] * frames[j].T @ lhat
        vel[j] = lengths[j] * frames[j].T @ (phid * e_phi + thd * e_th)
    return pos, vel


def link(cfg, tank_index):
    """The tank this slosh mass is propellant of (-1: none)."""
    return -1 if cfg.tank is None else tank_index[cfg.tank]


def pack(cfg, p, x, c):
    """Parameters, states and frame of one ``PendulumConfig`` into its blocks."""
    frame = np.asarray(cfg.pHat_0)  # rows: pHat_0k in B, i.e. [P0 B]
    p[P_PEND_L] = cfg.length
    p[P_PEND_D:P_PEND_D + 3] = cfg.d
    # D is given in P0 components; the core uses [D_B] = [B P0] [D] [P0 B], fixed in B
    p[P_PEND_DAMP:P_PEND_DAMP + 9] = (frame.T @ np.asarray(cfg.damping) @ frame).ravel()
    p[P_PEND_MASS_REF] = cfg.mass
    p[P_PEND_LOCKED] = 1.0 if cfg.locked else 0.0
    x[:] = cfg.phi, cfg.theta, cfg.phi_dot, cfg.theta_dot, cfg.mass
    c[:] = frame.ravel()


# --- config section ``pendulums`` (docs/spacecraft_schema.md) ----------------------------------------


@dataclass(frozen=True)
class PendulumConfig:
    name: str
    tank: str | None  # name of the tank whose propellant this slosh mass is
    length: float  # rod length l [m]
    mass: float  # slosh mass [kg]
    d: tuple[float, float, float]  # hinge point r_TB_B [m]
    pHat_0: tuple[tuple[float, ...], ...]  # rows pHat_01, pHat_02, pHat_03 in B
    damping: tuple[tuple[float, ...], ...]  # D in P0 components [N s/m], symmetric PSD
    phi: float = 0.0  # [rad]
    theta: float = 0.0  # [rad]
    phi_dot: float = 0.0  # [rad/s]
    theta_dot: float = 0.0  # [rad/s]
    locked: bool = False  # held at rest on pHat_01, a point mass fixed in B (the rigid reference)


CONFIG = PendulumConfig
# the YAML name of each PendulumConfig.pHat_0 row
FRAME_KEYS = ("pHat_01", "pHat_02", "pHat_03")


def parse_config(p: str, d: Any) -> PendulumConfig:
    """The pendulums entry at path ``p`` (e.g. ``pendulums[0]``), checked."""
    allowed = {"name", "tank", "length", "mass", "d", *FRAME_KEYS, "damping", "phi", "theta", "phi_dot", "theta_dot",
               "locked"}
    d = check_keys(p, d, allowed, {"name", "length", "mass", "d"})
    eye = np.eye(3)
    frame = check_frame(f"{p}.pHat_0", [d.get(key, eye[i]) for i, key in enumerate(FRAME_KEYS)])
    theta = check_number(f"{p}.theta", d.get("theta", 0.0))
    if abs(math.cos(theta)) < 1e-6:
        raise field_error(f"{p}.theta", "must not be +-90 deg (rotate pHat_0 instead)", theta)
    tank = d.get("tank")
    locked = check_bool(f"{p}.locked", d.get("locked", False))
    motion = {key: check_number(f"{p}.{key}", d.get(key, 0.0)) for key in ("phi", "phi_dot", "theta_dot")}
    check_at_rest_if_locked(p, locked, {**motion, "theta": theta})
    return PendulumConfig(
        name=check_name(f"{p}.name", d["name"]),
        tank=None if tank is None else check_name(f"{p}.tank", tank),
        length=check_positive(f"{p}.length", d["length"]),
        mass=check_positive(f"{p}.mass", d["mass"]),
        d=check_vec3(f"{p}.d", d["d"]),
        pHat_0=frame,
        damping=check_damping(f"{p}.damping", d.get("damping", 0.0)),
        phi=check_number(f"{p}.phi", d.get("phi", 0.0)),
        theta=theta,
        phi_dot=check_number(f"{p}.phi_dot", d.get("phi_dot", 0.0)),
        theta_dot=check_number(f"{p}.theta_dot", d.get("theta_dot", 0.0)),
        locked=locked,
    )


def config_entry(entry: dict[str, Any]) -> dict[str, Any]:
    """The schema form of an entry's plain field dict: pHat_0 as its rows pHat_01..03."""
    out = dict(entry)
    out.update(zip(FRAME_KEYS, out.pop("pHat_0"), strict=True))
    return out
