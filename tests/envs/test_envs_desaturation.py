"""Momentum desaturation of the reaction wheels with the RCS (``task.desaturation``): under a
constant disturbance torque the wheels saturate without it and stay below their limit with it,
attitude held, the stored momentum unloaded by RCS couples that drain the tanks."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from agents.baselines.registry import make_baseline
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.registry import REACTION_WHEEL
from slosh_gym.envs import BurnEnv, PointingEnv
from slosh_gym.envs.pointing import PointingVectorEnv
from slosh_gym.spacecraft import state_block
from tests.helpers import NO_RANDOMIZATION

PRESET = "geo_sat_2000kg_wheels"
AT_REST = {"max_error_deg": 0.0, "max_rate_deg_s": 0.0, "slosh_angle_deg": 0.0, "slosh_rate_deg_s": 0.0}
DISTURBANCE_B = np.array([0.1, 0.05, 0.0])  # [N m], constant, on the hub
H0_B = np.array([55.0, 0.0, 0.0])  # [N m s] wheel momentum at the start: fastest wheel at 0.67 of its max speed


def env_of(enabled: bool, **desaturation: Any) -> PointingEnv:
    return PointingEnv(spacecraft=PRESET, action_mode="wheels", randomization=NO_RANDOMIZATION, initial=AT_REST,
                       control_period=1.0, integrator_dt=0.25, desaturation={"enabled": enabled, **desaturation})


def spin_axes(env: PointingEnv) -> np.ndarray:
    return np.array([w.spin_axis for w in env.model.spacecraft_config.reaction_wheels]).T


def wheel_momentum(env: PointingEnv) -> np.ndarray:
    """Wheel momentum relative to B, in B [N m s]."""
    js = np.array([w.spin_inertia for w in env.model.spacecraft_config.reaction_wheels])
    return spin_axes(env) @ (js * env.spacecraft.wheel_speeds())


def disturbed_run(enabled: bool, steps: int) -> tuple[PointingEnv, list[dict[str, Any]]]:
    """The MRP baseline holding attitude against DISTURBANCE_B, the wheels starting with H0_B."""
    env = env_of(enabled)
    env.reset(seed=0)
    sc = env.spacecraft
    js = env.model.spacecraft_config.reaction_wheels[0].spin_inertia
    sc.x[state_block(env.model.ip, REACTION_WHEEL, 1)[:, 0]] += np.linalg.pinv(spin_axes(env)) @ H0_B / js
    sc.u[L.U_TORQUE_B:L.U_TORQUE_B + 3] = DISTURBANCE_B  # wheels mode never writes the torque inputs
    env._evaluate()
    obs, policy, infos = env._obs.copy(), make_baseline("mrp_pd"), []
    for _ in range(steps):
        obs, _, terminated, _, info = env.step(policy.act(obs, env))
        assert not terminated
        infos.append({**info, "speed_fraction": np.max(np.abs(sc.wheel_speeds())) / 628.0,
                      "momentum": np.linalg.norm(wheel_momentum(env))})
    return env, infos


def test_without_desaturation_the_wheels_saturate_and_attitude_is_lost() -> None:
    _, infos = disturbed_run(False, 360)
    assert max(i["speed_fraction"] for i in infos) >= 1.0
    assert infos[-1]["attitude_error_deg"] > 1.0
    assert infos[-1]["propellant_used_kg"] == 0.0


def test_desaturation_keeps_the_wheels_below_their_limit_and_holds_attitude() -> None:
    _, infos = disturbed_run(True, 360)
    firing = [k for k, i in enumerate(infos) if i["desaturating"] == 1.0]
    # the switch reads the speeds at the start of a step (the end of the step before)
    assert firing and infos[firing[0] - 2]["speed_fraction"] < 0.8 <= infos[firing[0] - 1]["speed_fraction"]
    assert max(i["speed_fraction"] for i in infos) < 0.81
    assert max(i["attitude_error_deg"] for i in infos) < 0.3
    assert infos[-1]["momentum"] < 0.7 * infos[firing[0]]["momentum"]  # unloaded against the disturbance


def test_desaturation_propellant_is_drained_from_the_tanks() -> None:
    env, infos = disturbed_run(True, 200)
    last = infos[-1]
    assert last["desaturation_propellant_kg"] > 1e-3
    assert last["propellant_used_kg"] == pytest.approx(last["desaturation_propellant_kg"], rel=1e-9)
    throttles = env.spacecraft.u[L.U_THROTTLE:L.U_THROTTLE + len(env.model.spacecraft_config.thrusters)]
    assert throttles[0] == 0.0 and 0 < np.count_nonzero(throttles) <= 6  # RCS couples only, never the engine


def test_no_propellant_below_the_start_threshold() -> None:
    env = env_of(True)
    obs, info = env.reset(seed=1)
    assert info["desaturating"] == 0.0
    policy = make_baseline("mrp_pd")
    for _ in range(50):
        obs, _, _, _, info = env.step(policy.act(obs, env))
        assert info["desaturating"] == 0.0
    assert info["desaturation_propellant_kg"] == 0.0 and info["propellant_used_kg"] == 0.0
    assert not env.spacecraft.u[L.U_THROTTLE:L.U_THROTTLE + len(env.model.spacecraft_config.thrusters)].any()


def test_vector_env_desaturates_as_the_single_env() -> None:
    single, infos = disturbed_run(True, 130)  # firing from about step 120
    assert infos[-1]["desaturating"] == 1.0
    vec = PointingVectorEnv(1, spacecraft=PRESET, action_mode="wheels", randomization=NO_RANDOMIZATION,
                            initial=AT_REST, control_period=1.0, integrator_dt=0.25, desaturation={"enabled": True})
    vec.reset(seed=0)
    vec.X[0] = single.spacecraft.x
    vec.EP[0] = single._ep[0]
    action = np.zeros((1, 4))
    single.step(action[0])
    vec.step(action)
    np.testing.assert_array_equal(vec.U[0, L.U_THROTTLE:], single.spacecraft.u[L.U_THROTTLE:])
    assert vec.U[0, L.U_THROTTLE:].any()


@pytest.mark.parametrize(("desaturation", "message"), [
    ({"start_fraction": 1.0}, r"task.desaturation.start_fraction: must lie in \(0, 1\)"),
    ({"start_fraction": 0.5, "stop_fraction": 0.5}, r"task.desaturation.stop_fraction: must lie in \[0, start"),
    ({"stop_fraction": -0.1}, r"task.desaturation.stop_fraction: must lie in \[0, start"),
    ({"gain": 0.0}, "task.desaturation.gain: must be > 0"),
    ({"wheel_torque_fraction": 1.5}, r"task.desaturation.wheel_torque_fraction: must lie in \(0, 1\]"),
    ({"thrusters": "none_*"}, "task.desaturation.thrusters: must match 1 to 16 thrusters"),
    ({"thrusters": "rcs_tz_*"}, r"task.desaturation.thrusters: 'rcs_tz_\*' gives no couple .* about \+b1"),
    ({"enabled": "yes"}, "task.desaturation.enabled: must be true or false"),
])
def test_invalid_desaturation_is_rejected_by_field(desaturation: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        env_of(True, **desaturation) if "enabled" not in desaturation else PointingEnv(
            spacecraft=PRESET, action_mode="wheels", desaturation=desaturation)


@pytest.mark.parametrize(("extra", "accepted"), [(4, True), (5, False)])
def test_desaturation_fires_up_to_16_thrusters(extra: int, accepted: bool) -> None:
    """The preset's 12 RCS thrusters and 4 more (copies of the first, renamed) are the 16 the compiled law
    has room for; a 17th is refused by name before anything is built."""
    from slosh_gym.config import load_spacecraft_config, to_dict

    sc = to_dict(load_spacecraft_config(PRESET))
    rcs = [t for t in sc["thrusters"] if t["name"].startswith("rcs_")]
    sc["thrusters"] += [{**rcs[0], "name": f"rcs_extra_{k}"} for k in range(extra)]
    make = lambda: PointingEnv(spacecraft=sc, action_mode="wheels", randomization=NO_RANDOMIZATION,  # noqa: E731
                               desaturation={"enabled": True})
    if accepted:
        env = make()
        env.reset(seed=0)
        env.step(np.zeros(4))
    else:
        with pytest.raises(ValueError, match=r"task.desaturation.thrusters: must match 1 to 16 thrusters .*: 17\)"):
            make()


def test_desaturation_never_fires_the_burn_engine() -> None:
    with pytest.raises(ValueError, match="task.desaturation.thrusters: must not match the burn engine 'main_engine'"):
        BurnEnv(spacecraft=PRESET, action_mode="wheels", desaturation={"enabled": True, "thrusters": "*"})


def test_desaturation_needs_the_wheels_action_mode() -> None:
    with pytest.raises(ValueError, match="task.desaturation.enabled: needs action_mode 'wheels' \\(got 'torque'\\)"):
        PointingEnv(spacecraft=PRESET, desaturation={"enabled": True})
