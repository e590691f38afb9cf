"""Shared helpers for the physics tests."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from slosh_gym.config import load_spacecraft_config, to_dict
from slosh_gym.dynamics.attitude import mrp_to_dcm
from slosh_gym.dynamics.layout import G0
from slosh_gym.dynamics.tank import CYLINDER_MODELS
from slosh_gym.simulate import relative_change
from slosh_gym.spacecraft import Spacecraft

QUANTITIES = ("orb_energy", "rot_energy", "orb_ang_mom_N", "rot_ang_mom_C_N")
F, ISP = 800.0, 250.0  # the burning thruster of ``burn_case`` [N], [s]
MDOT = F / (ISP * G0)  # its mass flow [kg/s]


def memo_case(**changes: Any) -> dict[str, Any]:
    """The memo 000 test case as a dict, with top-level keys replaced."""
    cfg = to_dict(load_spacecraft_config("memo_test_case"))
    cfg = copy.deepcopy(cfg)
    cfg.update(changes)
    return cfg


def relative_drift(before: dict[str, Any], after: dict[str, Any]) -> dict[str, float]:
    """Max over components of |after - before| / |before| for each conserved quantity
    (``slosh_gym.simulate.relative_change``, without lin_mom_N)."""
    drift = relative_change(before, after)
    return {key: drift[key] for key in QUANTITIES}


def run_drift(config: Any, dt: float, duration: float, record: int = 0) -> tuple[dict[str, float], Spacecraft]:
    """Integrate with zero input; the worst drift seen at ``record`` evenly spaced checkpoints
    (or only at the end when record == 0)."""
    sc = Spacecraft(config)
    e0 = sc.energy_momentum()
    n = int(round(duration / dt))
    chunks = [n] if record == 0 else [n // record] * record
    worst = {k: 0.0 for k in QUANTITIES}
    for c in chunks:
        sc.step(dt, c)
        d = relative_drift(e0, sc.energy_momentum())
        worst = {k: max(worst[k], d[k]) for k in QUANTITIES}
    return worst, sc


def burn_case(model: str, depletion: str) -> dict:
    """Hub + a burning tank of `model` holding two slosh masses + an idle tank with its own
    slosh mass (it keeps sloshing after burnout, so conservation then is not trivial)."""
    return {
        "name": f"burn_{model}",
        "depletion": depletion,
        "hub": {"mass": 800.0, "r_BcB_B": [0.05, -0.02, 0.3], "I_hub_Bc": [[500, 5, 0], [5, 450, -3], [0, -3, 380]]},
        "initial_state": {"r_BN_N": [10.0, -20.0, 5.0], "v_BN_N": [1.0, 0.5, -0.2],
                          "omega_BN_B": [0.02, -0.03, 0.05]},
        "tanks": [
            {"name": "burning", "model": model, "r_TB_B": [0.4, 0.1, 0.2], "axis": [0.2, 0.1, -1.0],
             "radius": 0.4, "length": 1.0 if model in CYLINDER_MODELS else 0.8,  # a sphere's: its diameter
             "capacity": 60.0, "propellant_mass": 6.0},
            {"name": "idle", "model": "constant_volume", "r_TB_B": [-0.4, 0.0, 0.2], "radius": 0.3,
             "capacity": 50.0, "propellant_mass": 20.0},
        ],
        "pendulums": [
            {"name": "s1", "tank": "burning", "length": 0.3, "mass": 2.0, "d": [0.4, 0.1, 0.2],
             "phi_dot": 0.2, "theta_dot": 0.1},
            {"name": "s2", "tank": "burning", "length": 0.2, "mass": 1.0, "d": [0.4, 0.1, 0.2],
             "pHat_01": [0, 0, -1], "pHat_02": [0, 1, 0], "pHat_03": [1, 0, 0], "phi_dot": -0.1},
            {"name": "s3", "tank": "idle", "length": 0.25, "mass": 6.0, "d": [-0.4, 0.0, 0.2],
             "phi_dot": 0.3, "theta_dot": -0.2},
        ],
        # thrust line close to the initial CoM (0.046, -0.015, 0.295): a moderate spin-up
        "thrusters": [{"name": "main", "tank": "burning", "r_ThB_B": [0.04, -0.01, -0.5],
                       "direction": [0.0, 0.0, 1.0], "max_thrust": F, "isp": ISP, "nozzle_area": 0.02}],
    }



def broken(path: str, value: Any) -> dict[str, Any]:
    """The burn case with the field at `path` (dotted, [k] indices) set to `value`."""
    cfg = burn_case("emptying", "fully_coupled")
    node = cfg
    keys = path.replace("[", ".").replace("]", "").split(".")
    for key in keys[:-1]:
        node = node[int(key)] if key.isdigit() else node[key]
    last = keys[-1]
    if value is KeyError:
        del node[last]
    else:
        node[int(last) if last.isdigit() else last] = value
    return cfg


# ---- environments

NO_RANDOMIZATION = {k: None for k in ("fill_fraction", "slosh_mass_scale", "slosh_length_scale",
                                      "slosh_damping_scale", "inertia_scale", "com_offset_m", "torque_scale",
                                      "thrust_scale")}

STILL = {"max_error_deg": 0.0, "max_rate_deg_s": 0.0, "slosh_angle_deg": 0.0, "slosh_rate_deg_s": 0.0}


def dcm(sigma: Any) -> np.ndarray:
    return np.array(mrp_to_dcm(tuple(float(c) for c in sigma))).reshape(3, 3)


def mrp_of(dcm_bn: np.ndarray) -> np.ndarray:
    """sigma with mrp_to_dcm(sigma) == dcm_bn (checked)."""
    sigma = Rotation.from_matrix(dcm_bn.T).as_mrp()
    np.testing.assert_allclose(dcm(sigma), dcm_bn, atol=1e-12)
    return sigma


def rotation_about(axis: int, angle: float) -> np.ndarray:
    """[B'B] of B' turned by angle about b_axis (the DCM of that rotation)."""
    return Rotation.from_rotvec(angle * np.eye(3)[axis]).as_matrix().T


def assert_drawn(png: Any, min_pixels: int = 300) -> np.ndarray:
    """A figure file that holds a drawing: a PNG of at least ``min_pixels`` on each side whose
    grey levels vary (not a blank page); returns its grey levels."""
    from PIL import Image

    with Image.open(png) as image:
        assert image.format == "PNG", image.format
        grey = np.asarray(image.convert("L"), dtype=float)
    assert min(grey.shape) >= min_pixels, grey.shape
    assert grey.std() > 10.0, f"{png}: a blank figure (grey-level spread {grey.std():.1f})"
    return grey


def hub_carrying(hub: dict[str, Any], inertia_hub_bc: Any, start: dict[str, Any], mass: float,
                 point: np.ndarray) -> Spacecraft:
    """A rigid spacecraft: ``hub`` with a point ``mass`` at ``point`` (B) folded into its mass
    properties (combined mass, CoM, and inertia about that CoM by the parallel-axis theorem)."""
    m_hub, c_hub = hub["mass"], np.array(hub["r_BcB_B"])
    m = m_hub + mass
    com = (m_hub * c_hub + mass * point) / m

    def steiner(mm: float, r: np.ndarray) -> np.ndarray:
        return mm * (r @ r * np.eye(3) - np.outer(r, r))

    inertia = np.array(inertia_hub_bc) + steiner(m_hub, c_hub - com) + steiner(mass, point - com)
    return Spacecraft({"name": "rigid", "hub": {"mass": m, "r_BcB_B": com.tolist(), "I_hub_Bc": inertia.tolist()},
                       "initial_state": start})


def largest_attitude_difference(a: Spacecraft, b: Spacecraft, rounds: int = 10, dt: float = 0.01,
                                substeps: int = 10) -> float:
    """The largest difference of omega_BN_B or sigma_BN between two spacecraft stepped side by side."""
    worst = 0.0
    for _ in range(rounds):
        a.step(dt, substeps)
        b.step(dt, substeps)
        worst = max(worst, np.abs(a.omega_BN_B - b.omega_BN_B).max(), np.abs(a.sigma_BN - b.sigma_BN).max())
    return worst
