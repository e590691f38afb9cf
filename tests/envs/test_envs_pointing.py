"""SloshGym/Pointing-v0: conformance, observation, actions, reward, termination, physics."""

from __future__ import annotations

import copy
import math
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import slosh_gym  # noqa: F401  (registers the environments)
from slosh_gym.config import load_spacecraft_config, to_dict
from slosh_gym.dynamics import layout as L
from slosh_gym.envs import PointingEnv
from tests.helpers import NO_RANDOMIZATION, STILL, dcm, mrp_of, relative_drift, rotation_about

# the newest version of every task (making an older one warns that it is out of date)
CURRENT_VERSIONS = ["SloshGym/Pointing-v1", "SloshGym/Burn-v2", "SloshGym/ThrustSteering-v1",
                    "SloshGym/PitchProgram-v1"]


def pd_action(obs: np.ndarray, max_rate: float) -> np.ndarray:
    """Rate-limited PD in torque mode: track omega_cmd = -axis * min(sqrt(2 a theta), 0.1 theta)."""
    sigma = obs[0:3].astype(float)
    omega = obs[3:6] * max_rate
    norm = np.linalg.norm(sigma)
    theta = 4.0 * math.atan(norm)
    axis = sigma / norm if norm > 0.0 else sigma
    omega_cmd = -axis * min(math.sqrt(2.0 * 7e-4 * theta), 0.1 * theta)
    return np.clip(700.0 * (omega_cmd - omega) / 2.0, -1.0, 1.0)


# ---- conformance ---------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", CURRENT_VERSIONS)
def test_gymnasium_env_checker_passes_without_warnings(env_id: str) -> None:
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(gym.make(env_id).unwrapped)  # also renders in every declared render mode
    assert [str(w.message) for w in caught] == []


@pytest.mark.parametrize("env_id", CURRENT_VERSIONS)
def test_stable_baselines3_env_checker_passes_without_warnings(env_id: str) -> None:
    from stable_baselines3.common.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(gym.make(env_id).unwrapped)
    assert [str(w.message) for w in caught] == []


def test_registration_sets_the_time_limit_and_the_native_vector_env() -> None:
    spec = gym.spec("SloshGym/Pointing-v0")
    assert spec.max_episode_steps == 600 and spec.vector_entry_point.endswith("PointingVectorEnv")
    assert gym.spec("SloshGym/Burn-v0").max_episode_steps == 1000
    env = gym.make("SloshGym/Pointing-v0")
    assert isinstance(env.unwrapped, PointingEnv)
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
    assert env.observation_space.shape == (11,) and np.all(np.isfinite(env.observation_space.high))


def test_reset_with_a_seed_reproduces_the_episode_bit_for_bit() -> None:
    def rollout(env: gym.Env, seed: int) -> list[Any]:
        obs, info = env.reset(seed=seed)
        record = [obs, info["slosh_angles_deg"], env.unwrapped.spacecraft.p.copy()]
        actions = np.random.default_rng(seed).uniform(-1.0, 1.0, (50, 3))
        for a in actions:
            obs, reward, _, _, info = env.step(a)
            record += [obs, reward, info["attitude_error_deg"], info["slosh_angles_deg"]]
        return record

    env = gym.make("SloshGym/Pointing-v0")
    first = rollout(env, 7)
    rollout(env, 3)  # another episode in between must leave no trace
    again = rollout(env, 7)
    fresh = rollout(gym.make("SloshGym/Pointing-v0"), 7)
    other = rollout(env, 8)
    for a, b, c in zip(first, again, fresh, strict=True):
        assert np.array_equal(a, b) and np.array_equal(a, c)
    assert not np.array_equal(first[0], other[0])


# ---- observation and actions ---------------------------------------------------------------


def test_attitude_error_is_the_mrp_of_b_relative_to_the_target_in_the_short_rotation() -> None:
    env = PointingEnv(initial=STILL, randomization=NO_RANDOMIZATION)
    for angle in (0.3, 2.0, math.radians(200.0)):
        obs, info = env.reset(seed=11)
        assert info["attitude_error_deg"] == pytest.approx(0.0, abs=1e-9)
        sc = env.spacecraft
        turn = rotation_about(0, angle)  # B is R at reset: [B'R] = turn
        sc.x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3] = mrp_of(turn @ dcm(sc.sigma_BN))
        obs, _, _, _, info = env.step(np.zeros(3))  # at rest, no torque, no slosh: nothing moves
        np.testing.assert_allclose(dcm(obs[0:3]), turn, atol=1e-6)
        assert np.linalg.norm(obs[0:3]) <= 1.0
        short = min(angle, 2.0 * math.pi - angle)
        assert info["attitude_error_deg"] == pytest.approx(math.degrees(short), abs=1e-9)


