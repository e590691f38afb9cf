"""Thruster effector: force, torque about B, mass flow and the depletion terms of memo 001.

A thruster at r_ThB (nozzle point N_j) pushes along tHat with F = throttle * F_max and
draws mdot_noz = F / (Isp g0) (Eq. 29) from its feeding tank. It has no state (a dynamic
effector in Basilisk's terms): its input is its throttle, its link its feeding tank.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from slosh_gym.checks import check_keys, check_name, check_non_negative, check_positive, check_unit, check_vec3
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit
from slosh_gym.dynamics.layout import G0

CONFIG_FIELD = "thrusters"
TANK_FED = False
# p: r_ThB_B(3) nozzle location, tHat_B(3) force direction, F_max, Isp, nozzle area
P_THR_R = 0
P_THR_DIR = 3
P_THR_FMAX = 6
P_THR_ISP = 7
P_THR_AREA = 8
P_SIZE = 9
X_SIZE = 0
C_SIZE = 0
W_SIZE = 0
U_SIZE = 1  # throttle in [0, 1]
INPUT = "throttle"  # its keyword in ``Spacecraft.set_inputs``
INPUT_BOUNDS = (0.0, 1.0)


@jit
def flow(p, po, throttle):
    """Nozzle mass flow F / (Isp g0) [kg/s], >= 0."""
    return throttle * p[po + P_THR_FMAX] / (p[po + P_THR_ISP] * G0)


@jit
def nozzle(p, po):
    """r_ThB_B, where its propellant leaves the spacecraft (the feed line's end)."""
    return v.load3(p, po + P_THR_R)


@jit
def contributions(p, po, throttle, omega, coupled):
    """(dvTrans, dvRot) of one thruster.

    Thrust F and its torque [r~] F about B always act. With fully coupled depletion the
    exhaust also adds the transport (Coriolis) term -2 [w~] (mdot_noz r_N) of Eq. 31 and the
    jet-damping part of -[K] w in Eq. 53, with Eq. 52's nozzle integral:
    -mdot_noz ([r~][r~]^T + A/(4 pi) [BM] diag(2,1,1) [BM]^T) w; [BM] diag(2,1,1) [BM]^T is
    [I] + tHat tHat^T because the nozzle frame's first axis is along the exhaust (-tHat).
    Here mdot_noz > 0 is the outflow (the memo's mdot_noz is its negative)."""
    f = throttle * p[po + P_THR_FMAX]
    t_hat = v.load3(p, po + P_THR_DIR)
    r = v.load3(p, po + P_THR_R)
    force = v.scale(f, t_hat)
    dvT = force
    dvR = v.cross(r, force)
    if coupled:
        mdot = flow(p, po, throttle)
        dvT = v.add(dvT, v.scale(-2.0 * mdot, v.cross(omega, r)))
        k = v.madd(v.tilde_tilde_t(r), v.mscale(p[po + P_THR_AREA] / (4.0 * 3.141592653589793),
                                                  v.madd(v.EYE33, v.outer(t_hat, t_hat))))
        dvR = v.sub(dvR, v.scale(mdot, v.mv(k, omega)))
    return dvT, dvR


def link(cfg, tank_index):
    """The feeding tank's index."""
    return tank_index[cfg.tank]


def pack(cfg, p, x, c):
    """Parameters of one ``ThrusterConfig`` into its block."""
    p[P_THR_R:P_THR_R + 3] = cfg.r_ThB_B
    p[P_THR_DIR:P_THR_DIR + 3] = cfg.direction
    p[P_THR_FMAX] = cfg.max_thrust
    p[P_THR_ISP] = cfg.isp
    p[P_THR_AREA] = cfg.nozzle_area


# --- config section ``thrusters`` (docs/spacecraft_schema.md) ----------------------------------------


@dataclass(frozen=True)
class ThrusterConfig:
    name: str
    tank: str  # feeding tank
    r_ThB_B: tuple[float, float, float]  # nozzle location [m]
    direction: tuple[float, float, float]  # unit force direction on the spacecraft
    max_thrust: float  # [N]
    isp: float  # [s]
    nozzle_area: float = 0.0  # exit area for jet damping [m^2]


CONFIG = ThrusterConfig


def parse_config(p: str, d: Any) -> ThrusterConfig:
    """The thrusters entry at path ``p`` (e.g. ``thrusters[0]``), checked."""
    d = check_keys(p, d, {"name", "tank", "r_ThB_B", "direction", "max_thrust", "isp", "nozzle_area"},
                   {"name", "tank", "r_ThB_B", "direction", "max_thrust", "isp"})
    return ThrusterConfig(
        name=check_name(f"{p}.name", d["name"]),
        tank=check_name(f"{p}.tank", d["tank"]),
        r_ThB_B=check_vec3(f"{p}.r_ThB_B", d["r_ThB_B"]),
        direction=check_unit(f"{p}.direction", d["direction"]),
        max_thrust=check_positive(f"{p}.max_thrust", d["max_thrust"]),
        isp=check_positive(f"{p}.isp", d["isp"]),
        nozzle_area=check_non_negative(f"{p}.nozzle_area", d.get("nozzle_area", 0.0)),
    )
