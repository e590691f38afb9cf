"""Fuel-tank effector with depleting mass (memo 001).

The tank is fixed in B at r_TB_B with symmetry axis k3. Its propellant (the part not held
by slosh masses) has mass m, centre of mass r_FcB = r_TB + z k3 and inertia about its own
centre of mass diag(I_perp, I_perp, I_axial) in the tank frame; both come from the tank
model (``tank_models.fuel_properties``). Mass derivatives used for dynamics (``mdot``) are
zero in update-only mode, so the same code gives Eqs. 31/53 and Eqs. 54/55.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from slosh_gym.checks import (
    check_keys,
    check_name,
    check_non_negative,
    check_positive,
    check_unit,
    check_vec3,
    field_error,
)
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics import moving_mass
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit
from slosh_gym.dynamics.tank_models import EMPTYING, TANK_MODEL_NAMES, fuel_density, fuel_properties

CONFIG_FIELD = "tanks"
TANK_FED = False
PROPELLANT_SOURCE = True  # instance i is tank i: the propellant the tank-fed masses and thrusters draw on
# p: r_TB_B(3), k3_B(3) symmetry axis, radius, length, rho, capacity; the link is the model id
P_TANK_R_TB = 0
P_TANK_K3 = 3
P_TANK_RADIUS = 6
P_TANK_LENGTH = 7
P_TANK_RHO = 8
P_TANK_CAPACITY = 9
P_SIZE = 10
# x: propellant mass not held by slosh masses
X_TANK_MASS = 0
X_SIZE = 1
X_MASS = X_TANK_MASS
X_VIEW = X_TANK_MASS  # what ``Spacecraft.effector_blocks`` shows
C_SIZE = 0
U_SIZE = 0
W_SIZE = 9  # scratch: r_FcB, r', r'' of one derivative evaluation
W_MOTION = 0  # r_FcB, r' (for the feed-line torque)


@jit
def axisymmetric(k3, i_perp, i_axial):
    """I_perp ([I] - k3 k3^T) + I_axial k3 k3^T."""
    return v.madd(v.mscale(i_perp, v.EYE33), v.mscale(i_axial - i_perp, v.outer(k3, k3)))


@jit
def fuel_state(p, po, model, m, mdot):
    """(r_FcB_B, r', r'', [I_fuel,Fc]_B, [I_fuel,Fc]'_B) of the propellant.

    An RK4 stage of the step that empties a tank can undershoot m = 0 by rounding (a fused
    multiply-add keeps the residual of m + h mdot); such a stage has the empty tank's geometry."""
    z, zd, zdd, ip_, ia, ipd, iad = fuel_properties(
        model, p[po + P_TANK_RADIUS], p[po + P_TANK_LENGTH], p[po + P_TANK_RHO], max(m, 0.0), mdot, 0.0
    )
    k3 = v.load3(p, po + P_TANK_K3)
    r = v.axpy(z, k3, v.load3(p, po + P_TANK_R_TB))
    return r, v.scale(zd, k3), v.scale(zdd, k3), axisymmetric(k3, ip_, ia), axisymmetric(k3, ipd, iad)


@jit
def mass_props(p, po, x, xo, co, model):
    """(m, m r_FcB, [I_fuel,B]) of the propellant — Eqs. 18-19."""
    m = x[xo + X_TANK_MASS]
    r, _, _, i_fc, _ = fuel_state(p, po, model, m, 0.0)
    return m, v.scale(m, r), v.madd(i_fc, v.mscale(m, v.tilde_tilde_t(r)))


@jit
def system_terms(p, po, x, xo, co, model, u, uo, omega, mdot, w, wo):
    """Everything the propellant adds to the hub's system; keeps its CoM motion (r, r', r'')
    in w[wo:wo + W_TANK_SIZE] for the feed-line torque.

    Returns (s, s', h, h', A, B, D, vTrans, vRot): m r and (m r)' (Eqs. 18, 22), [I_fuel,B] w
    and [I_fuel,B]' w (Eqs. 19, 43, 46), its blocks m [I], -m [r~], [I_fuel,B] of the mass
    matrix (Eq. 31, 53) and the terms of the moving propellant CoM, -2 mdot r' - m r'' in Eq. 31
    and -m [r~] r'' - m [w~][r~] r' - mdot [r~] r' in Eq. 53 (zero without flow)."""
    m = x[xo + X_TANK_MASS]
    r, rp, rpp, i_fc, i_fc_p = fuel_state(p, po, model, m, mdot)
    v.store3(w, wo, r)
    v.store3(w, wo + 3, rp)
    v.store3(w, wo + 6, rpp)
    # the CoM as a point mass, plus the propellant's inertia about its own CoM
    s, sp, h, hp = moving_mass.hub_terms(m, mdot, r, rp, omega)
    h = v.add(h, v.mv(i_fc, omega))
    hp = v.add(hp, v.mv(i_fc_p, omega))
    dvT = v.ZERO3
    dvR = v.ZERO3
    if mdot != 0.0:  # r' = r'' = 0 without flow
        dvT, dvR = moving_mass.relative_motion_rhs(m, mdot, r, rp, rpp, omega)
    A, B, D = moving_mass.point_blocks(m, r)
    return s, sp, h, hp, A, B, v.madd(i_fc, D), dvT, dvR