def test_observation_components_and_scaling() -> None:
    env = PointingEnv(observe_slosh=True)
    obs, _ = env.reset(seed=4)
    sc, task = env.spacecraft, env.task
    n_tank, n_pend = sc.counts["tanks"], sc.counts["pendulums"]
    assert obs.shape == (3 + 3 + n_tank + 3 + 6 * n_pend,) and obs.dtype == np.float32
    np.testing.assert_allclose(obs[3:6], sc.omega_BN_B / math.radians(task.max_rate_deg_s), rtol=1e-6)
    capacity = np.array([t.capacity for t in sc.config.tanks])
    np.testing.assert_allclose(obs[6:6 + n_tank], sc.propellant_masses() / capacity, rtol=1e-6)
    np.testing.assert_array_equal(obs[6 + n_tank:9 + n_tank], 0.0)
    pos, vel = sc.slosh_positions()
    slosh = obs[9 + n_tank:].reshape(n_pend, 6)
    lengths = np.linalg.norm(pos, axis=1)
    np.testing.assert_allclose(slosh[:, :3], pos / lengths[:, None], atol=1e-6)
    rate_scale = math.radians(task.slosh_rate_scale_deg_s)
    np.testing.assert_allclose(slosh[:, 3:], np.clip(vel / lengths[:, None] / rate_scale, -1, 1), atol=1e-6)
    rest = np.array([p.pHat_0[0] for p in sc.config.pendulums])
    angles = np.degrees(np.arccos(np.clip(np.sum(pos / lengths[:, None] * rest, axis=1), -1, 1)))
    np.testing.assert_allclose(env.step(np.zeros(3))[4]["slosh_angles_deg"], angles, atol=0.5)


def test_actions_are_clipped_and_scaled_by_the_torque_limits() -> None:
    env = PointingEnv()
    env.reset(seed=2)
    obs, *_ = env.step(np.array([0.5, -7.0, 3.0], dtype=np.float32))
    np.testing.assert_array_equal(obs[-3:], [0.5, -1.0, 1.0])
    np.testing.assert_allclose(env.spacecraft.u[:3], np.array([0.5, -1.0, 1.0]) * env._ep[0]["torque_max"])
    assert np.all(np.abs(env._ep[0]["torque_max"] / env.task.max_torque - 1.0) <= 0.1)  # torque_scale [0.9, 1.1]


def test_thruster_actions_map_to_throttles() -> None:
    env = PointingEnv(action_mode="both")
    env.reset(seed=2)
    names = env.model.agent_thruster_names
    assert len(names) == 12 and all(n.startswith("rcs_") for n in names)
    action = np.full(15, -1.0)
    action[3], action[4] = 1.0, 0.0
    env.step(action)
    throttle = env.spacecraft.u[L.U_THROTTLE:]
    all_names = [t.name for t in env.spacecraft.config.thrusters]
    assert throttle[all_names.index(names[0])] == 1.0 and throttle[all_names.index(names[1])] == 0.5
    assert throttle[all_names.index("main_engine")] == 0.0 and np.sum(throttle) == 1.5


@pytest.mark.parametrize("bad", [[np.nan, 0.0, 0.0], [0.0, np.inf, 0.0], [0.0, 0.0, -np.inf]])
def test_non_finite_actions_raise_and_never_enter_the_state(bad: list[float]) -> None:
    env = PointingEnv()
    env.reset(seed=0)
    env.step(np.array([0.2, 0.3, 0.4]))
    x, u, prev = env.spacecraft.x.copy(), env.spacecraft.u.copy(), env._a.copy()
    with pytest.raises(ValueError, match="action: must be finite"):
        env.step(np.array(bad))
    np.testing.assert_array_equal(env.spacecraft.x, x)
    np.testing.assert_array_equal(env.spacecraft.u, u)
    np.testing.assert_array_equal(env._a, prev)
    with pytest.raises(ValueError, match=r"action: must have shape \(3,\)"):
        env.step(np.zeros(4))


