"""A rigid hub whose centre of mass is off the body origin B: the coupled translation-rotation
solve (``hub.solve``, memo 000 Eqs. 75-76) must give the motion of the same body described
about its centre of mass. Euler's equations do not depend on where B sits, and without force
the centre of mass moves in a straight line at constant speed."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slosh_gym.spacecraft import Spacecraft

I_HUB_BC = [[400.0, 12.0, -5.0], [12.0, 300.0, 8.0], [-5.0, 8.0, 200.0]]  # about the CoM [kg m^2]
R_BCB = np.array([0.4, -0.3, 0.6])  # the CoM from B [m]
OMEGA0 = [0.3, 0.5, -0.7]  # a tumble about no principal axis [rad/s]


def tumbling_hub(r_BcB_B) -> Spacecraft:
    return Spacecraft({"name": "tumbling_hub", "hub": {"mass": 500.0, "r_BcB_B": list(r_BcB_B), "I_hub_Bc": I_HUB_BC},
                       "initial_state": {"omega_BN_B": OMEGA0, "sigma_BN": [0.1, -0.2, 0.3],
                                         "r_BN_N": [1.0, 2.0, 3.0], "v_BN_N": [0.4, -0.1, 0.2]}})


def com_position_velocity_N(sc: Spacecraft) -> tuple[np.ndarray, np.ndarray]:
    """r_CN_N = r_BN_N + [NB] c and v_CN_N = v_BN_N + [NB] (w x c), [NB] from scipy's MRP."""
    nb = Rotation.from_mrp(sc.sigma_BN).as_matrix()
    return sc.r_BN_N + nb @ R_BCB, sc.v_BN_N + nb @ np.cross(sc.omega_BN_B, R_BCB)


def test_an_offset_com_turns_the_body_as_the_centred_one_and_the_com_coasts_in_a_line() -> None:
    """10 s at dt = 0.01 s, compared each 0.5 s. Measured: omega and sigma agree to 5.6e-16 and
    3.3e-16 (held to 4e-15), the CoM leaves its straight line by 6.8e-11 m (held to 2e-10) and
    its velocity changes by 1.6e-11 m/s (held to 5e-11)."""
    centred, offset = tumbling_hub([0.0, 0.0, 0.0]), tumbling_hub(R_BCB)
    r0, v0 = com_position_velocity_N(offset)
    worst = {"omega": 0.0, "sigma": 0.0, "com": 0.0, "com_velocity": 0.0}
    for k in range(1, 21):
        centred.step(0.01, 50)
        offset.step(0.01, 50)
        r, v = com_position_velocity_N(offset)
        for key, error in (("omega", offset.omega_BN_B - centred.omega_BN_B),
                           ("sigma", offset.sigma_BN - centred.sigma_BN),
                           ("com", r - (r0 + 0.5 * k * v0)), ("com_velocity", v - v0)):
            worst[key] = max(worst[key], np.abs(error).max())
    assert np.abs(offset.omega_BN_B - OMEGA0).max() > 0.3  # the tumble does turn omega in B
    assert worst["omega"] <= 4e-15 and worst["sigma"] <= 4e-15, worst
    assert worst["com"] <= 2e-10 and worst["com_velocity"] <= 5e-11, worst


def test_the_offset_bodys_energy_and_momenta_are_those_of_its_com_motion_and_its_spin() -> None:
    """T_rot = w.[I_c] w / 2, T_orb = m |v_C|^2 / 2, H_C = [NB] [I_c] w, p = m v_C (definitions,
    with scipy's [NB]). Measured: the energies exact, H_C and p within 9e-16 and 4.3e-15 of a
    component; held to 1e-14 of the value or of the vector's norm."""
    sc = tumbling_hub(R_BCB)
    sc.step(0.01, 30)
    _, v_C = com_position_velocity_N(sc)
    omega, nb = sc.omega_BN_B, Rotation.from_mrp(sc.sigma_BN).as_matrix()
    e = sc.energy_momentum()
    assert e["rot_energy"] == pytest.approx(0.5 * omega @ np.array(I_HUB_BC) @ omega, rel=1e-14)
    assert e["orb_energy"] == pytest.approx(0.5 * 500.0 * v_C @ v_C, rel=1e-14)
    for got, expected in ((e["rot_ang_mom_C_N"], nb @ np.array(I_HUB_BC) @ omega), (e["lin_mom_N"], 500.0 * v_C)):
        np.testing.assert_allclose(got, expected, rtol=0.0, atol=1e-14 * np.linalg.norm(expected))
