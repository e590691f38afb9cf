"""Origin invariance: moving the body-frame origin B must not change the physics (slosh_gym's
accelerations with and without the shift; Basilisk's for comparison)."""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

import numpy as np

from slosh_gym.config import load_spacecraft_config
from slosh_gym.validation.basilisk import BasiliskOptions
from slosh_gym.validation.compare import mrp_to_dcm_np
from slosh_gym.validation.derivatives import derivative_check, split_ours


def origin_shifted(config: Any, b: Sequence[float]) -> dict[str, Any]:
    """The same spacecraft and initial state described with the body origin moved to B' = B + b
    (b in B): every body-frame position loses b, r_B'N = r_BN + [NB] b, v_B'N = v_BN + [NB] (w x b).
    omegaDot, the pendulum angle and spring-mass accelerations and the CoM motion must not change."""
    from slosh_gym.config import to_dict

    cfg = copy.deepcopy(to_dict(load_spacecraft_config(config)))
    b = np.asarray(b, float)

    def sh(v: Sequence[float]) -> list[float]:
        return (np.asarray(v, float) - b).tolist()

    cfg["hub"]["r_BcB_B"] = sh(cfg["hub"]["r_BcB_B"])
    for t in cfg["tanks"]:
        t["r_TB_B"] = sh(t["r_TB_B"])
    for p in cfg["pendulums"]:
        p["d"] = sh(p["d"])
    for s in cfg["spring_masses"]:
        s["r_PB_B"] = sh(s["r_PB_B"])
    for t in cfg["thrusters"]:
        t["r_ThB_B"] = sh(t["r_ThB_B"])
    s0 = cfg["initial_state"]
    dcm_nb = mrp_to_dcm_np(s0["sigma_BN"]).T
    s0["r_BN_N"] = (np.asarray(s0["r_BN_N"]) + dcm_nb @ b).tolist()
    s0["v_BN_N"] = (np.asarray(s0["v_BN_N"]) + dcm_nb @ np.cross(s0["omega_BN_B"], b)).tolist()
    return cfg


def slosh_gym_accelerations(config: Any, throttle: Sequence[float] | None = None) -> dict[str, np.ndarray]:
    """slosh_gym's xdot blocks at the config's initial state."""
    from slosh_gym.spacecraft import Spacecraft

    sc = Spacecraft(config)
    u = np.zeros(sc.counts["thrusters"]) if throttle is None else np.asarray(throttle, float)
    if len(u):
        sc.set_inputs(throttle=u)
    out = split_ours(sc, sc.derivatives())
    out["sigma_BN"] = sc.sigma_BN
    out["omega_BN_B"] = sc.omega_BN_B
    return out


def basilisk_accelerations(config: Any, dt: float, throttle: Sequence[float] | None = None,
                           options: BasiliskOptions | None = None) -> dict[str, np.ndarray]:
    """Basilisk's xdot blocks at the config's initial state (thrusters firing)."""
    out = dict(derivative_check(config, dt, throttle, [0.0], options=options)[0].basilisk)
    s0 = load_spacecraft_config(config).initial_state
    out["sigma_BN"] = np.asarray(s0.sigma_BN, float)
    out["omega_BN_B"] = np.asarray(s0.omega_BN_B, float)
    return out


def origin_dependence(acc: Any, config: Any, b: Sequence[float]) -> dict[str, float]:
    """max |change| of omegaDot, of the pendulum and spring-mass accelerations and of the inertial CoM-frame
    consistency r''_B' - (r''_B + [NB](w' x b + w x (w x b))) when B moves by b; ``acc`` maps a
    config to its xdot blocks (e.g. ``slosh_gym_accelerations``)."""
    a0 = acc(config)
    a1 = acc(origin_shifted(config, b))
    b = np.asarray(b, float)
    w = a0["omega_BN_B"]
    pred = a0["rDDot_BN_N"] + mrp_to_dcm_np(a0["sigma_BN"]).T @ (np.cross(a0["omegaDot_BN_B"], b)
                                                                  + np.cross(w, np.cross(w, b)))
    return {"omegaDot_BN_B": float(np.max(np.abs(a1["omegaDot_BN_B"] - a0["omegaDot_BN_B"]))),
            "pendulum_ddot": float(np.max(np.abs(a1["pendulum_ddot"] - a0["pendulum_ddot"]), initial=0.0)),
            "spring_mass_ddot": float(np.max(np.abs(a1["spring_mass_ddot"] - a0["spring_mass_ddot"]), initial=0.0)),
            "rDDot_BN_N": float(np.max(np.abs(a1["rDDot_BN_N"] - pred)))}
