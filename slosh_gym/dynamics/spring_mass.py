"""Linear spring-mass-damper fuel-slosh effector (Basilisk's ``linearSpringMassDamper``).

A slosh mass m moves along a unit direction pHat fixed in B, on a spring of stiffness k with
a damper c, about its rest point r_PB (measured from B, also when the mass is a tank's
propellant):

    r_PcB = r_PB + rho pHat,   r'_PcB = rhoDot pHat.

Newton's law for the mass projected on pHat (the rail carries every force across pHat):

    m pHat.(rDDot_BN + omegaDot x r_PcB + rhoDDot pHat + 2 w x r' + w x (w x r_PcB)) = -k rho - c rhoDot

so rhoDDot = -pHat.rDDot_BN + (pHat x r_PcB).omegaDot + c_rho with

    c_rho = (-k rho - c rhoDot) / m - pHat.(w x (w x r_PcB) + 2 w x r')            (derived)

(pHat.(w x r') = 0 as r' is along pHat). Substituted into the system's equations, the mass
adds to the hub's mass matrix what a point mass rigid in B would, less what it is free to do
along pHat (``moving_mass.point_blocks`` minus ``moving_mass.axial_blocks``), and its
relative acceleration c_rho pHat to the right-hand sides (``moving_mass.relative_motion_rhs``).
Its energy includes the spring's, k rho^2 / 2.

k and c are constant while the mass depletes, as in Basilisk (``stiffness_scaling: fixed``, the
default): the mode's frequency sqrt(k / m) rises without bound as the tank drains, and fixed-step
RK4 is stable only while |lambda| dt stays inside its stability region (``RK4_STABLE``; lambda
the mode's eigenvalues, ``step_limits``). ``stiffness_scaling: mass`` scales k and c with the
slosh mass, k m / m_ref and c m / m_ref (m_ref: the configured mass), so the mode keeps the
frequency and damping ratio of the analogy at every fill. A massless spring mass (an empty
tank's) has no dynamics: its derivatives are zero, and the step that empties its tank puts it
back at rest at r_PB.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from slosh_gym.checks import (
    check_at_rest_if_locked,
    check_bool,
    check_keys,
    check_name,
    check_non_negative,
    check_number,
    check_positive,
    check_unit,
    check_vec3,
    field_error,
)
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics import moving_mass
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit

CONFIG_FIELD = "spring_masses"
TANK_FED = True
# p: k [N/m], c [N s/m], r_PB_B(3) rest point, pHat_B(3) unit direction, m_ref [kg] (0: fixed k, c),
# locked (1.0: held at its rest point, a point mass fixed in B that depletes with its tank)
P_SPRING_K = 0
P_SPRING_C = 1
P_SPRING_R_PB = 2
P_SPRING_DIR = 5
P_SPRING_M_REF = 8
P_SPRING_LOCKED = 9
P_SIZE = 10
P_ANCHOR = P_SPRING_R_PB
# x: rho [m], rhoDot [m/s], mass [kg]
X_SPRING_RHO = 0
X_SPRING_RHODOT = 1
X_SPRING_MASS = 2
X_SIZE = 3
X_MASS = X_SPRING_MASS
C_SIZE = 0
U_SIZE = 0
# scratch: r_PcB, r' (for the feed-line torque), b_rho = pHat x r_PcB, c_rho
W_MOTION = 0
W_B = 6
W_C = 9
W_SIZE = 10


@jit
def position(p, po, x, xo):
    """(pHat, r_PcB, r'_PcB)."""
    e = v.load3(p, po + P_SPRING_DIR)
    r = v.axpy(x[xo + X_SPRING_RHO], e, v.load3(p, po + P_SPRING_R_PB))
    return e, r, v.scale(x[xo + X_SPRING_RHODOT], e)


@jit
def stiffness(p, po, m):
    """(k, c) at slosh mass m: fixed, or scaled by m / m_ref (``stiffness_scaling: mass``)."""
    m_ref = p[po + P_SPRING_M_REF]
    scale = m / m_ref if m_ref > 0.0 else 1.0
    return p[po + P_SPRING_K] * scale, p[po + P_SPRING_C] * scale


@jit
def mass_props(p, po, x, xo, co, link):
    """(m, m r_PcB, [I_B]) of the slosh mass as a point mass."""
    m = x[xo + X_SPRING_MASS]
    r = position(p, po, x, xo)[1]
    return m, v.scale(m, r), v.mscale(m, v.tilde_tilde_t(r))


@jit
def system_terms(p, po, x, xo, co, link, u, uo, omega, mdot, w, wo):
    """(s, s', h, h', A, B, D, vTrans, vRot) of the slosh mass (module docstring); stores
    r_PcB, r', b_rho and c_rho in w[wo:]."""
    m = x[xo + X_SPRING_MASS]
    e, r, rp = position(p, po, x, xo)
    if p[po + P_SPRING_LOCKED] != 0.0:  # at rest at r_PB (rho = rhoDot = 0): the full point-mass blocks
        v.store3(w, wo + W_MOTION, r)
        v.store3(w, wo + W_MOTION + 3, v.ZERO3)
        s, sp, h, hp = moving_mass.hub_terms(m, mdot, r, v.ZERO3, omega)
        A, B, D = moving_mass.point_blocks(m, r)
        return s, sp, h, hp, A, B, D, v.ZERO3, v.ZERO3
    inv_m = 1.0 / m if m > 0.0 else 0.0
    k, c = stiffness(p, po, m)
    spring = -k * x[xo + X_SPRING_RHO] - c * x[xo + X_SPRING_RHODOT]
    acc0 = v.add(v.cross(omega, v.cross(omega, r)), v.scale(2.0, v.cross(omega, rp)))
    c_rho = spring * inv_m - v.dot(e, acc0)
    v.store3(w, wo + W_MOTION, r)
    v.store3(w, wo + W_MOTION + 3, rp)
    v.store3(w, wo + W_B, v.cross(e, r))
    w[wo + W_C] = c_rho
    s, sp, h, hp = moving_mass.hub_terms(m, mdot, r, rp, omega)
    A, B, D = moving_mass.point_blocks(m, r)
    dA, dB, dD = moving_mass.axial_blocks(m, e, r)
    dvT, dvR = moving_mass.relative_motion_rhs(m, mdot, r, rp, v.scale(c_rho, e), omega)
    return s, sp, h, hp, v.msub(A, dA), v.msub(B, dB), v.msub(D, dD), dvT, dvR


@jit
def derivatives(p, po, x, xo, co, link, u, uo, w, wo, rDDot_BN_B, omegaDot_BN_B, mdot, xdot):
    """rho' = rhoDot, rhoDot' = -pHat.rDDot + b_rho.omegaDot + c_rho, m' = mdot (zero when massless
    or locked)."""
    xdot[xo + X_SPRING_MASS] = mdot
    if x[xo + X_SPRING_MASS] > 0.0 and p[po + P_SPRING_LOCKED] == 0.0:
        xdot[xo + X_SPRING_RHO] = x[xo + X_SPRING_RHODOT]
        xdot[xo + X_SPRING_RHODOT] = (v.dot(v.load3(w, wo + W_B), omegaDot_BN_B) + w[wo + W_C]
                                      - v.dot(v.load3(p, po + P_SPRING_DIR), rDDot_BN_B))
    else:
        xdot[xo + X_SPRING_RHO] = 0.0
        xdot[xo + X_SPRING_RHODOT] = 0.0


@jit
def momentum_terms(p, po, x, xo, co, link, omega, mdot):
    """(m, m r, m r', H about B, 2 T) of the slosh mass; 2 T includes the spring's k rho^2."""
    _, r, rp = position(p, po, x, xo)
    m, s, sp, h, two_t = moving_mass.momentum_terms(x[xo + X_SPRING_MASS], r, rp, omega)
    rho = x[xo + X_SPRING_RHO]
    return m, s, sp, h, two_t + stiffness(p, po, m)[0] * rho * rho


@jit
def post_step(p, po, x, xo, co, emptied):
    """The step that emptied its tank leaves the (massless) slosh mass at rest at r_PB."""
    if emptied:
        x[xo + X_SPRING_RHO] = 0.0
        x[xo + X_SPRING_RHODOT] = 0.0


def link(cfg, tank_index):
    """The tank this slosh mass is propellant of (-1: none)."""
    return -1 if cfg.tank is None else tank_index[cfg.tank]


def pack(cfg, p, x, c):
    """Parameters and states of one ``SpringMassConfig`` into its blocks."""
    p[P_SPRING_K] = cfg.stiffness
    p[P_SPRING_C] = cfg.damping
    p[P_SPRING_R_PB:P_SPRING_R_PB + 3] = cfg.r_PB_B
    p[P_SPRING_DIR:P_SPRING_DIR + 3] = cfg.direction
    p[P_SPRING_M_REF] = cfg.mass if cfg.stiffness_scaling == "mass" else 0.0
    p[P_SPRING_LOCKED] = 1.0 if cfg.locked else 0.0
    x[:] = cfg.rho, cfg.rho_dot, cfg.mass


# |lambda| dt of RK4's stability boundary, rounded down: 2.785 on the negative real axis (an
# overdamped mode), 2.828 on the imaginary axis (an undamped one)
RK4_STABLE = 2.78


def step_limits(p: np.ndarray, rows: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(largest stable RK4 step [s], |lambda| [1/s], mass [kg]) of every spring mass's mode
    m rho'' + c rho' + k rho = 0 at the state ``x`` (p, x: one spacecraft's, or a batch's with a
    leading axis; rows: the spring masses' ``layout.table``); inf for a massless or locked spring
    mass, which has no dynamics."""
    po, xo = rows[:, L.ROW_P] & L.OFFSET_MASK, rows[:, L.ROW_X] & L.OFFSET_MASK
    m = x[..., xo + X_SPRING_MASS]
    m_ref = p[..., po + P_SPRING_M_REF]
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(m_ref > 0.0, m / np.where(m_ref > 0.0, m_ref, 1.0), 1.0)
        k, c = p[..., po + P_SPRING_K] * scale, p[..., po + P_SPRING_C] * scale
        half = c / (2.0 * m)
        # the eigenvalues -c/2m +- sqrt((c/2m)^2 - k/m): |lambda| = sqrt(k/m) while underdamped
        rate = np.where(half * half > k / m, half + np.sqrt(np.maximum(half * half - k / m, 0.0)), np.sqrt(k / m))
        rate = np.where((m > 0.0) & (p[..., po + P_SPRING_LOCKED] == 0.0), rate, 0.0)
        return np.where(rate > 0.0, RK4_STABLE / rate, np.inf), rate, m


def step_error(names: list[str], p: np.ndarray, rows: np.ndarray, x: np.ndarray, dt: float,
               step: str = "dt") -> str | None:
    """What is wrong, if a spring mass's mode at the state ``x`` is beyond RK4's stability for
    the step ``dt`` (``step_limits``), naming the first such spring mass (and, for a batch's
    (p, x) with a leading axis, the sub-envs where it is); else None."""
    limit, rate, mass = step_limits(p, rows, x)
    bad = dt > limit
    if not bad.any():
        return None
    bad_rows, prefix = np.flatnonzero(bad.any(axis=-1)), ""
    if x.ndim == 2:
        i = int(bad_rows[0])
        limit, rate, mass, bad = limit[i], rate[i], mass[i], bad[i]
        prefix = f"sub-envs {bad_rows.tolist()} (first: {i}): "
    j = int(np.flatnonzero(bad)[0])
    return (f"{prefix}spring_masses[{j}] {names[j]!r}: its mode (|lambda| = {rate[j]:.4g} rad/s at {mass[j]:.4g} kg "
            f"of slosh mass) needs an RK4 step below {limit[j]:.4g} s ({step}={dt}); use a smaller step, or "
            "stiffness_scaling: mass, which keeps the analogy's mode frequency as the tank drains")


VIEWS = ("spring_mass_states",)


def spring_mass_states(p: np.ndarray, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(N, 3): rho [m], rhoDot [m/s], mass [kg] of each spring slosh mass."""
    return x[L.block(rows, L.ROW_X, X_SIZE)]


# --- config section ``spring_masses`` (docs/spacecraft_schema.md) ----------------------------------------


@dataclass(frozen=True)
class SpringMassConfig:
    name: str
    tank: str | None  # name of the tank whose propellant this slosh mass is
    mass: float  # slosh mass [kg]
    r_PB_B: tuple[float, float, float]  # rest point, from B [m]
    direction: tuple[float, float, float]  # unit direction pHat of the motion
    stiffness: float  # k [N/m]
    damping: float = 0.0  # c [N s/m]
    rho: float = 0.0  # displacement from the rest point along pHat [m]
    rho_dot: float = 0.0  # [m/s]
    stiffness_scaling: str = "fixed"  # fixed (Basilisk) | mass: k and c scale with mass / this mass
    locked: bool = False  # held at its rest point, a point mass fixed in B (the rigid reference)


CONFIG = SpringMassConfig


def parse_config(p: str, d: Any) -> SpringMassConfig:
    """The spring_masses entry at path ``p`` (e.g. ``spring_masses[0]``), checked."""
    d = check_keys(p, d, {"name", "tank", "mass", "r_PB_B", "direction", "stiffness", "damping", "rho", "rho_dot",
                          "stiffness_scaling", "locked"}, {"name", "mass", "r_PB_B", "direction", "stiffness"})
    scaling = d.get("stiffness_scaling", "fixed")
    if scaling not in ("fixed", "mass"):
        raise field_error(f"{p}.stiffness_scaling", "must be fixed or mass", scaling)
    tank = d.get("tank")
    locked = check_bool(f"{p}.locked", d.get("locked", False))
    check_at_rest_if_locked(p, locked, {key: check_number(f"{p}.{key}", d.get(key, 0.0)) for key in ("rho", "rho_dot")})
    return SpringMassConfig(
        name=check_name(f"{p}.name", d["name"]),
        tank=None if tank is None else check_name(f"{p}.tank", tank),
        mass=check_positive(f"{p}.mass", d["mass"]),
        r_PB_B=check_vec3(f"{p}.r_PB_B", d["r_PB_B"]),
        direction=check_unit(f"{p}.direction", d["direction"]),
        stiffness=check_positive(f"{p}.stiffness", d["stiffness"]),
        damping=check_non_negative(f"{p}.damping", d.get("damping", 0.0)),
        rho=check_number(f"{p}.rho", d.get("rho", 0.0)),
        rho_dot=check_number(f"{p}.rho_dot", d.get("rho_dot", 0.0)),
        stiffness_scaling=scaling,
        locked=locked,
    )