# ---- reward ----------------------------------------------------------------------------------


def test_each_reward_term_has_its_documented_value_and_they_sum_to_the_reward() -> None:
    """Every term from the class docstring's formula, computed here from the action and the
    step's info (v0: throttle (a + 1) / 2, no precision term), against the env's."""
    env = PointingEnv(action_mode="both", reward={"propellant_weight": 50.0}, randomization=NO_RANDOMIZATION)
    r, period = env.task.reward, env.task.control_period
    rcs = [env.model.spacecraft_config.thrusters[k] for k in env.model.agent_thr]
    flow = np.array([t.max_thrust / (t.isp * 9.80665) for t in rcs])  # [kg/s] at full throttle
    env.reset(seed=5)
    for a in np.random.default_rng(0).uniform(-1.2, 1.2, (30, 15)):
        _, reward, _, _, info = env.step(a)
        a = np.clip(a, -1.0, 1.0)
        throttle = (a[3:] + 1.0) / 2.0
        angle, rate = math.radians(info["attitude_error_deg"]), math.radians(info["rate_deg_s"])
        expected = {
            "reward_attitude": r.attitude_weight * (1.0 - angle / math.pi),
            "reward_rate": -r.rate_weight * (rate / math.radians(env.task.max_rate_deg_s)) ** 2,
            "reward_effort": -r.effort_weight * (np.sum(a[:3] ** 2) + np.sum(throttle ** 2)) / 15.0,
            "reward_propellant": -50.0 * float(throttle @ flow) * period,
            "reward_precision": 0.0,
            "reward_bonus": r.bonus if info["attitude_error_deg"] < r.tolerance_deg else 0.0,
            "reward_termination": 0.0,
        }
        assert {k: v for k, v in info.items() if k.startswith("reward_")} == pytest.approx(expected, rel=1e-9,
                                                                                           abs=1e-15)
        assert reward == pytest.approx(sum(expected.values()), rel=1e-12)


def test_a_perfect_hold_scores_higher_than_a_drift_and_the_bonus_needs_the_tolerance() -> None:
    hold = PointingEnv(initial=STILL, randomization=NO_RANDOMIZATION)
    drift = PointingEnv(initial={**STILL, "max_rate_deg_s": 0.4}, randomization=NO_RANDOMIZATION)
    returns = {}
    bonus_seen = set()
    for name, env in (("hold", hold), ("drift", drift)):
        env.reset(seed=3)
        returns[name] = 0.0
        for _ in range(100):
            _, reward, _, _, info = env.step(np.zeros(3))
            returns[name] += reward
            inside = info["attitude_error_deg"] < env.task.reward.tolerance_deg
            assert info["reward_bonus"] == (env.task.reward.bonus if inside else 0.0)
            bonus_seen.add(inside)
    assert returns["hold"] == pytest.approx(100 * (hold.task.reward.attitude_weight + hold.task.reward.bonus))
    assert returns["drift"] < returns["hold"] - 20.0
    assert bonus_seen == {True, False}


# ---- termination -------------------------------------------------------------------------------


def test_rates_beyond_the_bound_terminate_with_the_penalty() -> None:
    env = PointingEnv(max_torque=500.0)
    env.reset(seed=0)
    steps, terminated = 0, False
    while not terminated and steps < 20:
        _, reward, terminated, truncated, info = env.step(np.ones(3))
        steps += 1
    assert terminated and not truncated
    assert info["termination"] == "rate_limit" and info["rate_deg_s"] > env.task.max_rate_deg_s
    assert info["reward_termination"] == -env.task.reward.termination_penalty


def test_thrusters_only_terminate_when_their_propellant_is_gone() -> None:
    env = PointingEnv(action_mode="thrusters", slosh=False,
                      randomization={**NO_RANDOMIZATION, "fill_fraction": [1e-4, 1e-4]})
    env.reset(seed=0)
    for _ in range(50):
        _, _, terminated, _, info = env.step(np.ones(12))
        if terminated:
            break
    assert terminated and info["termination"] == "propellant_exhausted"
    np.testing.assert_array_equal(env.spacecraft.propellant_masses(), 0.0)
    assert info["propellant_used_kg"] == pytest.approx(2 * 250.0 * 1e-4)


