"""The classical ANC baseline (agents.baselines.nutation) on SloshGym/SpinNutation-v0: pure b2 couples,
capture of the nutation, nothing spent on the rigid reference once captured, a held nutation on
the sloshing vehicle that grows without it."""

from __future__ import annotations

import numpy as np
import pytest

from agents.baselines.registry import make_baseline
from slosh_gym.allocation import rcs_force_matrix, rcs_torque_matrix
from slosh_gym.envs import PointingEnv, SpinNutationEnv

GAINS = {"anc_window_deg": 30.0, "anc_on_deg": 0.3, "anc_off_deg": 0.1}
SPIN = {"spin_rate_rpm": [60.0, 60.0], "nutation_deg": [2.0, 2.0], "phase_deg": [0.0, 360.0]}
NOMINAL = {"fill_fraction": None, "slosh_damping_scale": None, "thrust_scale": None}


def coast(env: SpinNutationEnv, policy, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """(nutation [deg], propellant used [kg]) at every control step of one episode (seed 0)."""
    obs, info = env.reset(seed=0)
    nutation, used = [info["attitude_error_deg"]], [info["propellant_used_kg"]]
    for _ in range(round(seconds / env.task.control_period)):
        action = np.zeros(4, dtype=np.float32) if policy is None else policy.act(obs, env)
        obs, _, terminated, _, info = env.step(action)
        assert not terminated
        nutation.append(info["attitude_error_deg"])
        used.append(info["propellant_used_kg"])
    return np.array(nutation), np.array(used)


def test_the_couples_are_pure_and_oppose_each_other() -> None:
    env = SpinNutationEnv()
    policy = make_baseline("anc", GAINS)
    policy.reset(env)
    com = env.spacecraft.mass_properties()["r_CB_B"]
    for sense in (1.0, -1.0):
        throttle = policy._couple[sense]
        assert env.model.thruster_actions(throttle).tolist() == throttle.tolist()  # positive: action = throttle
        torque = rcs_torque_matrix(policy.agent_thrusters, com) @ throttle
        np.testing.assert_allclose(torque, [0.0, sense * 22.0, 0.0], rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(rcs_force_matrix(policy.agent_thrusters) @ throttle, 0.0, atol=1e-12)


def test_it_captures_the_rigid_vehicles_nutation_and_then_spends_nothing() -> None:
    env = SpinNutationEnv(slosh=False, randomization=NOMINAL, spin=SPIN)
    nutation, used = coast(env, make_baseline("anc", GAINS), 120.0)
    captured = int(np.argmax(nutation < GAINS["anc_off_deg"]))
    assert 0 < captured * env.task.control_period < 40.0  # 2 deg: ~80 N m s of transverse momentum at ~7 N m
    assert used[captured] > 0.0
    assert np.ptp(used[captured + 1:]) == 0.0
    assert np.ptp(nutation[captured:]) < 1e-3


def test_it_holds_the_sloshing_vehicles_nutation_that_grows_without_it() -> None:
    # damping x5 (zeta 0.1 at 60 rpm): tau ~54 s, so the deadband's limit cycle refires within the episode
    env = SpinNutationEnv(randomization={**NOMINAL, "slosh_damping_scale": [5.0, 5.0]}, spin=SPIN)
    free, _ = coast(env, None, 120.0)
    held, used = coast(env, make_baseline("anc", GAINS), 180.0)
    assert free[-1] > 5.0 * free[0]  # e^(120/54) = 9
    after = held[round(60.0 / env.task.control_period):]
    assert after.max() < 0.5 and after.min() > 0.05
    assert used[-1] > used[round(60.0 / env.task.control_period)]  # the limit cycle keeps firing


def test_it_refuses_a_task_without_the_spin_observation() -> None:
    with pytest.raises(ValueError, match="baseline anc: needs a spinning task"):
        make_baseline("anc", GAINS).check_env(PointingEnv(), "SloshGym/Pointing-v0")
