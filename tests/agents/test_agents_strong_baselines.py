"""The strongest classical baselines: engine feed-forward, input shaping, eigenaxis slew."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from agents.baselines.registry import make_baseline
from agents.baselines.shaping import impulses
from agents.baselines.slew import bang_coast_bang, dcm_to_mrp, principal_dcm
from agents.evaluation.rollout import run_episodes
from agents.policies.factory import load_policy
from slosh_gym.config import load_spacecraft_config, to_dict
from slosh_gym.dynamics.equations import mass_properties

STEERING = "SloshGym/ThrustSteering-v0"
# randomisation the baseline cannot observe switched off: its feed-forward is then exact
KNOWN_VEHICLE = {"randomization": {"com_offset_m": None, "thrust_scale": None}}


def _kick_stage_off_axis() -> dict:
    cfg = to_dict(load_spacecraft_config("kick_stage"))
    cfg["hub"]["r_BcB_B"] = [0.01, -0.02, 0.8]  # a known dry-CoM offset from the thrust line
    return cfg


@pytest.mark.parametrize("env_id,kwargs", [
    (STEERING, {"spacecraft": _kick_stage_off_axis()}),
    ("SloshGym/Burn-v0", {"action_mode": "thrusters"}),  # geo_sat_2000kg: the engine's tank drains off-centre
])
def test_feedforward_cancels_the_engine_torque_about_the_com(env_id: str, kwargs: dict) -> None:
    env = gym.make(env_id, slosh=False, **KNOWN_VEHICLE, **kwargs)
    policy = make_baseline("mrp_pd_ff")
    obs, _ = env.reset(seed=3)
    base = env.unwrapped
    policy.reset(env)
    model = base.model
    engine = model.spacecraft_config.thrusters[model.engine]
    capacity = np.array([t.capacity for t in model.spacecraft_config.tanks])
    fuel = model.observation.slice("fuel")
    for _ in range(40):  # the fill changes as the engine burns
        sc, out = base.spacecraft, np.zeros(13)
        mass_properties(sc.p, sc.ip, sc.x, out)
        torque = np.cross(np.asarray(engine.r_ThB_B) - out[1:4], engine.max_thrust * np.asarray(engine.direction))
        assert np.linalg.norm(torque) > 1e-3
        exact = obs.astype(float)[None]  # the fuel state without the observation's float32 rounding
        exact[0, fuel] = sc.propellant_masses() / capacity
        np.testing.assert_allclose(policy.feedforward(exact)[0], -torque, rtol=0.0, atol=1e-12 * np.abs(torque).max())
        obs, *_ = env.step(policy.act(obs, env))


@pytest.mark.parametrize("shaper", ["zv", "zvd"])
def test_shapers_leave_no_residual_vibration_at_their_mode(shaper: str) -> None:
    omega, zeta = 0.48, 0.01
    amp, times = impulses(shaper, omega, zeta)
    assert amp.sum() == pytest.approx(1.0) and (amp > 0).all() and times[0] == 0.0
    wd = omega * math.sqrt(1.0 - zeta**2)
    residual = np.sum(amp * np.exp(zeta * omega * times) * np.exp(1j * wd * times))
    assert abs(residual) < 1e-12
    with pytest.raises(ValueError, match="shaper: must be one of"):
        impulses("notch", omega, zeta)


@pytest.mark.parametrize("name", ["mrp_pd_ff", "mrp_pd_ff@steering_rigid"])
def test_thrust_baselines_follow_the_rigid_steering_steps(name: str) -> None:
    # each 15 deg step settles to 0.1 deg within 12 s (measured 8.0-10.0 s); the burn ends within
    # 0.1 deg of the command (measured <= 0.008 deg with the sloshing gains, <= 0.069 with the rigid ones,
    # which the search picked for settling)
    metrics, _ = run_episodes(load_policy(f"baseline:{name}"), STEERING, [0, 1, 2, 3], {"slosh": False},
                              settle_tol_deg=0.1)
    for m in metrics:
        assert m["termination"] == "burn_complete"
        assert m["settling_time_m1_s"] <= 12.0 and m["settling_time_m2_s"] <= 12.0, m
        assert m["final_error_deg"] <= 0.1


@pytest.mark.parametrize("name", ["mrp_pd_ff_zv", "mrp_pd_ff_zvd"])
def test_shaped_baselines_follow_the_sloshing_steering_steps(name: str) -> None:
    # what shaping is for: the sloshing vehicle (on the rigid one these gains, unshaped there,
    # command up to 140 N m, enough to trip the 5 deg/s rate limit on a 15 deg step)
    # (measured: settling 10.0-11.6 s ZV, 16.4-19.0 s ZVD; final error <= 0.091 deg)
    metrics, _ = run_episodes(load_policy(f"baseline:{name}"), STEERING, [0, 1, 2, 3], settle_tol_deg=0.1)
    for m in metrics:
        assert m["termination"] == "burn_complete"
        assert m["settling_time_m1_s"] <= 20.0 and m["settling_time_m2_s"] <= 20.0, m
        assert m["final_error_deg"] <= 0.1


def test_bang_coast_bang_is_rate_limited_and_ends_at_rest_on_the_angle() -> None:
    t = np.linspace(0.0, 100.0, 10001)
    angle, accel, rate = np.full_like(t, 1.5), np.full_like(t, 0.002), 0.03
    theta, theta_dot, theta_ddot = bang_coast_bang(angle, accel, rate, t)
    assert theta_dot.max() == pytest.approx(rate) and theta_ddot.max() == pytest.approx(0.002)
    np.testing.assert_allclose(np.gradient(theta, t)[1:-1], theta_dot[1:-1], atol=1e-4)  # consistent
    end = 2 * rate / 0.002 + (1.5 - rate**2 / 0.002) / rate
    assert theta[t >= end] == pytest.approx(1.5) and (theta_dot[t >= end] == 0.0).all()
    free, _, _ = bang_coast_bang(angle, accel, None, t)  # no rate limit: bang-bang
    assert free[t >= 2.0 * math.sqrt(1.5 / 0.002)] == pytest.approx(1.5)


def test_principal_rotation_round_trips_through_the_mrp() -> None:
    rng = np.random.default_rng(2)
    e = rng.normal(size=(20, 3))
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    angle = rng.uniform(0.0, 3.0, 20)
    np.testing.assert_allclose(dcm_to_mrp(principal_dcm(e, angle)), e * np.tan(angle / 4.0)[:, None], atol=1e-12)


def test_eigenaxis_slew_settles_the_rigid_pointing_task_and_respects_its_rate_limit() -> None:
    policy = make_baseline("eigenaxis_slew", {"K": 120.0, "P": 350.0, "slew_rate_deg_s": 0.5,
                                              "slew_accel_fraction": 0.5})
    metrics, _ = run_episodes(policy, "SloshGym/Pointing-v0", list(range(100, 106)), {"task": "pointing_easy"})
    for m in metrics:
        assert m["final_error_deg"] <= 0.01 and m["success"], m
        assert m["peak_rate_deg_s"] <= 0.55
