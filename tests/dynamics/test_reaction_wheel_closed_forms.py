"""A reaction wheel on the principal axis b3 of a hub at rest: a one-axis system with closed
forms. Its spin equation Js (w3' + Omega') = u + f and the hub's (I3 - Js) w3' = -(u + f)
(I3 includes the wheel) keep H3 = I3 w3 + Js Omega at its start value and give
    Omega' = (u + f) I3 / (Js (I3 - Js)),   w3' = -(u + f) / (I3 - Js):
linear growth for a constant motor torque (which RK4 integrates exactly), linear decay for
Coulomb friction, exponential decay for viscous friction. Then a tumbling hub with two
off-axis wheels keep energy and H in N. Each runs in well under a second without numba (the
mutation runs, ``benchmarks/mutation.py``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from slosh_gym.spacecraft import Spacecraft

I3, JS = 200.0, 0.05  # hub inertia about b3 (wheel included), wheel spin inertia [kg m^2]
SPIN = I3 / (JS * (I3 - JS))  # Omega' per unit torque on the wheel [1 / (kg m^2)]


HUB = {"mass": 100.0, "I_hub_Bc": [[400.0, 0.0, 0.0], [0.0, 300.0, 0.0], [0.0, 0.0, I3]]}
WHEEL = {"spin_inertia": JS, "max_torque": 0.2, "max_speed": 600.0}


def hub_with_wheel(**wheel: Any) -> Spacecraft:
    """The hub at rest with one wheel on b3."""
    rw = {"name": "rw", "spin_axis": [0.0, 0.0, 1.0], **WHEEL, **wheel}
    return Spacecraft({"name": "one_wheel", "hub": HUB, "reaction_wheels": [rw]})


def test_a_constant_motor_torque_spins_wheel_and_hub_apart_linearly() -> None:
    sc = hub_with_wheel()
    sc.step(0.1, 20, wheel_torque=[0.15])
    np.testing.assert_allclose(sc.wheel_speeds(), [0.15 * SPIN * 2.0], rtol=1e-13)
    np.testing.assert_allclose(sc.omega_BN_B, [0.0, 0.0, -0.15 / (I3 - JS) * 2.0], rtol=1e-13, atol=1e-300)
    assert abs(I3 * sc.omega_BN_B[2] + JS * sc.wheel_speeds()[0]) <= 1e-15  # measured 2.8e-16 of 0.3


def test_two_wheels_on_one_axis_each_follow_their_own_command() -> None:
    """Two wheels on b3 driven by u1 and u2: w3' = -(u1 + u2) / (I3 - 2 Js) and
    Omega_i' = u_i / Js - w3' (each wheel's spin equation, H3 = 0 kept), linear in time."""
    commands = [0.15, -0.05]
    sc = Spacecraft({"name": "two_wheels_on_b3", "hub": HUB, "reaction_wheels": [
        {"name": f"rw_{i}", "spin_axis": [0.0, 0.0, 1.0], **WHEEL} for i in range(2)]})
    sc.step(0.1, 20, wheel_torque=commands)
    w3_dot = -sum(commands) / (I3 - 2.0 * JS)
    np.testing.assert_allclose(sc.omega_BN_B, [0.0, 0.0, w3_dot * 2.0], rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(sc.wheel_speeds(), [(u / JS - w3_dot) * 2.0 for u in commands], rtol=1e-13)


def test_a_command_beyond_the_limit_acts_as_the_limit_and_braking_is_allowed_at_max_speed() -> None:
    clipped, limit = hub_with_wheel(), hub_with_wheel()
    clipped.step(0.1, 10, wheel_torque=[-5.0])
    limit.step(0.1, 10, wheel_torque=[-0.2])
    np.testing.assert_array_equal(clipped.x, limit.x)
    at_max = hub_with_wheel(speed=600.0)
    at_max.step(0.1, 10, wheel_torque=[0.2])  # no torque that would speed it up
    np.testing.assert_array_equal(at_max.wheel_speeds(), [600.0])
    at_max.step(0.1, 10, wheel_torque=[-0.2])  # braking
    np.testing.assert_allclose(at_max.wheel_speeds(), [600.0 - 0.2 * SPIN * 1.0], rtol=1e-13)


def test_coulomb_friction_slows_the_wheel_linearly() -> None:
    sc = hub_with_wheel(speed=100.0, coulomb_friction=0.01)
    sc.step(0.1, 20)
    np.testing.assert_allclose(sc.wheel_speeds(), [100.0 - 0.01 * SPIN * 2.0], rtol=1e-13)
    assert I3 * sc.omega_BN_B[2] + JS * sc.wheel_speeds()[0] == pytest.approx(JS * 100.0, rel=1e-14)


def test_viscous_friction_slows_the_wheel_exponentially() -> None:
    """Omega = Omega0 exp(-c SPIN t), to 37 % of its start in 2 s; RK4 at dt = 0.05 s (c SPIN dt =
    0.025, a local error of about (c SPIN dt)^5 / 120 per step): measured relative error 3.3e-9
    (held to 5e-9)."""
    c = 0.025
    sc = hub_with_wheel(speed=-100.0, viscous_friction=c)
    sc.step(0.05, 40)
    exact = -100.0 * math.exp(-c * SPIN * 2.0)
    assert abs(sc.wheel_speeds()[0] / exact - 1.0) <= 5e-9
    assert I3 * sc.omega_BN_B[2] + JS * sc.wheel_speeds()[0] == pytest.approx(JS * -100.0, rel=1e-14)


def test_two_spinning_wheels_on_a_tumbling_hub_keep_energy_and_inertial_momentum() -> None:
    """Torque-free tumble with two wheels off every principal axis: measured relative changes of
    rotational energy and H_N over 10 s, 3.3e-15 and 2.5e-13, held to 2e-14 and 1e-12. At the start
    H_N = [NB] ([I] w + sum Js Omega gsHat) and T = w.[I] w / 2 + sum Js Omega (Omega / 2 + gsHat.w)."""
    wheels = [{"name": "rw_1", "spin_axis": [0.0, 0.6, 0.8], "speed": 300.0},
              {"name": "rw_2", "spin_axis": [0.8, 0.0, -0.6], "speed": -200.0}]
    sc = Spacecraft({"name": "two_wheels", "hub": HUB, "initial_state": {"omega_BN_B": [0.2, -0.3, 0.4]},
                     "reaction_wheels": [{**WHEEL, **w} for w in wheels]})
    omega, inertia = np.array([0.2, -0.3, 0.4]), np.array(HUB["I_hub_Bc"])
    spins = [(np.array(w["spin_axis"]), w["speed"]) for w in wheels]
    start = sc.energy_momentum()
    assert start["rot_ang_mom_C_N"] == pytest.approx(inertia @ omega + sum(JS * s * g for g, s in spins), rel=1e-14)
    assert start["rot_energy"] == pytest.approx(
        0.5 * omega @ inertia @ omega + sum(JS * s * (0.5 * s + g @ omega) for g, s in spins), rel=1e-14)
    worst_e, worst_h = 0.0, 0.0
    for _ in range(10):
        sc.step(0.01, 100)
        now = sc.energy_momentum()
        worst_e = max(worst_e, abs(now["rot_energy"] / start["rot_energy"] - 1.0))
        worst_h = max(worst_h, np.abs(now["rot_ang_mom_C_N"] - start["rot_ang_mom_C_N"]).max()
                      / np.linalg.norm(start["rot_ang_mom_C_N"]))
    assert np.abs(sc.wheel_speeds() - [300.0, -200.0]).min() > 1e-3  # the gyroscopic coupling acts on both
    assert worst_e <= 2e-14 and worst_h <= 1e-12, (worst_e, worst_h)


def test_a_wheel_with_friction_beside_a_spring_mass_keeps_momentum_and_loses_the_frictions_work() -> None:
    """A tumbling hub with an undamped spring mass and a wheel spinning down by viscous friction:
    H_N is kept (friction is internal) and the energy falls by the friction's work, the integral
    of f Omega (Simpson over 2 ms samples), 330 J as the wheel slows from 200 to 164 rad/s in 1 s.
    Measured: H 2.9e-14 relative (held to 3e-13), energy against the work 1.2e-14 relative (held
    to 1e-13)."""
    c = 0.01
    sc = Spacecraft({"name": "wheel_and_spring", "hub": HUB, "initial_state": {"omega_BN_B": [0.05, -0.1, 0.2]},
                     "reaction_wheels": [{"name": "rw", "spin_axis": [0.0, 0.6, 0.8], **WHEEL, "speed": 200.0,
                                          "viscous_friction": c}],
                     "spring_masses": [{"name": "slosh", "mass": 20.0, "stiffness": 400.0, "r_PB_B": [0.3, 0.2, -0.5],
                                        "direction": [1.0, 0.0, 0.0], "rho": 0.05, "rho_dot": -0.2}]})

    def energy() -> float:
        e = sc.energy_momentum()
        return e["orb_energy"] + e["rot_energy"]

    h0 = sc.energy_momentum()["rot_ang_mom_C_N"]
    e0, power, worst_h, dt = energy(), [-c * sc.wheel_speeds()[0] ** 2], 0.0, 2e-3
    for _ in range(500):
        sc.step(dt, 1)
        power.append(-c * sc.wheel_speeds()[0] ** 2)
        worst_h = max(worst_h, np.abs(sc.energy_momentum()["rot_ang_mom_C_N"] - h0).max() / np.linalg.norm(h0))
    p = np.array(power)
    work = dt / 3.0 * (p[0] + p[-1] + 4.0 * p[1:-1:2].sum() + 2.0 * p[2:-1:2].sum())
    assert -340.0 < work < -320.0
    assert energy() - e0 == pytest.approx(work, rel=1e-13, abs=0.0)
    assert worst_h <= 3e-13
