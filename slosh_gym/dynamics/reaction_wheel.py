"""Balanced reaction-wheel effector (Basilisk's ``reactionWheelStateEffector``, BalancedWheels).

A wheel spins about the unit axis gsHat fixed in B with speed Omega relative to B and spin
inertia Js. Its mass and its inertia, Js about gsHat included, are part of the hub's
(``hub.I_hub_Bc`` is the whole rigid vehicle's); what the wheel adds is its relative spin
Js Omega gsHat. With the motor torque u on the wheel (the command) and the friction torque f:

    Js (gsHat.omegaDot + OmegaDot) = u + f                         (the wheel's spin equation)

and the hub's rotational equation [I] omegaDot + w x ([I] w + Js Omega gsHat) + (u + f) gsHat
- Js gsHat gsHat^T omegaDot = L (derived: d/dt of the wheel's momentum Js (gsHat.w + Omega)
gsHat, with OmegaDot substituted), so the wheel's contributions are

    D -= Js gsHat gsHat^T,   vRot -= (u + f) gsHat + Js Omega w x gsHat,
    OmegaDot = (u + f) / Js - gsHat.omegaDot.

Energy 1/2 Js Omega^2 + Js Omega gsHat.w and momentum Js Omega gsHat add to the hub's.

Friction f = -(f_C sign(Omega) + c_v Omega), ramped linearly to zero for |Omega| < 1e-4 rad/s
(Basilisk's limit-cycle guard), at every RK4 stage. Limits apply once per step, before it:
the command is clipped to +-u_max, and a wheel at or above its max speed at the start of the
step gets no torque that would speed it up (braking is allowed) — Basilisk's rule, which can
overshoot the max speed by one step's speed change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from slosh_gym.checks import check_keys, check_name, check_non_negative, check_number, check_positive, check_unit
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit

CONFIG_FIELD = "reaction_wheels"
TANK_FED = False
# p: gsHat_B(3), Js [kg m^2], u_max [N m], Omega_max [rad/s], c_v [N m s], f_C [N m]
P_RW_AXIS = 0
P_RW_JS = 3
P_RW_U_MAX = 4
P_RW_OMEGA_MAX = 5
P_RW_VISCOUS = 6
P_RW_COULOMB = 7
P_SIZE = 8
X_RW_OMEGA = 0  # wheel speed relative to B [rad/s]
X_SIZE = 1
X_VIEW = X_RW_OMEGA  # what ``Spacecraft.effector_blocks`` shows
C_SIZE = 0
U_SIZE = 1  # motor torque command [N m]
INPUT = "wheel_torque"  # its keyword in ``Spacecraft.set_inputs`` (any finite value: the core limits it)
W_TORQUE = 0  # scratch: the torque on the wheel u + f of this evaluation
W_SIZE = 1
OMEGA_LIMIT_CYCLE = 1e-4  # [rad/s], below which the friction ramps linearly to zero


@jit
def friction(p, po, omega_w):
    """Friction torque on the wheel [N m]."""
    fc = p[po + P_RW_COULOMB]
    cv = p[po + P_RW_VISCOUS]
    if abs(omega_w) < OMEGA_LIMIT_CYCLE:
        return -(fc + cv * OMEGA_LIMIT_CYCLE) / OMEGA_LIMIT_CYCLE * omega_w
    return -(math.copysign(fc, omega_w) + cv * omega_w)


@jit
def limit_input(p, po, x, xo, u, uo):
    """Clip the command to +-u_max; no speeding up at or beyond the max speed."""
    u_max = p[po + P_RW_U_MAX]
    cmd = min(max(u[uo], -u_max), u_max)
    omega_w = x[xo + X_RW_OMEGA]
    if abs(omega_w) >= p[po + P_RW_OMEGA_MAX] and omega_w * cmd >= 0.0:
        cmd = 0.0
    u[uo] = cmd


@jit
def mass_props(p, po, x, xo, co, link):
    """Nothing: the wheel's mass and inertia are the hub's."""
    return 0.0, v.ZERO3, v.ZERO33


@jit
def system_terms(p, po, x, xo, co, link, u, uo, omega, mdot, w, wo):
    """(s, s', h, h', A, B, D, vTrans, vRot): only D and vRot (module docstring); stores u + f."""
    gs = v.load3(p, po + P_RW_AXIS)
    js = p[po + P_RW_JS]
    omega_w = x[xo + X_RW_OMEGA]
    torque = u[uo] + friction(p, po, omega_w)
    w[wo + W_TORQUE] = torque
    dvR = v.scale(-1.0, v.add(v.scale(torque, gs), v.scale(js * omega_w, v.cross(omega, gs))))
    return (v.ZERO3, v.ZERO3, v.ZERO3, v.ZERO3, v.ZERO33, v.ZERO33, v.mscale(-js, v.outer(gs, gs)),
            v.ZERO3, dvR)


@jit
def derivatives(p, po, x, xo, co, link, u, uo, w, wo, rDDot_BN_B, omegaDot_BN_B, mdot, xdot):
    """OmegaDot = (u + f) / Js - gsHat.omegaDot."""
    xdot[xo + X_RW_OMEGA] = w[wo + W_TORQUE] / p[po + P_RW_JS] - v.dot(v.load3(p, po + P_RW_AXIS), omegaDot_BN_B)


@jit
def momentum_terms(p, po, x, xo, co, link, omega, mdot):
    """(0, 0, 0, Js Omega gsHat, Js Omega^2 + 2 Js Omega gsHat.w)."""
    gs = v.load3(p, po + P_RW_AXIS)
    h_w = p[po + P_RW_JS] * x[xo + X_RW_OMEGA]
    return 0.0, v.ZERO3, v.ZERO3, v.scale(h_w, gs), h_w * (x[xo + X_RW_OMEGA] + 2.0 * v.dot(gs, omega))


VIEWS = ("wheel_speeds",)


def wheel_speeds(p: np.ndarray, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Reaction-wheel speeds relative to B [rad/s] (``Spacecraft.wheel_speeds()``)."""
    return x[rows[:, L.ROW_X] + X_RW_OMEGA]


