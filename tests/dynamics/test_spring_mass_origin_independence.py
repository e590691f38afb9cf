"""Tank-fed spring masses in a fully coupled burn: where the body origin B is put changes no
physical acceleration (omegaDot, each rhoDDot, the CoM's). The feed-line torque
(``equations.feed_line_torque``) needs each fed mass's position and rate for that; a spring
mass moving on its rail (rho_dot = 0.05 m/s) makes its rate matter."""

from __future__ import annotations

import pytest

from slosh_gym.validation import scenarios as S
from slosh_gym.validation.origin import origin_dependence, slosh_gym_accelerations

SHIFT = [0.3, -0.2, 0.5]  # B moves by this much (B components) [m]


@pytest.mark.parametrize("depletion", ["fully_coupled", "update_only"])
def test_spring_masses_burning_with_their_tank_do_not_depend_on_the_body_origin(depletion: str) -> None:
    """Measured: at most 2.2e-16 (rad/s^2, m/s^2) for each; held to 1e-14."""
    cfg = S.spring_tank_case()
    cfg["depletion"] = depletion
    cfg["initial_state"]["omega_BN_B"] = [0.05, -0.03, 0.02]
    change = origin_dependence(lambda c: slosh_gym_accelerations(c, [1.0]), cfg, SHIFT)
    assert set(change) == {"omegaDot_BN_B", "pendulum_ddot", "spring_mass_ddot", "rDDot_BN_N"}
    assert max(change.values()) <= 1e-14, change
    assert abs(slosh_gym_accelerations(cfg, [1.0])["spring_mass_ddot"]).min() > 0.3  # the springs do accelerate
