"""SloshGym/Burn-v0: the burn, its delta-V report, the thrust-axis error and its termination."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import slosh_gym  # noqa: F401  (registers the environments)
from slosh_gym.dynamics import layout as L
from slosh_gym.envs import BurnEnv
from tests.helpers import NO_RANDOMIZATION, STILL, dcm, mrp_of, rotation_about

G0 = 9.80665


def com_velocity(env: BurnEnv) -> np.ndarray:
    em = env.spacecraft.energy_momentum()
    return em["lin_mom_N"] / env.spacecraft.mass_properties()["mass"]


def test_the_burn_ends_the_episode_after_its_duration() -> None:
    env = gym.make("SloshGym/Burn-v0", burn={"duration": 4.0})
    obs, _ = env.reset(seed=0)
    remaining = [obs[8]]
    off = np.concatenate([np.zeros(3), -np.ones(12)])
    terminated = truncated = False
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = env.step(off)
        remaining.append(obs[8])
    assert len(remaining) == 21 and terminated and not truncated
    assert info["termination"] == "burn_complete" and info["reward_termination"] == 0.0
    np.testing.assert_allclose(remaining, np.linspace(1.0, 0.0, 21), atol=1e-6)


def test_delta_v_is_the_com_velocity_change_and_follows_the_rocket_equation() -> None:
    env = BurnEnv(action_mode="torque", slosh=False, initial=STILL, randomization=NO_RANDOMIZATION,
                  burn={"duration": 10.0})
    env.reset(seed=3)
    v0, m0 = com_velocity(env), env.spacecraft.mass_properties()["mass"]
    terminated = False
    while not terminated:
        _, _, terminated, _, info = env.step(np.zeros(3))
    dv = com_velocity(env) - v0
    m1 = env.spacecraft.mass_properties()["mass"]
    engine = env.spacecraft.config.thrusters[env.model.engine]
    assert info["delta_v_achieved"] == pytest.approx(np.linalg.norm(dv), rel=1e-9)
    assert info["delta_v_achieved"] == pytest.approx(engine.isp * G0 * math.log(m0 / m1), rel=1e-5)
    assert info["propellant_used_kg"] == pytest.approx(m0 - m1, rel=1e-9)
    assert info["propellant_used_kg"] == pytest.approx(engine.max_thrust / (engine.isp * G0) * 10.0, rel=1e-9)
    assert 0.0 < info["delta_v_direction_error_deg"] < 0.5  # the CoM walks off the thrust line


@pytest.mark.parametrize("seed", [3, 11])
def test_the_delta_v_direction_error_is_the_angle_of_the_whole_com_velocity_change_from_the_command(seed: int) -> None:
    """Every component counts: the commanded direction is drawn in N at reset, so the CoM's velocity
    change has components along all three axes of N (each >= 10 % of it here), and the reported
    angle is that of the full vector from the command (to 1e-6 relative)."""
    env = BurnEnv(action_mode="torque", slosh=False, initial=STILL, randomization=NO_RANDOMIZATION,
                  burn={"duration": 10.0})
    env.reset(seed=seed)
    v0 = com_velocity(env)
    terminated = False
    while not terminated:
        _, _, terminated, _, info = env.step(np.zeros(3))
    dv = com_velocity(env) - v0
    assert (np.abs(dv) > 0.1 * np.linalg.norm(dv)).all()
    d_N = env._ep[0]["d_N"]
    expected = math.degrees(math.acos(np.clip(dv @ d_N / (np.linalg.norm(dv) * np.linalg.norm(d_N)), -1.0, 1.0)))
    assert info["delta_v_direction_error_deg"] == pytest.approx(expected, rel=1e-6)


def test_the_burn_ends_when_the_engines_own_tank_runs_dry() -> None:
    """geo_sat_2000kg with its main engine fed from its second tank, cut to 3 kg and no slosh masses: the
    400 N engine (0.127 kg/s) empties it 23.5 s into a 60 s burn, and the episode ends there as
    propellant_exhausted, the first tank untouched."""
    from slosh_gym.config import load_spacecraft_config, to_dict

    sc = to_dict(load_spacecraft_config("geo_sat_2000kg"))
    for thruster in sc["thrusters"]:
        if thruster["name"] == "main_engine":
            thruster["tank"] = "tank_mx"
    sc["tanks"][1]["propellant_mass"] = 3.0
    sc["pendulums"] = [pd for pd in sc["pendulums"] if pd["tank"] != "tank_mx"]
    sc["spring_masses"] = [sm for sm in sc.get("spring_masses", []) if sm.get("tank") != "tank_mx"]
    env = BurnEnv(spacecraft=sc, action_mode="torque", initial=STILL, randomization=NO_RANDOMIZATION,
                  max_rate_deg_s=180.0)  # the emptying tank turns the vehicle: no rate limit before it is dry
    obs, _ = env.reset(seed=0)
    fuel = env.model.observation.read(obs, "fuel").copy()
    steps, terminated = 0, False
    while not terminated:
        obs, _, terminated, _, info = env.step(np.zeros(3))
        steps += 1
    engine = env.spacecraft.config.thrusters[env.model.engine]
    flow = engine.max_thrust / (engine.isp * G0)
    assert info["termination"] == "propellant_exhausted"
    assert steps == math.ceil(3.0 / flow / env.task.control_period)
    assert info["propellant_used_kg"] == pytest.approx(3.0, rel=1e-9)
    after = env.model.observation.read(obs, "fuel")
    assert after[0] == fuel[0] > 0.5 and after[1] == 0.0 < fuel[1]


def test_the_error_is_the_angle_of_the_thrust_axis_from_the_delta_v_direction() -> None:
    env = BurnEnv(action_mode="torque", initial=STILL, randomization=NO_RANDOMIZATION,
                  burn={"throttle": 1e-9})  # nothing moves within a step
    axis = np.array(env.spacecraft.config.thrusters[env.model.engine].direction)
    for turn_axis, angle, expected in ((0, 0.4, 0.4), (1, 2.5, 2.5), (2, 1.0, 0.0)):  # roll is free
        obs, info = env.reset(seed=5)
        np.testing.assert_allclose(obs[0:3], axis, atol=1e-7)
        assert info["attitude_error_deg"] == pytest.approx(0.0, abs=1e-6)
        turn = rotation_about(turn_axis, angle)
        sc = env.spacecraft
        sc.x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3] = mrp_of(turn @ dcm(sc.sigma_BN))
        obs, _, _, _, info = env.step(np.zeros(3))
        np.testing.assert_allclose(obs[0:3], turn @ axis, atol=1e-6)
        assert info["attitude_error_deg"] == pytest.approx(math.degrees(expected), abs=1e-5)


def test_an_empty_engine_tank_terminates_the_burn() -> None:
    env = BurnEnv(action_mode="torque", slosh=False, randomization={**NO_RANDOMIZATION, "fill_fraction": [1e-3, 1e-3]})
    env.reset(seed=0)
    for _ in range(50):
        _, _, terminated, _, info = env.step(np.zeros(3))
        if terminated:
            break
    assert terminated and info["termination"] == "propellant_exhausted"
    assert info["reward_termination"] == -env.task.reward.termination_penalty
    assert env.spacecraft.propellant_masses()[0] == 0.0


def test_rcs_thrusters_can_hold_the_thrust_axis_through_the_default_burn() -> None:
    """A wheel + RCS controller keeps the default burn within 1.5 deg: the task is feasible."""
    env = gym.make("SloshGym/Burn-v0")
    task = env.unwrapped
    names = task.model.agent_thruster_names
    axis = np.array(task.spacecraft.config.thrusters[task.model.engine].direction)
    max_rate = math.radians(task.task.max_rate_deg_s)
    obs, _ = env.reset(seed=1)
    terminated = False
    errors = []
    while not terminated:
        d = obs[0:3].astype(float)
        e = np.cross(axis, d)
        theta = math.atan2(np.linalg.norm(e), axis @ d)
        omega_cmd = 0.2 * theta * e / max(np.linalg.norm(e), 1e-12)
        torque = 1500.0 * (omega_cmd - obs[3:6] * max_rate)
        wheels = np.clip(torque, -2.0, 2.0)
        action = np.concatenate([wheels / 2.0, -np.ones(len(names))])
        for i, ax in enumerate("xyz"):
            rest = torque[i] - wheels[i]
            for k in (1, 2):  # a pair gives ~18 N m about b_i
                action[3 + names.index(f"rcs_t{ax}_{'p' if rest > 0 else 'm'}{k}")] = 2 * min(abs(rest) / 18, 1) - 1
        obs, _, terminated, _, info = env.step(action)
        errors.append(info["attitude_error_deg"])
    assert info["termination"] == "burn_complete"
    assert max(errors[100:]) < 1.5 and info["delta_v_direction_error_deg"] < 1.5
    assert 12.0 < info["delta_v_achieved"] < 14.5


@pytest.mark.parametrize("angle_deg", [0.5, 3.0])
def test_the_delta_v_loss_is_the_thrust_weighted_mean_of_one_minus_cos_theta(angle_deg: float) -> None:
    # The thrust axis starts angle_deg off the delta-V direction and turns slowly (no torque, no slosh;
    # the engine's tank moves the CoM off the thrust line): the share of the delta-V lost is the time
    # quadrature of 1 - cos(theta) weighted by the thrust acceleration F / m(t), trapezoidal over the steps.
    env = BurnEnv(action_mode="torque", slosh=False, initial=STILL, randomization=NO_RANDOMIZATION,
                  burn={"duration": 20.0})
    _, info = env.reset(seed=5)
    sc = env.spacecraft
    sc.x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3] = mrp_of(rotation_about(0, math.radians(angle_deg)) @ dcm(sc.sigma_BN))
    env.unwrapped._evaluate()
    assert env.unwrapped._out[0]["delta_v_loss"] == 0.0  # nothing gained yet
    theta, accel = [math.radians(angle_deg)], [1.0 / sc.mass_properties()["mass"]]
    terminated = False
    while not terminated:
        _, _, terminated, _, info = env.step(np.zeros(3))
        theta.append(math.radians(info["attitude_error_deg"]))
        accel.append(1.0 / sc.mass_properties()["mass"])
    loss_dt = np.array(accel) * (1.0 - np.cos(theta))
    expected = np.sum(loss_dt[1:] + loss_dt[:-1]) / np.sum(np.array(accel[1:]) + accel[:-1])
    assert max(theta) > 1.04 * theta[0]  # it turns: the quadrature is exercised
    # measured 7.6e-5 (0.5 deg, where the axis turns by as much again in the 20 s) and 3.1e-6 (3 deg):
    # the trapezoid's error in the step, which the margin of 2.5 covers
    assert info["delta_v_loss"] == pytest.approx(expected, rel=2e-4)
