"""A gated residual policy: the learned action scaled by min(1, attitude error / gate_deg) before
it is added to its baseline's, in training and in evaluation alike; its deterministic action is
the expected command of that gated, clipped sum."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")
integrate = pytest.importorskip("scipy.integrate", reason="scipy (a dependency of the train extra) is missing")

import torch  # noqa: E402

from agents.policies.expected_command import command  # noqa: E402
from agents.policies.factory import load_policy  # noqa: E402
from agents.policies.sb3 import SB3Policy  # noqa: E402
from agents.runs.algorithms import GAUSSIAN, Decision  # noqa: E402
from agents.runs.residual import RESIDUAL_BOUND, gate_gain, observation_layout  # noqa: E402
from agents.runs.run_config import load_run_config, read_run_config  # noqa: E402
from agents.training.train import train  # noqa: E402

GATE_DEG = 5.0


def _observation_at(env: object, error_deg: float) -> np.ndarray:
    """An observation whose attitude error is ``error_deg`` about (1, 2, 2)/3 (other entries 0)."""
    layout = observation_layout(env)
    obs = np.zeros(layout.size, dtype=np.float32)
    obs[layout.slice("attitude_error")] = math.tan(math.radians(error_deg) / 4.0) * np.array([1.0, 2.0, 2.0]) / 3.0
    return obs


@pytest.mark.parametrize(("error_deg", "gain"), [(0.0, 0.0), (0.5, 0.1), (2.5, 0.5), (5.0, 1.0), (40.0, 1.0)])
def test_the_gain_grows_linearly_with_the_error_up_to_the_gate(error_deg: float, gain: float) -> None:
    env = gym.make("SloshGym/Pointing-v1")
    layout = observation_layout(env)
    got = gate_gain(_observation_at(env, error_deg), layout, GATE_DEG)
    assert got.shape == (1, 1)
    assert got[0, 0] == pytest.approx(gain, abs=2e-7)  # float32 observation


def test_a_task_without_the_attitude_error_is_refused_with_the_entries_it_has() -> None:
    cfg = copy.deepcopy(read_run_config("test_tiny"))
    cfg.update(env_id="SloshGym/Burn-v1", env_kwargs={},
               residual={"baseline": "baseline:mrp_pd_ff@burn_slosh", "gate_deg": 1.0})
    with pytest.raises(ValueError, match=r"residual.gate_deg: .*'attitude_error' entry, which SloshGym/Burn-v1 "
                                         r"does not observe \(it observes \['commanded_direction'"):
        load_run_config(cfg)


def test_a_gate_without_a_baseline_is_refused() -> None:
    with pytest.raises(ValueError, match=r"residual.gate_deg: gates a residual policy: set residual.baseline"):
        load_run_config({**read_run_config("test_tiny"), "residual": {"baseline": None, "gate_deg": 1.0}})


@pytest.mark.parametrize("low", [-1.0, 0.0])
@pytest.mark.parametrize(("offset", "gain", "mean", "std"), [
    (0.3, 0.5, 0.4, 1.2),      # wide: both bounds and the residual's own bound reached
    (-0.9, 0.2, -1.5, 0.8),    # baseline near the lower bound, mean beyond the residual bound after clipping
    (0.95, 1.0, 0.1, 2.5),     # the ungated case: equal to clip(b + a, lo, 1)
    (0.0, 0.05, 3.0, 0.3),     # mean beyond the bound 2: the inner clip dominates
    (0.6, 0.7, -0.2, 0.01),    # narrow
])
def test_the_gated_expected_command_equals_its_quadrature(offset: float, gain: float, mean: float, std: float,
                                                          low: float) -> None:
    def integrand(z: float) -> float:
        a = min(max(mean + std * z, -RESIDUAL_BOUND), RESIDUAL_BOUND)
        return min(max(offset + gain * a, low), 1.0) * math.exp(-0.5 * z * z) / math.sqrt(2.0 * math.pi)

    kinks = [(k - mean) / std for k in (-RESIDUAL_BOUND, RESIDUAL_BOUND)]
    kinks += [((level - offset) / gain - mean) / std for level in (low, 1.0)]
    reference, _ = integrate.quad(integrand, -12.0, 12.0, points=[k for k in kinks if -12.0 < k < 12.0],
                                  epsabs=1e-13, epsrel=1e-12, limit=200)
    decision = Decision(GAUSSIAN, np.array([[mean]]), np.array([[std]]))
    got = command(decision, np.array([[offset]]), np.array([low]), expected=True, gain=np.array([[gain]]),
                  bound=RESIDUAL_BOUND)
    assert float(got[0, 0]) == pytest.approx(reference, abs=1e-7)  # float32 output
    if gain == 1.0:  # no gate: the ungated command, whose bounds the inner clip never moves
        plain = command(decision, np.array([[offset]]), np.array([low]), expected=True)
        assert float(got[0, 0]) == float(plain[0, 0])


def test_at_the_target_the_command_is_the_baselines_whatever_the_network_says() -> None:
    decision = Decision(GAUSSIAN, np.array([[1.7, -0.6, 0.2]]), np.array([[0.9, 0.1, 2.0]]))
    offset = np.array([[0.25, -0.5, 0.0]])
    for expected in (True, False):
        got = command(decision, offset, np.full(3, -1.0), expected=expected, gain=np.zeros((1, 1)),
                      bound=RESIDUAL_BOUND)
        np.testing.assert_array_equal(got, offset.astype(np.float32))


def test_a_trained_gated_residual_commands_baseline_plus_gained_output_in_evaluation(tmp_path: Path) -> None:
    """The gate comes back with the model from its config.yaml; with a constant network output c
    (the action layer's weights zeroed, its bias c) and the distribution's centre as deterministic
    action, each step commands clip(baseline + min(1, error / gate) c, -1, 1)."""
    cfg = copy.deepcopy(read_run_config("test_tiny"))
    cfg.update(num_envs=8, total_timesteps=256, checkpoint_freq=0,
               eval={"freq": 0, "episodes": 1, "seed": 0, "env_kwargs": None},
               residual={"baseline": "baseline:mrp_pd", "gate_deg": 30.0})  # beyond the task's initial errors
    out = train(cfg, output_dir=tmp_path, progress_bar=False)
    policy = SB3Policy.load(out / "final", deterministic_action="mean")
    assert policy.residual_gate_deg == 30.0
    c = np.array([0.75, -1.5, 0.3125])  # exact in the float32 network
    with torch.no_grad():
        policy.model.policy.action_net.weight.zero_()
        policy.model.policy.action_net.bias.copy_(torch.as_tensor(c))
    baseline = load_policy("baseline:mrp_pd")
    env = gym.make("SloshGym/Pointing-v0", **load_run_config(out / "config.yaml")["env_kwargs"])
    obs, _ = env.reset(seed=901)
    policy.reset(env)
    baseline.reset(env)
    gains = []
    for _ in range(60):
        got = policy.act(obs, env)
        gain = gate_gain(obs, observation_layout(env), 30.0)[0, 0]
        expected = np.clip(baseline.act(obs, env) + gain * c, -1.0, 1.0).astype(np.float32)
        np.testing.assert_array_equal(got, expected)
        gains.append(gain)
        obs, *_ = env.step(got)
    assert 0.0 < min(gains) < 1.0 and max(gains) - min(gains) > 0.1  # the gain follows the error
