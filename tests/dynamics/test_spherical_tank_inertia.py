"""The propellant of a spherical tank as the spacecraft carries it (``Spacecraft.mass_properties``,
through the tank effector and its model id from the layout arrays): a uniform ball at the tank
centre. Its inertia comes here from a quadrature over spherical shells, dI = (2/3) r^2 dm with
dm = 4 pi rho r^2 dr; the ball fills the tank at a falling density (constant_volume) or shrinks
at the full tank's density (constant_density)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from slosh_gym.spacecraft import Spacecraft

HUB_MASS, HUB_I = 500.0, np.diag([400.0, 300.0, 200.0])  # hub CoM at B
R_TB, RADIUS, CAPACITY = np.array([0.3, -0.2, 0.5]), 0.4, 60.0


def ball_inertia(mass: float, radius: float) -> float:
    """Moment of inertia of a uniform ball about a diameter, by quadrature over shells."""
    rho = mass / (4.0 / 3.0 * math.pi * radius**3)
    return quad(lambda r: 2.0 / 3.0 * r * r * 4.0 * math.pi * rho * r * r, 0.0, radius, epsabs=0.0, epsrel=1e-13)[0]


@pytest.mark.parametrize("model", ["constant_volume", "constant_density"])
@pytest.mark.parametrize("propellant", [60.0, 21.0, 0.5])
def test_spherical_propellant_is_a_uniform_ball_at_the_tank_centre(model: str, propellant: float) -> None:
    hub = {"mass": HUB_MASS, "r_BcB_B": [0.0, 0.0, 0.0], "I_hub_Bc": HUB_I.tolist()}
    sc = Spacecraft({"name": "one_tank", "hub": hub,
                     "tanks": [{"name": "t", "model": model, "r_TB_B": R_TB.tolist(), "axis": [0.0, 0.6, 0.8],
                                "radius": RADIUS, "capacity": CAPACITY, "propellant_mass": propellant}]})
    full_density = CAPACITY / (4.0 / 3.0 * math.pi * RADIUS**3)
    radius = RADIUS if model == "constant_volume" else (propellant / full_density / (4.0 / 3.0 * math.pi)) ** (1 / 3)
    point = propellant * (R_TB @ R_TB * np.eye(3) - np.outer(R_TB, R_TB))  # parallel axis, the ball's CoM at T
    expected = HUB_I + ball_inertia(propellant, radius) * np.eye(3) + point
    mp = sc.mass_properties()
    assert mp["mass"] == pytest.approx(HUB_MASS + propellant, rel=1e-15)
    np.testing.assert_allclose(mp["r_CB_B"], propellant * R_TB / (HUB_MASS + propellant), rtol=1e-14, atol=0.0)
    # measured: 1.4e-16 of the largest entry at most, held to 1e-15
    np.testing.assert_allclose(mp["I_sc_B"], expected, rtol=0.0, atol=1e-15 * np.abs(expected).max())