def link(cfg, tank_index):
    return -1


def pack(cfg, p, x, c):
    """Parameters and speed of one ``ReactionWheelConfig`` into its blocks."""
    p[P_RW_AXIS:P_RW_AXIS + 3] = cfg.spin_axis
    p[P_RW_JS] = cfg.spin_inertia
    p[P_RW_U_MAX] = cfg.max_torque
    p[P_RW_OMEGA_MAX] = cfg.max_speed
    p[P_RW_VISCOUS] = cfg.viscous_friction
    p[P_RW_COULOMB] = cfg.coulomb_friction
    x[X_RW_OMEGA] = cfg.speed


# --- config section ``reaction_wheels`` (docs/spacecraft_schema.md) ----------------------------------------


@dataclass(frozen=True)
class ReactionWheelConfig:
    name: str
    spin_axis: tuple[float, float, float]  # unit spin axis gsHat_B
    spin_inertia: float  # Js about the spin axis [kg m^2]
    max_torque: float  # motor torque limit [N m]
    max_speed: float  # speed beyond which it is not driven further [rad/s]
    viscous_friction: float = 0.0  # [N m s]
    coulomb_friction: float = 0.0  # [N m]
    speed: float = 0.0  # initial speed relative to B [rad/s]


CONFIG = ReactionWheelConfig


def parse_config(p: str, d: Any) -> ReactionWheelConfig:
    """The reaction_wheels entry at path ``p`` (e.g. ``reaction_wheels[0]``), checked."""
    d = check_keys(p, d, {"name", "spin_axis", "spin_inertia", "max_torque", "max_speed", "viscous_friction",
                          "coulomb_friction", "speed"},
                   {"name", "spin_axis", "spin_inertia", "max_torque", "max_speed"})
    return ReactionWheelConfig(
        name=check_name(f"{p}.name", d["name"]),
        spin_axis=check_unit(f"{p}.spin_axis", d["spin_axis"]),
        spin_inertia=check_positive(f"{p}.spin_inertia", d["spin_inertia"]),
        max_torque=check_positive(f"{p}.max_torque", d["max_torque"]),
        max_speed=check_positive(f"{p}.max_speed", d["max_speed"]),
        viscous_friction=check_non_negative(f"{p}.viscous_friction", d.get("viscous_friction", 0.0)),
        coulomb_friction=check_non_negative(f"{p}.coulomb_friction", d.get("coulomb_friction", 0.0)),
        speed=check_number(f"{p}.speed", d.get("speed", 0.0)),
    )
