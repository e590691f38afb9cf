"""The reaction-wheel action mode: wheel torques from the action, wheel speeds observed, the MRP
baseline through wheel-torque allocation."""

from __future__ import annotations

import numpy as np
import pytest

from agents.baselines.registry import make_baseline
from slosh_gym.config import load_spacecraft_config
from slosh_gym.envs import PointingEnv
from tests.helpers import NO_RANDOMIZATION, relative_drift

PRESET = "geo_sat_2000kg_wheels"


def wheel_env(**overrides) -> PointingEnv:
    return PointingEnv(spacecraft=PRESET, action_mode="wheels", randomization=NO_RANDOMIZATION, **overrides)


def test_action_commands_each_wheel_scaled_by_its_max_torque() -> None:
    env = wheel_env()
    env.reset(seed=0)
    wheels = load_spacecraft_config(PRESET).reaction_wheels
    assert env.action_space.shape == (len(wheels),)
    env.step(np.array([0.5, -1.0, 0.0, 0.25]))
    np.testing.assert_array_equal(env.spacecraft.u[-len(wheels):], [0.1, -0.2, 0.0, 0.05])


def test_wheel_speeds_are_observed_by_name() -> None:
    env = wheel_env()
    obs, _ = env.reset(seed=1)
    for _ in range(5):
        obs, *_ = env.step(np.array([1.0, 0.0, -1.0, 0.0]))
    observed = env.model.observation.read(obs, "wheel_speeds")
    np.testing.assert_allclose(observed, env.spacecraft.wheel_speeds(), rtol=1e-6)
    assert observed[0] > 150.0 and observed[2] < 150.0


def test_wheel_mode_needs_reaction_wheels() -> None:
    with pytest.raises(ValueError, match="task.action_mode: 'wheels' needs 1 to 8 reaction wheels"):
        PointingEnv(action_mode="wheels")


def test_mrp_baseline_slews_through_wheel_allocation_with_momentum_kept() -> None:
    """Only the wheels torque the hub: the total angular momentum stays, the hub's goes into the wheels."""
    env = wheel_env()
    policy = make_baseline("mrp_pd")
    obs, info = env.reset(seed=3)
    error0 = info["attitude_error_deg"]
    h0 = env.spacecraft.energy_momentum()
    speeds0 = env.spacecraft.wheel_speeds()
    for _ in range(200):
        obs, _, terminated, _, info = env.step(policy.act(obs, env))
        assert not terminated
    assert info["attitude_error_deg"] < 0.8 * error0
    assert relative_drift(h0, env.spacecraft.energy_momentum())["rot_ang_mom_C_N"] < 1e-9
    assert np.max(np.abs(env.spacecraft.wheel_speeds() - speeds0)) > 10.0
