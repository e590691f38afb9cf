"""SloshGym/PitchProgram-v0: constant-rate ramps of the commanded direction, the observed
commanded rate, the programme metrics and the rate-feed-forward baseline; ThrustSteering-v0
unchanged by the ramps."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from scipy.spatial.transform import Rotation

import slosh_gym  # noqa: F401  (registers the environments)
from agents.baselines.mrp import load_gains
from agents.baselines.registry import make_baseline
from agents.evaluation.manoeuvres import programme_metrics
from agents.evaluation.rollout import run_episodes
from slosh_gym.dynamics import layout as L
from slosh_gym.envs import PitchProgramEnv
from tests.helpers import NO_RANDOMIZATION, STILL, dcm

PITCH = "SloshGym/PitchProgram-v0"
CALM = {"initial": STILL, "randomization": NO_RANDOMIZATION}


def commanded_in_n(env: gym.Env, obs: np.ndarray, name: str) -> np.ndarray:
    """An observed vector entry of the commanded direction or rate, in N."""
    base = env.unwrapped
    return dcm(base.spacecraft.x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3]).T @ base.model.observation.read(obs, name)


def test_passes_the_gymnasium_env_checker() -> None:
    check_env(PitchProgramEnv(), skip_render_check=True)


def test_thrust_steering_episode_is_unchanged_by_the_ramps() -> None:
    # recorded from the code before ramps existed (main at afbdabf); compared at 1e-9 relative, which
    # another machine's rounding (e.g. fused multiply-adds) stays inside over these 160 steps
    env = gym.make("SloshGym/ThrustSteering-v0")
    obs, _ = env.reset(seed=11)
    rng = np.random.default_rng(5)
    total = 0.0
    for _ in range(160):  # through both 15 deg steps (steps 50 and 150)
        obs, reward, _, _, info = env.step(rng.uniform(-0.2, 1.0, 12).astype(np.float32))
        total += reward
    assert total == pytest.approx(-734.1519148516841, rel=1e-9)
    assert info["attitude_error_deg"] == pytest.approx(91.84032934938631, rel=1e-9)
    np.testing.assert_allclose(obs[:3], [-0.9951679706573486, -0.09278681129217148, -0.03211428225040436],
                               rtol=1e-6)  # float32 observations
    assert env.unwrapped.model.observation.names == ("commanded_direction", "rate", "fuel", "burn_remaining",
                                                    "previous_action")


def test_a_ramp_of_one_control_period_is_a_step_one_period_later() -> None:
    def directions(manoeuvre: dict) -> list[np.ndarray]:
        env = PitchProgramEnv(steering={"manoeuvres": [manoeuvre]}, **CALM)
        obs, _ = env.reset(seed=4)
        out = [env.model.observation.read(obs, "commanded_direction")]
        for _ in range(20):
            obs, *_ = env.step(np.zeros(12, dtype=np.float32))
            out.append(env.model.observation.read(obs, "commanded_direction"))
        return out

    ramp, step = directions({"time": 2.0, "angle_deg": 10.0, "duration": 0.2}), directions(
        {"time": 2.2, "angle_deg": 10.0})
    np.testing.assert_array_equal(np.array(ramp), np.array(step))
    assert not np.allclose(ramp[11], ramp[10])  # the turn happens at 2.2 s


def test_ramp_turns_the_command_at_its_rate_and_observes_that_rate() -> None:
    env = PitchProgramEnv(slosh=False, **CALM)
    obs, _ = env.reset(seed=3)
    dt = env.task.control_period
    d = [commanded_in_n(env, obs, "commanded_direction")]
    w = [commanded_in_n(env, obs, "commanded_rate")]
    for _ in range(280):
        obs, *_ = env.step(np.zeros(12, dtype=np.float32))
        d.append(commanded_in_n(env, obs, "commanded_direction"))
        w.append(commanded_in_n(env, obs, "commanded_rate"))
    d, w = np.array(d), np.array(w)
    angle = np.degrees(np.arccos(np.clip(d @ d[0], -1.0, 1.0)))
    # programme: 15 deg over 5..25 s, 5 deg over 25..35 s, -10 deg over 40..50 s
    assert angle[25] == pytest.approx(0.0, abs=1e-4) and angle[75] == pytest.approx(7.5, abs=1e-4)
    assert angle[175] == pytest.approx(20.0, abs=1e-4) and angle[275] == pytest.approx(10.0, abs=1e-4)
    speed = np.degrees(np.linalg.norm(w, axis=1))
    np.testing.assert_allclose(speed[[24, 25, 124, 125, 174, 175, 199, 200, 249, 250]],
                               [0.0, 0.75, 0.75, 0.5, 0.5, 0.0, 0.0, 1.0, 1.0, 0.0], atol=1e-5)
    # the commanded rate over the coming period turns d(k) into d(k + 1)
    turned = Rotation.from_rotvec(w[:-1] * dt).apply(d[:-1])
    np.testing.assert_allclose(d[1:], turned, atol=5e-7)
    assert np.abs(d[1:] - d[:-1]).max() > 1e-3


@pytest.mark.parametrize(("manoeuvres", "message"), [
    ([{"time": 5.0, "angle_deg": 5.0, "duration": -1.0}], "task.steering.manoeuvres[0].duration: must be >= 0"),
    ([{"time": 5.0, "angle_deg": 5.0, "duration": 1.05}], "task.steering.manoeuvres[0].duration: must be a whole"),
    ([{"time": 5.0, "angle_deg": 5.0}, {"time": 50.0, "angle_deg": 5.0, "duration": 10.0}],
     "task.steering.manoeuvres[1].duration: must end the ramp before the end of the burn"),
    ([{"time": 5.0, "angle_deg": 5.0, "duration": "long"}], "task.steering.manoeuvres[0].duration: must be a"),
    ([{"time": 5.0, "angle_deg": 5.0, "duration": 10.0}, {"time": 10.0, "angle_deg": 5.0}],
     "task.steering.manoeuvres[1].time: must not start before the ramp before ends (15.0)"),
])
def test_invalid_ramps_raise_naming_the_field(manoeuvres: list[dict], message: str) -> None:
    with pytest.raises(ValueError) as err:
        gym.make(PITCH, steering={"manoeuvres": manoeuvres})
    assert message in str(err.value)


def test_programme_metrics_cover_the_programme_from_its_first_ramp() -> None:
    manoeuvre = np.array([0, 0, 1, 1, 2, 2])
    error = np.array([5.0, 5.0, 0.3, 0.4, 0.0, 0.0])
    metrics = programme_metrics(error, manoeuvre)
    assert metrics["programme_rms_error_deg"] == pytest.approx(math.sqrt((0.3**2 + 0.4**2) / 4))
    assert metrics["programme_peak_error_deg"] == 0.4
    assert all(math.isnan(v) for v in programme_metrics(error, np.zeros(6)).values())


def test_rate_feedforward_baseline_tracks_the_ramps_of_the_rigid_vehicle() -> None:
    # on a constant-rate segment the error stays below 0.02 deg; without the rate feed-forward
    # the PD law lags the 0.75 deg/s ramp by about P / K * rate
    gains = load_gains("mrp_pd_ff")
    rows, trajectories = run_episodes(make_baseline("mrp_pd_ff", gains), PITCH, [0, 1, 2], {"slosh": False},
                                      record=True)
    lagging, lagged = run_episodes(make_baseline("mrp_pd_ff", {**gains, "rate_feedforward": False}), PITCH, [0],
                                   {"slosh": False}, record=True)
    ramp = slice(75, 125)  # 15 .. 25 s, the pitch-over's steady part
    for row, tr in zip(rows, trajectories, strict=True):
        assert row["termination"] == "burn_complete"
        assert tr.attitude_error_deg[ramp].max() < 0.02, row
        assert row["programme_rms_error_deg"] < 0.25 and row["final_error_deg"] < 0.01, row
    lag = math.degrees(gains["P"] / gains["K"] * math.radians(0.75))
    assert lagged[0].attitude_error_deg[ramp].min() > 0.5 * lag
    assert "programme_rms_error_deg" not in run_episodes(make_baseline("mrp_pd_ff"), "SloshGym/ThrustSteering-v0",
                                                         [0], {"slosh": False})[0][0]
