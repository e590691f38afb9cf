"""One spring-mass-damper slosh mass on a tumbling hub, checked by laws rather than formulas:
undamped it keeps energy (the spring's k rho^2 / 2 included) and angular momentum; damped, the
energy it loses is the damper's work, the integral of -c rhoDot^2 (the damper acts between
hub and mass, so it works only through their relative velocity rhoDot pHat); locked, it is the
rigid body with the point mass added. Each runs in about a second without numba (the mutation
runs, ``benchmarks/mutation.py``)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from slosh_gym.spacecraft import Spacecraft
from tests.helpers import hub_carrying, largest_attitude_difference

I_HUB_BC = [[400.0, 12.0, -5.0], [12.0, 300.0, 8.0], [-5.0, 8.0, 200.0]]
HUB = {"mass": 500.0, "r_BcB_B": [0.1, -0.05, 0.2], "I_hub_Bc": I_HUB_BC}
START = {"omega_BN_B": [0.05, -0.1, 0.2], "sigma_BN": [0.1, -0.2, 0.3]}
MASS, STIFFNESS, DAMPING = 20.0, 400.0, 15.0  # [kg], [N/m], [N s/m]: a 0.7 s mode, damping ratio 0.08
REST, DIRECTION = np.array([0.3, 0.2, -0.5]), np.array([0.0, 0.6, 0.8])
DT, STEPS = 2e-3, 500  # 1 s, about 1.4 periods


def one_spring(**fields: Any) -> Spacecraft:
    spring = {"name": "slosh", "mass": MASS, "stiffness": STIFFNESS, "r_PB_B": REST.tolist(),
              "direction": DIRECTION.tolist(), "rho": 0.05, "rho_dot": -0.2, **fields}
    return Spacecraft({"name": "one_spring", "hub": HUB, "initial_state": START, "spring_masses": [spring]})


def total_energy(sc: Spacecraft) -> float:
    e = sc.energy_momentum()
    return e["orb_energy"] + e["rot_energy"]


def run(sc: Spacecraft, damping: float) -> dict[str, Any]:
    """STEPS single steps of DT: energies, the damper's work (Simpson over -c rhoDot^2) and the
    worst relative change of H about the CoM in N."""
    h0 = sc.energy_momentum()["rot_ang_mom_C_N"]
    energy, power, worst_h = [total_energy(sc)], [-damping * sc.spring_mass_states()[0, 1] ** 2], 0.0
    for _ in range(STEPS):
        sc.step(DT, 1)
        energy.append(total_energy(sc))
        power.append(-damping * sc.spring_mass_states()[0, 1] ** 2)
        worst_h = max(worst_h, np.abs(sc.energy_momentum()["rot_ang_mom_C_N"] - h0).max() / np.linalg.norm(h0))
    p = np.array(power)
    work = DT / 3.0 * (p[0] + p[-1] + 4.0 * p[1:-1:2].sum() + 2.0 * p[2:-1:2].sum())  # Simpson, STEPS even
    return {"energy": np.array(energy), "damper_work": work, "worst_h": worst_h}


def test_undamped_spring_mass_keeps_energy_and_momentum() -> None:
    """Measured: energy 5.8e-13, H 3.0e-14 relative (held to 2e-12, 2e-13)."""
    sc = one_spring()
    rho0 = sc.spring_mass_states()[0, 0]
    out = run(sc, 0.0)
    assert abs(sc.spring_mass_states()[0, 0] - rho0) > 1e-3  # the mass does move on its rail
    assert np.abs(out["energy"] / out["energy"][0] - 1.0).max() <= 2e-12
    assert out["worst_h"] <= 2e-13


def test_damped_spring_mass_loses_the_dampers_work_and_keeps_momentum() -> None:
    """Energy falls by 0.543 J of 6.45 J in 1 s; the damper's work matches to 3.6e-10 relative
    (Simpson's error at 2 ms samples of a 0.7 s mode; held to 1e-9); H is kept to 2.1e-14 (held
    to 2e-13)."""
    out = run(one_spring(damping=DAMPING), DAMPING)
    lost = out["energy"][-1] - out["energy"][0]
    assert -0.56 < out["damper_work"] < -0.52
    assert lost == pytest.approx(out["damper_work"], rel=1e-9, abs=0.0)
    assert out["worst_h"] <= 2e-13


def test_a_locked_spring_mass_is_the_rigid_body_with_a_point_mass_added() -> None:
    """Held at its rest point: the motion of a hub carrying that point mass in its mass
    properties. Measured omega and sigma differences 2.8e-17 over 1 s (held to 4e-15)."""
    locked = one_spring(locked=True, rho=0.0, rho_dot=0.0)
    rigid = hub_carrying(HUB, I_HUB_BC, START, MASS, REST)
    worst = largest_attitude_difference(locked, rigid)
    assert np.abs(locked.omega_BN_B - START["omega_BN_B"]).max() > 1e-3
    assert worst <= 4e-15, worst
    np.testing.assert_array_equal(locked.spring_mass_states()[0, :2], 0.0)


def test_the_spacecrafts_mass_properties_count_the_spring_mass_as_a_point_on_its_rail() -> None:
    """m_sc, r_CB and [I_sc,B] of hub + a point mass at r_PB + rho pHat (parallel-axis sums);
    measured exact here, held to 1e-15 of the largest entry (a few roundings)."""
    sc = one_spring()
    point = REST + 0.05 * DIRECTION
    c_hub = np.array(HUB["r_BcB_B"])

    def about_B(mass: float, r: np.ndarray) -> np.ndarray:
        return mass * (r @ r * np.eye(3) - np.outer(r, r))

    mp = sc.mass_properties()
    assert mp["mass"] == pytest.approx(HUB["mass"] + MASS, rel=1e-15)
    np.testing.assert_allclose(mp["r_CB_B"], (HUB["mass"] * c_hub + MASS * point) / (HUB["mass"] + MASS), rtol=1e-15)
    expected = np.array(I_HUB_BC) + about_B(HUB["mass"], c_hub) + about_B(MASS, point)
    np.testing.assert_allclose(mp["I_sc_B"], expected, rtol=0.0, atol=1e-15 * np.abs(expected).max())