def test_a_pd_controller_settles_a_90_deg_slew_within_the_episode() -> None:
    env = gym.make("SloshGym/Pointing-v0", initial={"max_error_deg": 90.0})
    max_rate = math.radians(env.unwrapped.task.max_rate_deg_s)
    worst = 0.0
    for seed in range(4):
        obs, info = env.reset(seed=seed)
        worst = max(worst, info["attitude_error_deg"])
        truncated = False
        while not truncated:
            obs, _, terminated, truncated, info = env.step(pd_action(obs, max_rate))
            assert not terminated
        assert info["attitude_error_deg"] < 1.0 and info["rate_deg_s"] < 0.05, (seed, info)
    assert worst > 60.0  # some of the slews were large


# ---- physics through the env -----------------------------------------------------------------


def conserved(env: PointingEnv) -> dict[str, Any]:
    em = env.spacecraft.energy_momentum()
    assert set(em) == {"orb_energy", "rot_energy", "orb_ang_mom_N", "rot_ang_mom_C_N", "lin_mom_N"}
    return em


def undamped_geo_sat() -> dict[str, Any]:
    cfg = copy.deepcopy(to_dict(load_spacecraft_config("geo_sat_2000kg")))
    for pend in cfg["pendulums"]:
        pend["damping"] = 0.0
    cfg["initial_state"].update(r_BN_N=[100.0, 200.0, -50.0], v_BN_N=[1.0, -0.5, 0.2])
    return cfg


def test_zero_action_rollout_without_damping_conserves_energy_and_momentum() -> None:
    """Same tolerance as the physics tests: relative 1e-11 over 30 s at dt = 1e-3."""
    env = PointingEnv(spacecraft=undamped_geo_sat(), integrator_dt=1e-3, initial={"slosh_rate_deg_s": 20.0})
    env.reset(seed=1)
    before = conserved(env)
    for _ in range(150):
        env.step(np.zeros(3))
    assert env.spacecraft.time == pytest.approx(30.0)
    for key, drift in relative_drift(before, conserved(env)).items():
        assert drift <= 1e-11, f"{key} drifted {drift:.2e}"


def test_the_default_timing_keeps_an_episode_conservative() -> None:
    """integrator_dt = control_period = 0.2 s, default initial slosh: drift over a 120 s
    episode stays below 1e-9 (measured ~3e-11; ~1e-6 with 20 deg/s slosh rates)."""
    env = PointingEnv(spacecraft=undamped_geo_sat())
    assert env.task.integrator_dt == env.task.control_period == 0.2
    env.reset(seed=1)
    before = conserved(env)
    for _ in range(600):
        env.step(np.zeros(3))
    for key, drift in relative_drift(before, conserved(env)).items():
        assert drift <= 1e-9, f"{key} drifted {drift:.2e}"


@pytest.mark.parametrize(("error_deg", "score"), [
    # Pointing-v1's documented term, 1 x ln(pi / max(angle, 0.01 deg)) / ln(pi / 0.01 deg), worked out
    (1.0, math.log(180.0) / math.log(18_000.0)),  # 0.5300
    (0.1, math.log(1_800.0) / math.log(18_000.0)),  # 0.7650
    (0.01, 1.0),
    (0.001, 1.0),  # below the floor: no more to earn
])
def test_pointing_v1_precision_term_at_known_errors(error_deg: float, score: float) -> None:
    """The env's precision reward at attitude errors set exactly, against the values the task's
    documented weight and 0.01 deg floor give: a floor or weight off in the kernel fails."""
    from slosh_gym.dynamics import attitude

    env = gym.make("SloshGym/Pointing-v1", initial=STILL, randomization=NO_RANDOMIZATION).unwrapped
    env.reset(seed=4)
    half = math.radians(error_deg) / 2.0
    axis = np.array([0.6, -0.8, 0.0])
    q_br = (math.cos(half), *(math.sin(half) * axis))
    sc = env.spacecraft
    sc.x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3] = attitude.quat_to_mrp(attitude.quat_mul(tuple(env._ep[0]["q_RN"]), q_br))
    env._evaluate()
    out = env._out[0]
    assert out["attitude_error_deg"] == pytest.approx(error_deg, rel=1e-9)
    assert out["reward_precision"] == pytest.approx(score, rel=1e-9)
