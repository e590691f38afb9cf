"""Linear spring-mass-damper slosh: conservation, the mode, damping, depletion with its tank."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from slosh_gym.config import load_spacecraft_config
from slosh_gym.spacecraft import Spacecraft
from slosh_gym.validation import scenarios as S
from tests.helpers import QUANTITIES, memo_case, relative_drift, run_drift


def spring(name: str, **changes: Any) -> dict[str, Any]:
    out = {"name": name, "tank": None, "mass": 15.0, "r_PB_B": [0.2, -0.3, 0.1], "direction": [0.3, 1.0, 0.2],
           "stiffness": 300.0, "rho": 0.05, "rho_dot": 0.1}
    out.update(changes)
    return out


def test_undamped_spring_masses_conserve_energy_and_momentum() -> None:
    cfg = memo_case(spring_masses=[spring("a"), spring("b", r_PB_B=[-0.4, 0.1, 0.3], direction=[0.0, 0.0, 1.0])])
    worst, sc = run_drift(cfg, 1e-3, 10.0, record=10)
    for key in QUANTITIES:
        assert worst[key] <= 1e-11, f"{key} drifted {worst[key]:.2e}"
    # the springs moved (not a trivial rest): rho 0.05 -> -0.0171 m and 0.05 -> 0.1248 m (measured)
    np.testing.assert_allclose(sc.spring_mass_states()[:, 0], [-0.017108, 0.124759], atol=1e-5)


def test_free_mode_has_the_two_body_frequency() -> None:
    """Spring along b1 through the hub CoM at B: a two-body oscillator, omega^2 = k (m + M) / (m M)."""
    m, hub_mass, k = 10.0, 90.0, 250.0
    cfg = {"hub": {"mass": hub_mass, "I_hub_Bc": 50.0},
           "spring_masses": [spring("s", mass=m, r_PB_B=[0.0, 0.0, 0.0], direction=[1.0, 0.0, 0.0], stiffness=k,
                                    rho=0.1, rho_dot=0.0)]}
    omega_n = math.sqrt(k * (m + hub_mass) / (m * hub_mass))
    sc = Spacecraft(cfg)
    n = 2000
    sc.step(2.0 * math.pi / omega_n / n, n)  # one period
    assert sc.spring_mass_states()[0, 0] == pytest.approx(0.1, rel=1e-9)
    np.testing.assert_allclose(sc.omega_BN_B, 0.0, atol=1e-15)


def test_damping_takes_the_dampers_work_and_keeps_angular_momentum() -> None:
    """Energy lost over 5 s equals the damper's work, the integral of c rhoDot^2 (trapezoid rule
    on the 1 ms steps: 7e-7 relative measured, 1e-5 allowed), and angular momentum is kept."""
    sc = Spacecraft(memo_case(spring_masses=[spring("a", damping=20.0)]))
    e0 = sc.energy_momentum()
    work, rate = 0.0, sc.spring_mass_states()[0, 1]
    for _ in range(5000):
        sc.step(1e-3, 1)
        work += 20.0 * 0.5 * (rate ** 2 + sc.spring_mass_states()[0, 1] ** 2) * 1e-3
        rate = sc.spring_mass_states()[0, 1]
    e1 = sc.energy_momentum()
    assert relative_drift(e0, e1)["rot_ang_mom_C_N"] <= 1e-11
    lost = (e0["rot_energy"] + e0["orb_energy"]) - (e1["rot_energy"] + e1["orb_energy"])
    assert lost == pytest.approx(work, rel=1e-5)
    assert work == pytest.approx(0.6448, rel=1e-4)  # measured 0.64480 J: the damper does act


def test_spring_masses_deplete_with_their_tank_in_proportion() -> None:
    sc = Spacecraft(S.spring_tank_case())
    total0 = sc.propellant_masses()[0]
    share0 = sc.spring_mass_states()[:, 2] / total0
    sc.step(0.01, 500, throttle=[1.0])
    used = total0 - sc.propellant_masses()[0]
    assert used == pytest.approx(5.0 * 1500.0 / (100.0 * 9.80665), rel=1e-12)
    np.testing.assert_allclose(sc.spring_mass_states()[:, 2] / sc.propellant_masses()[0], share0, rtol=1e-12)


def test_burnout_empties_tank_and_spring_masses_and_rests_them() -> None:
    cfg = S.spring_tank_case()
    cfg["tanks"][0]["propellant_mass"] = 1.0
    for s in cfg["spring_masses"]:
        s["mass"] = 0.5
    sc = Spacecraft(cfg)
    sc.step(0.01, 200, throttle=[1.0])
    assert sc.propellant_masses()[0] == 0.0
    np.testing.assert_array_equal(sc.spring_mass_states(), 0.0)
    assert np.all(np.isfinite(sc.x))


def test_pendulum_and_spring_models_of_one_tank_burn_side_by_side() -> None:
    """Both slosh models may share one tank: its propellant counts both, and a burn drains the
    pendulum and the spring masses in proportion to their shares."""
    cfg = S.spring_tank_case()
    cfg["pendulums"] = [{"name": "pend", "tank": "main", "length": 0.2, "mass": 5.0, "d": S.TANK_CENTRE}]
    sc = Spacecraft(cfg)
    total0 = sc.propellant_masses()[0]
    assert total0 == pytest.approx(25.0 + 12.0 + 8.0 + 5.0)
    sc.step(0.01, 300, throttle=[1.0])
    left = sc.propellant_masses()[0] / total0
    assert left == pytest.approx(1.0 - 3.0 * 1500.0 / (100.0 * 9.80665) / total0, rel=1e-12)
    np.testing.assert_allclose(sc.spring_mass_states()[:, 2], [12.0 * left, 8.0 * left], rtol=1e-12)
    assert sc.pendulum_states()[0, 4] == pytest.approx(5.0 * left, rel=1e-12)
    assert np.all(np.isfinite(sc.x))


@pytest.mark.parametrize("field,value,message", [
    ("direction", [0.0, 0.0, 0.0], r"spring_masses\[0\].direction: must be a non-zero direction"),
    ("stiffness", 0.0, r"spring_masses\[0\].stiffness: must be > 0"),
    ("damping", -1.0, r"spring_masses\[0\].damping: must be >= 0"),
    ("tank", "nope", r"spring_masses\[0\].tank: must name a tank"),
])
def test_bad_spring_fields_name_the_field(field: str, value: Any, message: str) -> None:
    cfg = memo_case(spring_masses=[spring("a", **{field: value})])
    with pytest.raises(ValueError, match=message):
        load_spacecraft_config(cfg)


def drained_spring_case(scaling: str) -> dict[str, Any]:
    """The spring-fed tank of the validation scenario with little propellant left: 0.2 kg of
    slosh mass on a 400 N/m spring (|lambda| = 44.7 rad/s, RK4 stable below dt = 0.062 s)."""
    cfg = S.spring_tank_case()
    cfg["tanks"][0]["propellant_mass"] = 0.5
    cfg["spring_masses"] = [{**cfg["spring_masses"][0], "mass": 0.2, "damping": 0.0, "stiffness_scaling": scaling}]
    return cfg


def test_a_step_beyond_the_spring_modes_stability_is_refused_before_it_runs() -> None:
    sc = Spacecraft(drained_spring_case("fixed"))
    x0 = sc.x.copy()
    limit = 2.78 / math.sqrt(400.0 / 0.2)
    with pytest.raises(ValueError, match=r"spring_masses\[0\] 'spring_a': its mode \(\|lambda\| = 44\.72 rad/s at "
                                         rf"0\.2 kg of slosh mass\) needs an RK4 step below {limit:.4g} s "
                                         r"\(dt=0\.1\).*stiffness_scaling: mass"):
        sc.step(0.1, 10)
    np.testing.assert_array_equal(sc.x, x0)
    sc.step(0.05, 10)  # inside the limit: runs
    assert np.all(np.isfinite(sc.x)) and abs(sc.spring_mass_states()[0, 0]) < 0.1


def test_a_tank_drained_into_the_unstable_range_stops_the_call_and_restores_its_start() -> None:
    sc = Spacecraft(drained_spring_case("fixed"))
    x0 = sc.x.copy()
    # the engine drains the tank in ~0.9 s: the slosh mass falls below the 0.05 s step's 0.039 kg bound
    with pytest.raises(Exception, match=r"spring_masses\[0\] 'spring_a'.*drained within 15 steps.*restored") as info:
        sc.step(0.05, 15, throttle=[0.5])
    assert isinstance(info.value, FloatingPointError)
    np.testing.assert_array_equal(sc.x, x0)


def test_mass_scaled_stiffness_keeps_the_mode_as_the_tank_drains_and_conserves_energy() -> None:
    sc = Spacecraft(drained_spring_case("mass"))
    limit0 = spring_limit(sc)
    sc.step(0.05, 15, throttle=[0.5])  # the same drain that the fixed spring cannot take
    assert 0.0 < sc.spring_mass_states()[0, 2] < 0.05
    assert spring_limit(sc) == pytest.approx(limit0, rel=1e-12) == 2.78 / math.sqrt(400.0 / 0.2)
    cfg = memo_case(spring_masses=[spring("a", stiffness_scaling="mass"), spring("b", r_PB_B=[-0.4, 0.1, 0.3])])
    worst, _ = run_drift(cfg, 1e-3, 10.0, record=10)
    for key in QUANTITIES:  # no flow: the same mode as a fixed spring, energy and momentum conserved
        assert worst[key] <= 1e-11, f"{key} drifted {worst[key]:.2e}"
    with pytest.raises(ValueError, match=r"spring_masses\[0\]\.stiffness_scaling: must be fixed or mass \(got 'k'\)"):
        load_spacecraft_config(memo_case(spring_masses=[spring("a", stiffness_scaling="k")]))


def spring_limit(sc: Spacecraft) -> float:
    from slosh_gym.dynamics import layout as L
    from slosh_gym.dynamics.registry import SPRING_MASS
    from slosh_gym.dynamics.spring_mass import step_limits

    return float(step_limits(sc.p, L.table(sc.ip, SPRING_MASS), sc.x)[0][0])
