"""Bad input raises ValueError naming the field and the constraint; good input round-trips."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slosh_gym.config import load_spacecraft_config, parse, preset_names, to_dict
from slosh_gym.spacecraft import DynamicsDivergedError, Spacecraft
from tests.helpers import broken, burn_case, memo_case


@pytest.mark.parametrize("path,value,message", [
    ("hub.mass", 0.0, "hub.mass: must be > 0"),
    ("hub.mass", -5.0, "hub.mass: must be > 0"),
    ("hub.mass", math.nan, "hub.mass: must be finite"),
    ("hub.mass", "heavy", "hub.mass: must be a number"),
    ("hub.I_hub_Bc", [[1, 0, 0], [0, -1, 0], [0, 0, 1]], "hub.I_hub_Bc: must be positive definite"),
    ("hub.I_hub_Bc", [[1, 2, 0], [0, 1, 0], [0, 0, 1]], "hub.I_hub_Bc: must be symmetric"),
    ("hub.I_hub_Bc", [1.0, 1.0, 5.0], "triangle inequality"),
    ("hub.r_BcB_B", [0.0, math.inf, 0.0], "hub.r_BcB_B[1]: must be finite"),
    ("hub.r_BcB_B", [0.0, 0.0], "hub.r_BcB_B: must be a list of 3 numbers"),
    ("pendulums[0].length", -0.2, "pendulums[0].length: must be > 0"),
    ("pendulums[1].mass", 0.0, "pendulums[1].mass: must be > 0"),
    ("pendulums[0].pHat_01", [1.0, 0.1, 0.0], "pendulums[0].pHat_0: pHat_01..03 must be orthonormal"),
    ("pendulums[1].pHat_03", [-1, 0, 0], "must be right-handed"),
    ("pendulums[0].damping", [[1, 2, 0], [0, 1, 0], [0, 0, 1]], "pendulums[0].damping: must be symmetric"),
    ("pendulums[0].damping", [[1, 0, 0], [0, -3, 0], [0, 0, 1]], "must be positive semi-definite"),
    ("pendulums[0].damping", -1.0, "must be positive semi-definite"),
    ("pendulums[2].tank", "nowhere", "pendulums[2].tank: must name a tank"),
    ("pendulums[0].phi_dot", math.nan, "pendulums[0].phi_dot: must be finite"),
    ("pendulums[0].theta", math.pi / 2, "pendulums[0].theta: must not be +-90 deg"),
    ("tanks[0].model", "balloon", "tanks[0].model: must be one of"),
    ("tanks[0].radius", 0.0, "tanks[0].radius: must be > 0"),
    ("tanks[0].propellant_mass", 100.0, "tanks[0].capacity: must hold propellant_mass 100.0 + its slosh masses"),
    ("tanks[0].propellant_mass", -1.0, "tanks[0].propellant_mass: must be >= 0"),
    ("tanks[0].axis", [0.0, 0.0, 0.0], "tanks[0].axis: must be a non-zero direction"),
    ("tanks[1].name", "burning", "tanks: names must be unique"),
    ("thrusters[0].direction", [0.0, 0.0, 0.0], "thrusters[0].direction: must be a non-zero direction"),
    ("thrusters[0].isp", 0.0, "thrusters[0].isp: must be > 0"),
    ("thrusters[0].max_thrust", math.nan, "thrusters[0].max_thrust: must be finite"),
    ("thrusters[0].tank", "nowhere", "thrusters[0].tank: must name a tank"),
    ("thrusters[0].nozzle_area", -0.1, "thrusters[0].nozzle_area: must be >= 0"),
    ("depletion", "sometimes", "depletion: must be one of"),
    ("hub.colour", "blue", "hub: unknown field(s) 'colour'"),
    ("hub.mass", KeyError, "hub: missing required field(s) ['mass']"),
])
def test_invalid_field_is_named_with_its_constraint(path: str, value, message: str) -> None:
    with pytest.raises(ValueError) as err:
        parse(broken(path, value))
    assert message in str(err.value)


def test_cylinder_needs_a_length() -> None:
    cfg = burn_case("uniform_burn", "fully_coupled")
    del cfg["tanks"][0]["length"]
    with pytest.raises(ValueError, match=r"tanks\[0\].length: required"):
        parse(cfg)


def test_unknown_preset_lists_the_presets() -> None:
    with pytest.raises(ValueError, match="unknown preset 'nope'.*memo_test_case"):
        load_spacecraft_config("nope")


@pytest.mark.parametrize("name", preset_names())
def test_presets_load_and_round_trip(name: str) -> None:
    cfg = load_spacecraft_config(name)
    assert parse(to_dict(cfg)) == cfg
    sc = Spacecraft(cfg)
    sc.step(0.01, 10)
    assert np.all(np.isfinite(sc.x))


def test_non_finite_or_out_of_range_inputs_are_rejected_and_leave_the_state_alone() -> None:
    sc = Spacecraft(burn_case("constant_volume", "fully_coupled"))
    x0 = sc.x.copy()
    with pytest.raises(ValueError, match="torque_B: must be 3 finite numbers"):
        sc.step(0.01, 1, torque_B=[0.0, math.nan, 0.0])
    with pytest.raises(ValueError, match="throttle: must be 1 finite numbers"):
        sc.step(0.01, 1, throttle=[math.inf])
    with pytest.raises(ValueError, match=r"throttle: must lie in \[0, 1\]"):
        sc.step(0.01, 1, throttle=[1.5])
    with pytest.raises(ValueError, match="dt: must be a finite number > 0"):
        sc.step(math.nan, 1)
    with pytest.raises(ValueError, match="n_steps"):
        sc.step(0.01, 2.5)
    np.testing.assert_array_equal(sc.x, x0)


def test_a_diverging_integration_raises_and_restores_the_state() -> None:
    cfg = memo_case()
    cfg["pendulums"][0]["damping"] = 1e7  # m/D = 2e-6 s: hopelessly stiff at dt = 1e-2
    sc = Spacecraft(cfg)
    x0 = sc.x.copy()
    with pytest.raises(DynamicsDivergedError, match="non-finite"):
        sc.step(1e-2, 1000)
    np.testing.assert_array_equal(sc.x, x0)


def test_long_run_with_random_inputs_stays_finite_and_bounded() -> None:
    """Two simulated hours of the realistic vehicle under random torques and RCS pulses."""
    sc = Spacecraft("geo_sat_2000kg")
    rng = np.random.default_rng(7)
    c = sc.mass_properties()["r_CB_B"]
    arms = [np.linalg.norm(np.cross(np.array(t.r_ThB_B) - c, t.direction)) * t.max_thrust
            for t in sc.config.thrusters]
    impulse = 0.0  # upper bound of the angular impulse applied about the CoM
    for _ in range(720):  # 720 x 10 s
        throttle = (rng.random(sc.counts["thrusters"]) < 0.05) * rng.random(sc.counts["thrusters"])
        throttle[0] = 0.0  # main engine off
        torque = rng.normal(size=3) * 0.5
        sc.step(0.05, 200, torque_B=torque, throttle=throttle)
        impulse += 10.0 * (np.linalg.norm(torque) + float(np.dot(throttle, arms)))
    assert np.all(np.isfinite(sc.x))
    # |H_C| can only have grown by the applied angular impulse (1.1x: the CoM moves a little)
    assert np.linalg.norm(sc.energy_momentum()["rot_ang_mom_C_N"]) <= 1.1 * impulse
    assert np.all(sc.propellant_masses() >= 0.0)
