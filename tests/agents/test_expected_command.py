"""A deterministic PPO action commands what the stochastic policy commands on average (no
clipping bias), for throttles that open above 0 and for torques clipped at both bounds."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
torch = pytest.importorskip("torch")
integrate = pytest.importorskip("scipy.integrate")

from stable_baselines3 import PPO  # noqa: E402

from agents.policies.expected_command import expected_clip  # noqa: E402
from agents.policies.sb3 import PPOPolicy  # noqa: E402
from slosh_gym.envs import actuation  # noqa: E402
from slosh_gym.envs.sb3 import make_sb3_vec_env  # noqa: E402


@pytest.mark.parametrize("low", [-1.0, 0.0])
@pytest.mark.parametrize("mean", [-2.5, -1.0, -0.3, 0.0, 0.2, 0.99, 1.7])
@pytest.mark.parametrize("std", [0.01, 0.3, 1.0, 3.0])
def test_the_closed_form_equals_the_quadrature_of_the_clipped_gaussian(mean: float, std: float, low: float) -> None:
    def integrand(x: float) -> float:
        return min(max(x, low), 1.0) * np.exp(-0.5 * ((x - mean) / std) ** 2) / (std * np.sqrt(2.0 * np.pi))

    # the kinks at the bounds as break points; the tails beyond 12 std carry < 1e-30
    points = [p for p in (low, 1.0) if mean - 12 * std < p < mean + 12 * std]
    reference, _ = integrate.quad(integrand, mean - 12 * std, mean + 12 * std, points=points or None,
                                  epsabs=1e-13, epsrel=1e-12, limit=200)
    got = float(expected_clip(torch.tensor(mean, dtype=torch.float64), torch.tensor(std, dtype=torch.float64),
                              torch.tensor(low, dtype=torch.float64)))
    assert got == pytest.approx(reference, abs=1e-11)
    assert low <= got <= 1.0


def test_a_narrow_distribution_commands_its_clipped_mean() -> None:
    mean = torch.tensor([-3.0, -0.5, 0.0, 0.25, 0.9, 4.0], dtype=torch.float64)
    std = 1e-4
    got = expected_clip(mean, torch.full_like(mean, std), torch.tensor(0.0, dtype=torch.float64)).numpy()
    # equal away from the bounds; at a bound the gap is std * phi(0) = 0.399 std, its largest
    np.testing.assert_allclose(np.delete(got, 2), np.clip(np.delete(mean.numpy(), 2), 0.0, 1.0), atol=1e-15)
    assert got[2] == pytest.approx(std / np.sqrt(2.0 * np.pi), rel=1e-12)


def _wide_policy(env_id: str, mean: float) -> tuple[PPOPolicy, object]:
    """An untrained PPO policy with a wide Gaussian (std e^0.3 = 1.35 of the action range's half)
    centred near ``mean`` (its output layer's bias), and a single env of ``env_id`` after a
    seeded reset."""
    model = PPO("MlpPolicy", make_sb3_vec_env(env_id, num_envs=1), seed=3, device="cpu",
                policy_kwargs={"log_std_init": 0.3})
    with torch.no_grad():
        model.policy.action_net.bias.fill_(mean)
    env = gym.make(env_id)
    env.reset(seed=11)
    return PPOPolicy(model, deterministic_action="expected"), env


def _commands(env: object, actions: np.ndarray) -> np.ndarray:
    """The inputs u (torques, throttles) the env's own action mapping writes for each action."""
    base = env.unwrapped
    m, sc = base.model, base.spacecraft
    u = np.empty((len(actions), sc.u.shape[0]))
    for k, action in enumerate(actions):
        row, a, ep = sc.u.copy(), base._a.copy(), base._ep.copy()
        assert actuation.apply_action(np.asarray(action, dtype=np.float64), a, row, ep[0], m.agent_thr, m.constants)
        u[k] = row
    return u


@pytest.mark.parametrize(("env_id", "centre"), [("SloshGym/ThrustSteering-v0", 0.0), ("SloshGym/Pointing-v0", 0.8)])
def test_the_deterministic_action_commands_the_policys_expected_command(env_id: str, centre: float) -> None:
    """ThrustSteering-v0: twelve throttles max(a, 0), the Gaussian centred at the closed throttle;
    Pointing-v0: three torques a * max, centred near the upper bound."""
    policy, env = _wide_policy(env_id, centre)
    obs = env.unwrapped._obs.copy()
    deterministic = policy.act(obs, env)
    with torch.no_grad():
        tensor, _ = policy.model.policy.obs_to_tensor(obs)
        samples = policy.model.policy.get_distribution(tensor).distribution.sample((40_000,))[:, 0].numpy()
    sampled = _commands(env, samples)
    mean, sem = sampled.mean(axis=0), sampled.std(axis=0) / np.sqrt(len(samples))
    got = _commands(env, deterministic[None])[0]
    scale = np.abs(sampled).max(axis=0) + 1e-300
    # within 5 standard errors of the Monte-Carlo mean (sem ~ 0.3 % of full scale)
    assert np.all(np.abs(got - mean) <= 5.0 * sem + 1e-12 * scale)
    # ... where the clipped Gaussian mean misses it by much more on the commanded inputs
    mean_action = PPOPolicy(policy.model, deterministic_action="mean").act(obs, env)
    missed = np.abs(_commands(env, mean_action[None])[0] - mean)
    assert missed.max() > 20.0 * sem.max()
    env.close()


def test_an_unknown_deterministic_action_is_named() -> None:
    with pytest.raises(ValueError, match=r"deterministic_action: must be one of \['auto', 'expected', 'mean'\]"):
        PPOPolicy(None, deterministic_action="median")


@pytest.mark.parametrize("low", [-1.0, 0.0])
@pytest.mark.parametrize(("high", "offset"), [(1.0, 0.0), (2.0, 0.0), (2.0, 0.7), (2.0, -0.9)])
@pytest.mark.parametrize(("mean", "std"), [(0.0, 0.05), (0.0, 1.0), (-1.5, 0.8), (0.4, 2.5), (3.0, 0.3)])
def test_the_squashed_gaussian_command_equals_its_quadrature(mean: float, std: float, high: float, offset: float,
                                                             low: float) -> None:
    """SAC's tanh-squashed Gaussian (``high`` tanh(mean + std eps)), a residual's ``offset`` added."""
    from agents.policies.expected_command import expected_squashed

    def integrand(z: float) -> float:
        return min(max(offset + high * np.tanh(mean + std * z), low), 1.0) * np.exp(-0.5 * z * z) / np.sqrt(2 * np.pi)

    reference, _ = integrate.quad(integrand, -14.0, 14.0, epsabs=1e-13, epsrel=1e-12, limit=400)
    t = {k: torch.tensor(v, dtype=torch.float64) for k, v in
         (("mean", mean), ("std", std), ("high", high), ("offset", offset), ("low", low))}
    got = float(expected_squashed(t["mean"], t["std"], t["high"], t["offset"], t["low"]))
    assert got == pytest.approx(reference, abs=1e-9)


@pytest.mark.parametrize(("env_id", "resolved"), [
    ("SloshGym/ThrustSteering-v0", "mean"), ("SloshGym/Burn-v1", "mean"),
    ("SloshGym/Pointing-v0", "expected"), ("SloshGym/Burn-v0", "expected")])
def test_auto_takes_the_centre_where_the_env_echoes_throttles(env_id: str, resolved: str) -> None:
    """ThrustSteering-v0 and Burn-v1 observe their previous action and command throttles max(a, 0):
    an expected throttle (>= 0) would be echoed where training saw clipped samples (< 0 when closed)."""
    from agents.policies.expected_command import resolve

    env = gym.make(env_id)
    n = env.action_space.shape[0]
    assert resolve("auto", env, n) == resolved
    assert resolve("expected", env, n) == "expected" and resolve("mean", env, n) == "mean"
    env.close()
