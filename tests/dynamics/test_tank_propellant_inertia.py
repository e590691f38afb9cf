"""A tank's propellant as the spacecraft carries it (``Spacecraft.mass_properties``, through the
tank effector and its model id from the layout arrays), against quadratures of uniform bodies
at the tank centre: a ball over spherical shells (dI = (2/3) r^2 dm), a solid or hollow
cylinder over cylindrical shells (dI_axial = r^2 dm, dI_perp = (r^2 / 2 + L^2 / 12) dm). The
ball fills the tank at a falling density (constant_volume) or shrinks at the full tank's
density (constant_density); the cylinder keeps its shape (uniform_burn) or burns from the axis
outward (centrifugal_burn)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics import tank
from slosh_gym.dynamics.registry import TANK
from slosh_gym.dynamics.tank_models import TANK_MODEL_NAMES
from slosh_gym.spacecraft import Spacecraft

HUB_MASS, HUB_I = 500.0, np.diag([400.0, 300.0, 200.0])  # hub CoM at B
R_TB, AXIS, RADIUS, LENGTH, CAPACITY = np.array([0.3, -0.2, 0.5]), np.array([0.0, 0.6, 0.8]), 0.4, 1.1, 60.0
SPHERES, CYLINDERS = ("constant_volume", "constant_density"), ("uniform_burn", "centrifugal_burn")


def one_tank(model: str, propellant: float) -> Spacecraft:
    hub = {"mass": HUB_MASS, "r_BcB_B": [0.0, 0.0, 0.0], "I_hub_Bc": HUB_I.tolist()}
    length = {"length": LENGTH} if model in CYLINDERS else {}
    return Spacecraft({"name": "one_tank", "hub": hub,
                       "tanks": [{"name": "t", "model": model, "r_TB_B": R_TB.tolist(), "axis": AXIS.tolist(),
                                  "radius": RADIUS, "capacity": CAPACITY, "propellant_mass": propellant, **length}]})


def integral(f, a: float, b: float) -> float:
    return quad(f, a, b, epsabs=0.0, epsrel=1e-13)[0]


def propellant_inertia(model: str, m: float) -> tuple[float, float]:
    """(I_perp, I_axial) of the propellant about its CoM by quadrature over shells."""
    if model in SPHERES:
        rho = CAPACITY / (4.0 / 3.0 * math.pi * RADIUS**3)
        outer = RADIUS if model == "constant_volume" else (m / rho / (4.0 / 3.0 * math.pi)) ** (1.0 / 3.0)
        rho = m / (4.0 / 3.0 * math.pi * outer**3)
        i = integral(lambda r: 2.0 / 3.0 * r * r * 4.0 * math.pi * rho * r * r, 0.0, outer)
        return i, i
    rho = CAPACITY / (math.pi * RADIUS**2 * LENGTH)
    inner = 0.0 if model == "uniform_burn" else math.sqrt(max(RADIUS**2 - m / (rho * math.pi * LENGTH), 0.0))
    rho = m / (math.pi * (RADIUS**2 - inner**2) * LENGTH)

    def shell(r: float) -> float:
        return 2.0 * math.pi * r * LENGTH * rho  # dm / dr

    return (integral(lambda r: (r * r / 2.0 + LENGTH**2 / 12.0) * shell(r), inner, RADIUS),
            integral(lambda r: r * r * shell(r), inner, RADIUS))


@pytest.mark.parametrize("model", SPHERES + CYLINDERS)
@pytest.mark.parametrize("propellant", [60.0, 21.0, 0.5])
def test_the_propellant_is_the_uniform_body_of_its_model_at_the_tank_centre(model: str, propellant: float) -> None:
    i_perp, i_axial = propellant_inertia(model, propellant)
    k = AXIS / np.linalg.norm(AXIS)
    own = i_perp * (np.eye(3) - np.outer(k, k)) + i_axial * np.outer(k, k)
    point = propellant * (R_TB @ R_TB * np.eye(3) - np.outer(R_TB, R_TB))  # parallel axis, its CoM at T
    expected = HUB_I + own + point
    mp = one_tank(model, propellant).mass_properties()
    assert mp["mass"] == pytest.approx(HUB_MASS + propellant, rel=1e-15)
    np.testing.assert_allclose(mp["r_CB_B"], propellant * R_TB / (HUB_MASS + propellant), rtol=1e-14, atol=0.0)
    # measured: 1.4e-16 of the largest entry at most, held to 1e-15
    np.testing.assert_allclose(mp["I_sc_B"], expected, rtol=0.0, atol=1e-15 * np.abs(expected).max())


@pytest.mark.parametrize("model", TANK_MODEL_NAMES)
def test_an_rk4_stage_that_undershoots_empty_has_the_empty_tanks_geometry(model: str) -> None:
    """A stage of the step that empties a tank can reach m = -1e-15 by rounding (``tank.fuel_state``):
    every output is the empty tank's, at the same outflow."""
    sc = one_tank(model, 0.0)
    po, _, _, link, _, _ = L.offsets(sc.ip, L.row(sc.ip, TANK, 0))
    mdot = -0.3
    empty = tank.fuel_state(sc.p, po, link, 0.0, mdot)
    undershoot = tank.fuel_state(sc.p, po, link, -1e-15, mdot)
    for a, b in zip(empty, undershoot, strict=True):
        np.testing.assert_array_equal(np.asarray(b), np.asarray(a))
