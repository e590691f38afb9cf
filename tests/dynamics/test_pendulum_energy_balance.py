"""One spherical-pendulum slosh mass on a tumbling hub, checked by laws rather than formulas:
undamped it keeps energy and angular momentum through frame resets; damped, the energy it
loses is the damper's work, the integral of F_d . l' = -(m / m_ref) l'^T [D_B] l' (an internal
force between the hub and the mass does work only through their relative velocity l'); locked,
it is the rigid body with the point mass added. Each runs in about a second without numba
(the mutation runs, ``benchmarks/mutation.py``)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from slosh_gym.spacecraft import Spacecraft
from tests.helpers import hub_carrying, largest_attitude_difference

I_HUB_BC = [[400.0, 12.0, -5.0], [12.0, 300.0, 8.0], [-5.0, 8.0, 200.0]]
HUB = {"mass": 500.0, "r_BcB_B": [0.1, -0.05, 0.2], "I_hub_Bc": I_HUB_BC}
START = {"omega_BN_B": [0.05, -0.1, 0.2], "sigma_BN": [0.1, -0.2, 0.3]}
FRAME = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # rows pHat_01..03 in B: the rod hangs along -z
DAMPING_P0 = np.array([[40.0, 10.0, -5.0], [10.0, 30.0, 2.0], [-5.0, 2.0, 20.0]])  # [N s/m] in P0 components
MASS, LENGTH, HINGE = 20.0, 0.4, np.array([0.3, 0.2, -0.5])
DT, STEPS = 2e-3, 500  # 1 s, about 90 deg of swing: theta starts 0.7 rad and rises at 1 rad/s


def one_pendulum(**fields: Any) -> Spacecraft:
    pendulum = {"name": "slosh", "length": LENGTH, "mass": MASS, "d": HINGE.tolist(), "pHat_01": FRAME[0].tolist(),
                "pHat_02": FRAME[1].tolist(), "pHat_03": FRAME[2].tolist(), "theta": 0.7, "theta_dot": 1.0,
                "phi_dot": -0.8, **fields}
    return Spacecraft({"name": "one_pendulum", "hub": HUB, "initial_state": START, "pendulums": [pendulum]})


def total_energy(sc: Spacecraft) -> float:
    e = sc.energy_momentum()
    return e["orb_energy"] + e["rot_energy"]


def run(sc: Spacecraft) -> dict[str, Any]:
    """STEPS single steps of DT: energies, the damper's power -l'^T [D_B] l' (D_B = [B P0] D [P0 B],
    fixed in B), the worst relative change of H about the CoM in N, the number of frame resets
    and the smallest |cos(theta)| left after a step."""
    damping_B = FRAME.T @ DAMPING_P0 @ FRAME
    h0 = sc.energy_momentum()["rot_ang_mom_C_N"]
    energy, power, worst_h, resets, min_cos = [total_energy(sc)], [], 0.0, 0, 1.0
    frame = sc.pendulum_frames()
    for _ in range(STEPS + 1):
        _, l_prime = sc.slosh_positions()
        power.append(-(l_prime[0] @ damping_B @ l_prime[0]))
        if len(power) > STEPS:
            break
        sc.step(DT, 1)
        energy.append(total_energy(sc))
        worst_h = max(worst_h, np.abs(sc.energy_momentum()["rot_ang_mom_C_N"] - h0).max() / np.linalg.norm(h0))
        resets += int(np.abs(sc.pendulum_frames() - frame).max() > 0.0)
        frame = sc.pendulum_frames()
        min_cos = min(min_cos, abs(np.cos(sc.pendulum_states()[0, 1])))
    p = np.array(power)
    work = DT / 3.0 * (p[0] + p[-1] + 4.0 * p[1:-1:2].sum() + 2.0 * p[2:-1:2].sum())  # Simpson, STEPS even
    return {"energy": np.array(energy), "damper_work": work, "worst_h": worst_h, "resets": resets,
            "min_cos": min_cos}


def test_undamped_slosh_keeps_energy_and_momentum_through_frame_resets() -> None:
    """Measured: energy 7.3e-13, H 1.2e-13 relative (held to 2e-12, 1e-12). The frame is re-based
    only when |cos(theta)| falls below sqrt(2)/2: twice in the run, and no step ends below it."""
    out = run(one_pendulum())
    assert out["resets"] == 2
    assert np.sqrt(0.5) <= out["min_cos"] < 0.75
    assert np.abs(out["energy"] / out["energy"][0] - 1.0).max() <= 2e-12
    assert out["worst_h"] <= 1e-12


def test_damped_slosh_loses_the_dampers_work_and_keeps_momentum() -> None:
    """Energy falls by 1.97 J of 7.62 J in 1 s; the damper's work matches to 1.3e-13 relative
    (held to 1e-12); H is kept to 2.1e-13 (held to 2e-12)."""
    out = run(one_pendulum(damping=DAMPING_P0.tolist()))
    lost = out["energy"][-1] - out["energy"][0]
    assert -2.1 < out["damper_work"] < -1.85
    assert lost == pytest.approx(out["damper_work"], rel=1e-12, abs=0.0)
    assert out["worst_h"] <= 2e-12


def test_a_locked_slosh_mass_is_the_rigid_body_with_a_point_mass_added() -> None:
    """A locked pendulum holds its mass at d + l pHat_01: the same motion as a hub carrying that
    point mass in its mass properties (combined mass, CoM and inertia about it). Measured omega
    and sigma differences 0 over 1 s (held to 4e-15, a few roundings); its angles stay zero."""
    locked = one_pendulum(locked=True, theta=0.0, theta_dot=0.0, phi_dot=0.0)
    point = HINGE + LENGTH * FRAME[0]
    rigid = hub_carrying(HUB, I_HUB_BC, START, MASS, point)
    worst = largest_attitude_difference(locked, rigid)
    assert np.abs(locked.omega_BN_B - START["omega_BN_B"]).max() > 1e-3  # the body does tumble
    assert worst <= 4e-15, worst
    np.testing.assert_array_equal(locked.pendulum_states()[0, :4], 0.0)