@jit
def momentum_terms(p, po, x, xo, co, model, omega, mdot):
    """(m, m r, m r', H about B, 2 T) of the propellant: its CoM moving at r' in B (the rate of
    the tank model's CoM at the outflow ``mdot``, as in the equations of motion: 0 in
    update-only mode), plus its inertia about that CoM turning with B."""
    m = x[xo + X_TANK_MASS]
    r, rp, _, i_fc, _ = fuel_state(p, po, model, m, mdot)
    return moving_mass.body_momentum_terms(m, r, rp, i_fc, omega)


@jit
def derivatives(p, po, x, xo, co, model, u, uo, w, wo, rDDot_BN_B, omegaDot_BN_B, mdot, xdot):
    """The propellant mass rate: its share of the tank's outflow."""
    xdot[xo + X_TANK_MASS] = mdot


VIEWS = ("tank_masses",)


def tank_masses(p: np.ndarray, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Propellant in each tank not held by slosh masses [kg] (``Spacecraft.tank_masses()``)."""
    return x[rows[:, L.ROW_X] + X_TANK_MASS]


def link(cfg, tank_index):
    """The tank model's id (``tank_models.TANK_MODEL_NAMES``)."""
    return TANK_MODEL_NAMES.index(cfg.model)


def pack(cfg, p, x, c):
    """Parameters and propellant of one ``TankConfig`` into its blocks."""
    model = TANK_MODEL_NAMES.index(cfg.model)
    # the emptying model's k3 runs from the outlet to the pole (memo 001); the config gives
    # the direction from the centre toward the outlet
    k3 = -np.asarray(cfg.axis) if model == EMPTYING else np.asarray(cfg.axis)
    p[P_TANK_R_TB:P_TANK_R_TB + 3] = cfg.r_TB_B
    p[P_TANK_K3:P_TANK_K3 + 3] = k3
    p[P_TANK_RADIUS] = cfg.radius
    p[P_TANK_LENGTH] = cfg.length
    p[P_TANK_RHO] = fuel_density(model, cfg.radius, cfg.length, cfg.capacity)
    p[P_TANK_CAPACITY] = cfg.capacity
    x[X_TANK_MASS] = cfg.propellant_mass


# --- config section ``tanks`` (docs/spacecraft_schema.md) ----------------------------------------


@dataclass(frozen=True)
class TankConfig:
    name: str
    model: str  # one of TANK_MODEL_NAMES
    r_TB_B: tuple[float, float, float]  # tank centre [m]
    axis: tuple[float, float, float]  # unit symmetry axis; emptying: centre -> outlet
    radius: float  # [m]
    length: float  # full length along the axis [m]: a cylinder's, a sphere's diameter 2 radius
    capacity: float  # propellant mass when full [kg]
    propellant_mass: float  # initial propellant not held by slosh masses [kg]


CONFIG = TankConfig
CYLINDER_MODELS = ("uniform_burn", "centrifugal_burn")


def _tank_length(p: str, model: str, radius: float, d: Mapping[str, Any]) -> float:
    """A cylinder's length (required, > 0); a sphere's is its diameter (if given, it must be 2 radius)."""
    if model in CYLINDER_MODELS:
        if "length" not in d:
            raise ValueError(f"{p}.length: required for the {model} model")
        return check_positive(f"{p}.length", d["length"])
    diameter = 2.0 * radius
    if "length" in d:
        length = check_positive(f"{p}.length", d["length"])
        if not math.isclose(length, diameter, rel_tol=1e-9):
            raise field_error(f"{p}.length", f"a spherical ({model}) tank's length is its diameter "
                                             f"2 radius = {diameter!r}; leave it out", length)
    return diameter


def parse_config(p: str, d: Any) -> TankConfig:
    """The tanks entry at path ``p`` (e.g. ``tanks[0]``), checked."""
    d = check_keys(p, d, {"name", "model", "r_TB_B", "axis", "radius", "length", "capacity", "propellant_mass"},
                   {"name", "model", "radius", "capacity", "propellant_mass"})
    model = d["model"]
    if not isinstance(model, str) or model not in TANK_MODEL_NAMES:
        raise field_error(f"{p}.model", f"must be one of {list(TANK_MODEL_NAMES)}", model)
    radius = check_positive(f"{p}.radius", d["radius"])
    capacity = check_positive(f"{p}.capacity", d["capacity"])
    mass = check_non_negative(f"{p}.propellant_mass", d["propellant_mass"])
    return TankConfig(
        name=check_name(f"{p}.name", d["name"]),
        model=model,
        r_TB_B=check_vec3(f"{p}.r_TB_B", d.get("r_TB_B", [0.0, 0.0, 0.0])),
        axis=check_unit(f"{p}.axis", d.get("axis", [0.0, 0.0, 1.0])),
        radius=radius,
        length=_tank_length(p, model, radius, d),
        capacity=capacity,
        propellant_mass=mass,
    )
