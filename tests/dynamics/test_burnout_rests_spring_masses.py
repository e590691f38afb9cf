"""The step that empties a tank leaves its spring masses massless and at rest at their rest
points, whichever tank it is (here the second of two, each with a spring mass), while the
other tank's spring mass keeps its mass and its motion."""

from __future__ import annotations

import numpy as np

from slosh_gym.dynamics.layout import G0
from slosh_gym.spacecraft import Spacecraft

ISP, MDOT = 250.0, 1.0  # [s], [kg/s]


def two_tanks_two_springs() -> Spacecraft:
    def spring(name: str, tank: str, rest: list[float]) -> dict:
        return {"name": name, "tank": tank, "mass": 1.0, "stiffness": 200.0, "damping": 2.0, "r_PB_B": rest,
                "direction": [1.0, 0.0, 0.0], "rho": 0.02, "rho_dot": 0.1, "stiffness_scaling": "mass"}

    hub = {"mass": 300.0, "I_hub_Bc": [[100.0, 0.0, 0.0], [0.0, 100.0, 0.0], [0.0, 0.0, 80.0]]}
    return Spacecraft({
        "name": "two_tanks", "hub": hub,
        "tanks": [{"name": "idle", "model": "constant_volume", "r_TB_B": [0.0, 0.4, 0.0], "radius": 0.3,
                   "capacity": 40.0, "propellant_mass": 10.0},
                  {"name": "feed", "model": "constant_volume", "r_TB_B": [0.0, -0.4, 0.0], "radius": 0.3,
                   "capacity": 40.0, "propellant_mass": 0.5}],
        "spring_masses": [spring("idle_slosh", "idle", [0.0, 0.4, 0.0]),
                          spring("feed_slosh", "feed", [0.0, -0.4, 0.0])],
        "thrusters": [{"name": "main", "tank": "feed", "r_ThB_B": [0.0, 0.0, -0.5], "direction": [0.0, 0.0, 1.0],
                       "max_thrust": MDOT * ISP * G0, "isp": ISP}],
    })


def test_the_second_tanks_burnout_rests_its_spring_mass_and_spares_the_other() -> None:
    sc = two_tanks_two_springs()
    sc.step(0.01, 100, throttle=[1.0])  # 1 s; 1.5 kg (propellant and spring mass) empty at 1 kg/s after 1.5 s
    assert sc.propellant_masses()[1] > 0.0
    sc.step(0.01, 100, throttle=[1.0])
    assert sc.propellant_masses()[1] == 0.0
    np.testing.assert_array_equal(sc.spring_mass_states()[1], 0.0)
    idle = sc.spring_mass_states()[0]
    assert idle[2] == 1.0 and abs(idle[0]) > 1e-3 and abs(idle[1]) > 1e-3
