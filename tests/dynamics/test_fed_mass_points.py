"""The points the renderer draws for each tank-fed slosh mass (``equations.fed_mass_points``): its
anchor (the pendulum's hinge) and where the mass is, read from the same motion the equations use."""

from __future__ import annotations

import numpy as np

from slosh_gym.dynamics.equations import fed_mass_points
from slosh_gym.dynamics.pendulum import X_PEND_PHI, X_PEND_THETA
from slosh_gym.dynamics.registry import PENDULUM
from slosh_gym.spacecraft import Spacecraft, state_block


def points(sc: Spacecraft) -> np.ndarray:
    out = np.zeros((len(sc.config.pendulums) + len(sc.config.spring_masses), 2, 3))
    fed_mass_points(sc.p, sc.ip, sc.x, out)
    return out


def test_at_rest_each_pendulum_mass_hangs_its_length_along_its_rest_direction_from_its_hinge() -> None:
    sc = Spacecraft("geo_sat_2000kg")
    got = points(sc)
    for q, pendulum in enumerate(sc.config.pendulums):
        np.testing.assert_allclose(got[q, 0], pendulum.d, rtol=0, atol=1e-15)
        np.testing.assert_allclose(got[q, 1], np.asarray(pendulum.d) + pendulum.length * np.asarray(pendulum.pHat_0[0]),
                                   rtol=0, atol=1e-15)


def test_a_swinging_pendulum_mass_stays_its_length_from_its_hinge_and_leaves_its_rest_point() -> None:
    sc = Spacecraft("geo_sat_2000kg")
    rows = state_block(sc.ip, PENDULUM, 5)
    rng = np.random.default_rng(4)
    sc.x[rows[:, X_PEND_PHI]] = rng.uniform(-0.4, 0.4, len(rows))
    sc.x[rows[:, X_PEND_THETA]] = rng.uniform(-0.4, 0.4, len(rows))
    got = points(sc)
    for q, pendulum in enumerate(sc.config.pendulums):
        rest = np.asarray(pendulum.d) + pendulum.length * np.asarray(pendulum.pHat_0[0])
        assert abs(np.linalg.norm(got[q, 1] - got[q, 0]) - pendulum.length) < 1e-14
        assert np.linalg.norm(got[q, 1] - rest) > 0.05 * pendulum.length
