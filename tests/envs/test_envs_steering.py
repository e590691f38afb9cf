"""SloshGym/ThrustSteering-v0, positive thruster actions, the precision term and the
per-manoeuvre metrics."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import slosh_gym  # noqa: F401  (registers the environments)
from agents.evaluation.manoeuvres import manoeuvre_metrics
from slosh_gym.dynamics import layout as L
from slosh_gym.envs import ThrustSteeringEnv
from slosh_gym.envs.sb3 import make_sb3_vec_env
from tests.helpers import NO_RANDOMIZATION

STILL = {"max_error_deg": 0.0, "max_rate_deg_s": 0.0, "slosh_angle_deg": 0.0, "slosh_rate_deg_s": 0.0}


def test_passes_the_gymnasium_env_checker() -> None:
    check_env(ThrustSteeringEnv(), skip_render_check=True)


def test_thruster_action_zero_commands_zero_thrust() -> None:
    env = ThrustSteeringEnv()
    env.reset(seed=0)
    throttles = slice(L.U_THROTTLE, L.U_THROTTLE + len(env.model.spacecraft_config.thrusters))
    env.step(np.zeros(12, dtype=np.float32))
    u = env.spacecraft.u[throttles]
    assert u[env.model.engine] == 1.0
    np.testing.assert_array_equal(u[env.model.agent_thr], 0.0)
    env.step(np.linspace(-1.0, 1.0, 12, dtype=np.float32))
    np.testing.assert_allclose(env.spacecraft.u[throttles][env.model.agent_thr],
                               np.maximum(np.linspace(-1.0, 1.0, 12, dtype=np.float32), 0.0))


def test_affine_thruster_action_keeps_v0s_mapping() -> None:
    env = ThrustSteeringEnv(thruster_action="affine")
    env.reset(seed=0)
    env.step(np.zeros(12, dtype=np.float32))
    np.testing.assert_array_equal(env.spacecraft.u[L.U_THROTTLE + env.model.agent_thr], 0.5)
    np.testing.assert_array_equal(env.model.thruster_actions(np.array([0.0, 1.0])), [-1.0, 1.0])


def test_commanded_direction_steps_by_the_manoeuvre_angles_at_their_times() -> None:
    env = ThrustSteeringEnv(initial=STILL, randomization=NO_RANDOMIZATION, slosh=False)
    obs, info = env.reset(seed=3)
    layout = env.model.observation
    d0 = layout.read(obs, "commanded_direction")
    np.testing.assert_allclose(d0, env.model.axis, atol=1e-7)  # starts on the thrust axis
    seen = {}
    for k in range(1, 201):
        obs, _, _, _, info = env.step(np.zeros(12, dtype=np.float32))
        seen[k] = (layout.read(obs, "commanded_direction"), info["manoeuvre"])
    assert seen[49][1] == 0.0 and seen[50][1] == 1.0 and seen[149][1] == 1.0 and seen[150][1] == 2.0
    angle = [math.degrees(math.acos(np.clip(seen[k][0] @ d0, -1.0, 1.0))) for k in (49, 50, 150)]
    # the body turns slightly under the engine alone; the command itself turns by 15 deg, then 30 deg
    assert angle[1] == pytest.approx(15.0, abs=0.2) and angle[2] == pytest.approx(30.0, abs=0.5)


def test_precision_term_rewards_error_reduction_below_the_tolerance() -> None:
    env = ThrustSteeringEnv()
    tc = env.model.constants[0]
    floor, w = tc["precision_floor"], tc["w_precision"]

    def precision(angle_deg: float) -> float:
        return w * math.log(math.pi / max(math.radians(angle_deg), floor)) / math.log(math.pi / floor)

    env.reset(seed=1)
    _, _, _, _, info = env.step(np.zeros(12, dtype=np.float32))
    assert info["reward_precision"] == pytest.approx(precision(info["attitude_error_deg"]), rel=1e-12)
    assert precision(0.1) - precision(1.0) == pytest.approx(precision(0.01) - precision(0.1))  # per decade
    assert precision(0.001) == precision(0.01) == pytest.approx(w) and precision(180.0) == pytest.approx(0.0)


def test_propellant_penalty_charges_every_rcs_kilogram() -> None:
    env = ThrustSteeringEnv(randomization=NO_RANDOMIZATION)
    env.reset(seed=2)
    _, _, _, _, idle = env.step(np.zeros(12, dtype=np.float32))
    _, _, _, _, firing = env.step(np.ones(12, dtype=np.float32))
    rcs = env.model.spacecraft_config.thrusters[1]
    kg = 12 * rcs.max_thrust / (rcs.isp * 9.80665) * env.task.control_period
    assert idle["reward_propellant"] == 0.0
    assert firing["reward_propellant"] == pytest.approx(-env.task.reward.propellant_weight * kg, rel=1e-12)


def test_vector_env_and_sb3_adapter_step_the_same_episodes_as_single_envs() -> None:
    venv = make_sb3_vec_env("SloshGym/ThrustSteering-v0", num_envs=2)
    venv.seed(7)
    obs = venv.reset()
    singles = [ThrustSteeringEnv() for _ in range(2)]
    for i, env in enumerate(singles):
        np.testing.assert_array_equal(env.reset(seed=7 + i)[0], obs[i])
    actions = np.random.default_rng(0).uniform(-1, 1, (5, 2, 12)).astype(np.float32)
    for a in actions:
        obs, rewards, _, _ = venv.step(a)
        for i, env in enumerate(singles):
            o, r, *_ = env.step(a[i])
            np.testing.assert_array_equal(o, obs[i])
            assert np.float32(r) == rewards[i]


def test_manoeuvre_metrics_score_each_step_separately() -> None:
    dt = 1.0
    manoeuvre = np.array([0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2])
    error = np.array([0.0, 15.0, 5.0, 0.5, 0.2, 0.1, 15.0, 3.0, 2.0, 0.5, 2.0])
    settling, residual = manoeuvre_metrics(error, manoeuvre, dt, tol_deg=1.0, window_s=2.0)
    assert settling[0] == 2.0 and math.isnan(settling[1])  # the second segment ends outside the tolerance
    assert residual == pytest.approx([math.sqrt((0.2**2 + 0.1**2) / 2), math.sqrt((0.5**2 + 2.0**2) / 2)])


@pytest.mark.parametrize(("steering", "message"), [
    ({"manoeuvres": []}, "task.steering.manoeuvres: must be a list of 1 to 8"),
    ({"manoeuvres": [{"time": 10.05, "angle_deg": 5.0}]}, "task.steering.manoeuvres[0].time: must be a whole"),
    ({"manoeuvres": [{"time": 20.0, "angle_deg": 5.0}, {"time": 10.0, "angle_deg": 5.0}]},
     "task.steering.manoeuvres[1].time: must be later"),
    ({"manoeuvres": [{"time": 60.0, "angle_deg": 5.0}]}, "task.steering.manoeuvres[0].time: must be before the end"),
    ({"manoeuvres": [{"time": 10.0, "angle_deg": 120.0}]}, "task.steering.manoeuvres[0].angle_deg: must lie in"),
    (None, "task.steering: SloshGym/ThrustSteering-v0 needs a steering section"),
])
def test_invalid_steering_sections_raise_naming_the_field(steering: dict | None, message: str) -> None:
    with pytest.raises(ValueError) as err:
        gym.make("SloshGym/ThrustSteering-v0", steering=steering)
    assert message in str(err.value)


def test_invalid_thruster_action_raises_naming_the_field() -> None:
    with pytest.raises(ValueError, match=r"task.thruster_action: must be one of \['positive', 'affine'\]"):
        gym.make("SloshGym/ThrustSteering-v0", thruster_action="signed")
