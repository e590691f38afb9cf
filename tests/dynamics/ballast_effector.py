"""A toy passive effector for the plug-in contract test: a point mass rigidly attached to the hub
(a ballast) at r_B, with no state of its own. Its whole contract: blocks, config section, hooks.

Not in the registry: ``test_effector_contract`` appends it to a copy of ``EFFECTORS``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from slosh_gym.checks import check_keys, check_name, check_positive, check_vec3
from slosh_gym.dynamics import moving_mass
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit

CONFIG_FIELD = "ballasts"
TANK_FED = False
P_BALLAST_MASS = 0
P_BALLAST_R = 1  # r_B (3): where it sits, from B [m]
P_SIZE = 4
X_SIZE = 0
C_SIZE = 0
W_SIZE = 0
U_SIZE = 0


@jit
def position(p, po):
    return p[po + P_BALLAST_MASS], v.load3(p, po + P_BALLAST_R)


@jit
def mass_props(p, po, x, xo, co, link):
    """(m, m r, m [r~][r~]^T): a point mass about B."""
    m, r = position(p, po)
    return m, v.scale(m, r), v.mscale(m, v.tilde_tilde_t(r))


@jit
def system_terms(p, po, x, xo, co, link, u, uo, omega, mdot, w, wo):
    """The point mass's share of the hub's sums and its rigid blocks; no relative motion."""
    m, r = position(p, po)
    s, sp, h, hp = moving_mass.hub_terms(m, 0.0, r, v.ZERO3, omega)
    A, B, D = moving_mass.point_blocks(m, r)
    return s, sp, h, hp, A, B, D, v.ZERO3, v.ZERO3


@jit
def momentum_terms(p, po, x, xo, co, link, omega, mdot):
    m, r = position(p, po)
    return moving_mass.momentum_terms(m, r, v.ZERO3, omega)


def link(cfg: Any, tank_index: dict[str, int]) -> int:
    return -1


def pack(cfg: Any, p: Any, x: Any, c: Any) -> None:
    p[P_BALLAST_MASS] = cfg.mass
    p[P_BALLAST_R:P_BALLAST_R + 3] = cfg.r_B


@dataclass(frozen=True)
class BallastConfig:
    name: str
    mass: float  # [kg]
    r_B: tuple[float, float, float]  # from B [m]


CONFIG = BallastConfig


def parse_config(p: str, d: Any) -> BallastConfig:
    d = check_keys(p, d, {"name", "mass", "r_B"}, {"name", "mass", "r_B"})
    return BallastConfig(name=check_name(f"{p}.name", d["name"]), mass=check_positive(f"{p}.mass", d["mass"]),
                         r_B=check_vec3(f"{p}.r_B", d["r_B"]))
