"""The rcs_torque action mode (ThrustSteering-v1, PitchProgram-v1, Burn-v2): the env allocates the
commanded body torque to the RCS exactly as the classical baselines' allocator does, and drains what
those throttles drain."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import slosh_gym  # noqa: F401
from slosh_gym.allocation import allocate, propellant_rates, rcs_force_matrix, rcs_torque_matrix
from slosh_gym.dynamics.equations import mass_properties
from slosh_gym.dynamics.layout import U_THROTTLE

V0, V1 = "SloshGym/ThrustSteering-v0", "SloshGym/ThrustSteering-v1"
PITCH_V0, PITCH_V1 = "SloshGym/PitchProgram-v0", "SloshGym/PitchProgram-v1"


def _com(env) -> np.ndarray:
    sc = env.unwrapped.spacecraft
    out = np.zeros(13)
    mass_properties(sc.p, sc.ip, sc.x, out)
    return out[1:4].copy()


def _baselines_throttles(env, action: np.ndarray) -> np.ndarray:
    """What agents.baselines.mrp computes for the torque action * scale about the current CoM."""
    m = env.unwrapped.model
    thrusters = [m.spacecraft_config.thrusters[k] for k in m.agent_thr]
    W = rcs_torque_matrix(thrusters, _com(env))
    return allocate(W, np.clip(action.astype(float), -1, 1) * m.rcs_torque_scale, propellant_rates(thrusters))


@pytest.mark.parametrize(("fraction", "scale"), [(0.55, [79.2, 79.2, 35.2]), (1.0, [144.0, 144.0, 64.0])])
def test_the_torque_action_is_a_share_of_the_couples_pure_torque_authority(fraction: float, scale: list) -> None:
    """kick_stage's couples: pitch and yaw two 40 N thrusters 3.6 m apart along b3 (144 N m), roll two at
    +-0.8 m (64 N m)."""
    env = gym.make(V1, rcs_torque_fraction=fraction)
    assert env.action_space.shape == (3,)
    np.testing.assert_allclose(env.unwrapped.model.rcs_torque_scale, scale, rtol=1e-12)
    env.close()


@pytest.mark.parametrize("fraction", [0.0, 1.2, "half"])
def test_the_torque_fraction_must_be_a_share(fraction) -> None:
    with pytest.raises(ValueError, match=r"task.rcs_torque_fraction: must (lie in \(0, 1\]|be a number)"):
        gym.make(V1, rcs_torque_fraction=fraction)


@pytest.mark.parametrize(("v0_id", "v1_id", "v1_kwargs"),
                         [(V0, V1, {}), (PITCH_V0, PITCH_V1, {"rcs_zero_force": False})])
def test_v1_steps_as_v0_with_the_baselines_allocation_of_its_torque_bit_for_bit(v0_id: str, v1_id: str,
                                                                                 v1_kwargs: dict) -> None:
    """Same seed, same draws: v1 commanded torques, v0 the throttles agents.baselines.mrp allocates for
    them. Both run the same compiled allocator on the same CoM, so the throttles and the states
    (propellant, slosh, attitude) are equal bit for bit over 60 steps (measured: 0 difference)."""
    rng = np.random.default_rng(5)
    one, zero = gym.make(v1_id, **v1_kwargs), gym.make(v0_id)
    one.reset(seed=21)
    zero.reset(seed=21)
    a, b = one.unwrapped.spacecraft, zero.unwrapped.spacecraft
    np.testing.assert_array_equal(a.x, b.x)
    agent = one.unwrapped.model.agent_thr
    for _ in range(60):
        action = rng.uniform(-1.2, 1.2, 3).astype(np.float32)  # beyond the box too: clipped first
        throttles = _baselines_throttles(one, action)
        one.step(action)
        zero.step(zero.unwrapped.model.thruster_actions(throttles))  # float64: no rounding of the throttles
        np.testing.assert_array_equal(a.u[U_THROTTLE + agent], throttles)
        np.testing.assert_array_equal(a.x, b.x)
    used_1, used_0 = one.unwrapped._out[0]["propellant_used_kg"], zero.unwrapped._out[0]["propellant_used_kg"]
    assert used_1 > 0.1 and used_1 == used_0


def test_a_torque_inside_the_envelope_is_delivered_exactly_about_the_centre_of_mass() -> None:
    env = gym.make(V1)
    env.reset(seed=3)
    m = env.unwrapped.model
    thrusters = [m.spacecraft_config.thrusters[k] for k in m.agent_thr]
    action = np.array([0.4, -0.3, 0.5], dtype=np.float32)
    W = rcs_torque_matrix(thrusters, _com(env))
    env.step(action)
    u = env.unwrapped.spacecraft.u[U_THROTTLE + m.agent_thr]
    np.testing.assert_allclose(W @ u, action.astype(float) * m.rcs_torque_scale, rtol=0, atol=1e-9)


def test_the_vector_env_allocates_as_the_single_env() -> None:
    envs = gym.make_vec(V1, num_envs=3)
    envs.reset(seed=[4, 5, 6])
    singles = [gym.make(V1) for _ in range(3)]
    for s, seed in zip(singles, (4, 5, 6), strict=True):
        s.reset(seed=seed)
    rng = np.random.default_rng(0)
    for _ in range(5):
        actions = rng.uniform(-1, 1, (3, 3)).astype(np.float32)
        obs, *_ = envs.step(actions)
        for i, s in enumerate(singles):
            o, *_ = s.step(actions[i])
            np.testing.assert_array_equal(obs[i], o)
    np.testing.assert_array_equal(envs.U[:, U_THROTTLE:], np.array([s.unwrapped.spacecraft.u[U_THROTTLE:]
                                                                    for s in singles]))


def test_thrusters_without_a_pure_torque_about_every_axis_are_refused() -> None:
    with pytest.raises(ValueError, match=r"task.thrusters: action_mode 'rcs_torque' needs thrusters that give a "
                                         r"pure torque about every body axis"):
        gym.make(V1, thrusters="rcs_tz_*")


@pytest.mark.parametrize(("v0_id", "v1_id", "fraction", "zero_force"),
                         [(V0, V1, 0.55, False), (PITCH_V0, PITCH_V1, 140.0 / 144.0, True)])
def test_v1_task_is_v0s_but_for_the_action_mode(v0_id: str, v1_id: str, fraction: float, zero_force: bool) -> None:
    import dataclasses

    v0, v1 = gym.make(v0_id).unwrapped.task, gym.make(v1_id).unwrapped.task
    changed = {f.name for f in dataclasses.fields(v0) if getattr(v0, f.name) != getattr(v1, f.name)}
    assert changed == {"name", "action_mode", "rcs_torque_fraction"} | ({"rcs_zero_force"} if zero_force else set())
    assert v1.action_mode == "rcs_torque"
    assert v1.rcs_torque_fraction == pytest.approx(fraction, rel=1e-15)


def test_pitch_program_v1s_torque_limit_is_the_baselines_and_the_baseline_flies_both_versions_alike() -> None:
    """PitchProgram-v1's action 1 is the 140 N m torque limit of mrp_pd_ff@pitch_slosh's gain search on
    the pitch and yaw couples (roll 140 / 144 of 64 N m), and that baseline, which allocates its own
    torque on v0, flies the same programme on v1 through the env's allocation of a torque alone (not
    bit for bit: v0's actions are its float32 throttles, v1's its float32 torque / scale; measured after
    150 steps, half the burn through two rate changes: 3.9e-8 relative at most over the state, 1.4e-7
    over the metrics; asserted with a margin of 7-25x)."""
    v0, v1 = gym.make(PITCH_V0), gym.make(PITCH_V1, rcs_zero_force=False)
    np.testing.assert_allclose(v1.unwrapped.model.rcs_torque_scale, [140.0, 140.0, 64.0 * 140.0 / 144.0], rtol=1e-12)
    out0, out1 = fly_both("baseline:mrp_pd_ff@pitch_slosh", v0, v1, steps=150, rtol=1e-6)
    assert out0["propellant_used_kg"] > 0.1
    for key in ("propellant_used_kg", "delta_v_achieved", "delta_v_loss", "attitude_error_deg"):
        assert out1[key] == pytest.approx(out0[key], rel=1e-6), key


def fly_both(baseline: str, older, newer, steps: int, rtol: float) -> tuple:
    """Fly the baseline on both versions from the same seed for ``steps``; their states agree to rtol
    (atol 1e-7); the two episodes' outputs."""
    from agents.policies.factory import load_policy

    for env in (older, newer):
        policy = load_policy(baseline)
        obs, _ = env.reset(seed=8)
        policy.reset(env.unwrapped)
        for _ in range(steps):
            obs, *_ = env.step(policy.act(obs, env.unwrapped))
    np.testing.assert_allclose(older.unwrapped.spacecraft.x, newer.unwrapped.spacecraft.x, rtol=rtol, atol=1e-7)
    return older.unwrapped._out[0], newer.unwrapped._out[0]


def test_burn_v2_is_burn_v1_with_the_torque_allocated_and_the_baseline_flies_both_alike() -> None:
    """Burn-v2's task is v1's but for the action mode; its action 1 is the geo sat's whole pure-torque
    authority (18 N m per axis), and the classical baseline, which allocates its own torque on v1,
    flies the same burn on v2 through the env's allocation. Not bit for bit: the actions are float32,
    v1's the baseline's throttles and v2's its torque / 18 N m, and the closed loop carries their rounding
    (measured after 100 steps: 3.3e-6 relative at most over the state, 2.7e-8 absolute)."""
    import dataclasses

    v1, v2 = gym.make("SloshGym/Burn-v1"), gym.make("SloshGym/Burn-v2")
    t1, t2 = v1.unwrapped.task, v2.unwrapped.task
    # (rcs_torque_fraction is 1 by default: the root task's, unused by v1's action mode)
    assert {f.name for f in dataclasses.fields(t1) if getattr(t1, f.name) != getattr(t2, f.name)} == {
        "name", "action_mode"}
    assert v2.action_space.shape == (3,)
    np.testing.assert_allclose(v2.unwrapped.model.rcs_torque_scale, [18.0, 18.0, 18.0], rtol=1e-12)
    out1, out2 = fly_both("baseline:mrp_pd_ff@burn_slosh", v1, v2, steps=100, rtol=1e-5)
    for key in ("propellant_used_kg", "delta_v_achieved", "delta_v_loss", "attitude_error_deg"):
        assert out2[key] == pytest.approx(out1[key], rel=1e-5), key


def _net_force_and_torque(env, r_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The agent thrusters' net force [N] and torque about r_c [N m], in B, as throttled."""
    m = env.unwrapped.model
    thrusters = [m.spacecraft_config.thrusters[k] for k in m.agent_thr]
    u = env.unwrapped.spacecraft.u[U_THROTTLE + m.agent_thr]
    return rcs_force_matrix(thrusters) @ u, rcs_torque_matrix(thrusters, r_c) @ u


def test_zero_force_allocation_fires_couples_only_and_pays_for_them_in_propellant() -> None:
    """PitchProgram-v1 allocates with rcs_zero_force: the torque is met exactly and the net RCS force is
    zero (round-off), where the allocation of a torque alone pushes sideways; couples cost more throttle."""
    rng = np.random.default_rng(2)
    couples, alone = gym.make(PITCH_V1), gym.make(PITCH_V1, rcs_zero_force=False)
    assert couples.unwrapped.task.rcs_zero_force and not alone.unwrapped.task.rcs_zero_force
    couples.reset(seed=4)
    alone.reset(seed=4)
    forces, throttles = {id(couples): [], id(alone): []}, {id(couples): [], id(alone): []}
    for _ in range(20):
        action = rng.uniform(-0.5, 0.5, 3).astype(np.float32)
        wanted = action.astype(float) * couples.unwrapped.model.rcs_torque_scale
        alone.unwrapped.spacecraft.x[:] = couples.unwrapped.spacecraft.x  # the same state: the same CoM
        for env in (couples, alone):
            r_c = _com(env)  # the CoM the step allocates about
            env.step(action)
            force, torque = _net_force_and_torque(env, r_c)
            np.testing.assert_allclose(torque, wanted, rtol=0, atol=1e-9)
            forces[id(env)].append(np.linalg.norm(force))
            throttles[id(env)].append(env.unwrapped.spacecraft.u[U_THROTTLE + env.unwrapped.model.agent_thr].sum())
    assert max(forces[id(couples)]) < 1e-9  # [N]
    assert max(forces[id(alone)]) > 5.0  # single thrusters: a side force
    more = np.array(throttles[id(couples)]) - np.array(throttles[id(alone)])
    assert more.min() >= -1e-9 and more.max() > 0.01


def test_zero_force_allocation_needs_the_rcs_torque_action_mode() -> None:
    with pytest.raises(ValueError, match=r"task.rcs_zero_force: allocates the rcs_torque action: needs action_mode "
                                         r"'rcs_torque' \(got 'thrusters'\)"):
        gym.make(PITCH_V0, rcs_zero_force=True)


@pytest.mark.parametrize("zero_force", [False, True])
def test_allocate_rcs_stays_inside_the_scratch_its_size_function_states(zero_force: bool) -> None:
    """The compiled allocation of one step writes into s[:rcs_work_size(ip)] and nowhere past it (a
    guard of NaNs after it is left untouched), and its throttles do not depend on what the scratch
    held before (zeros or garbage give the same)."""
    from slosh_gym.envs.actuation import allocate_rcs, rcs_work_size

    env = gym.make(PITCH_V1, rcs_zero_force=zero_force)
    env.reset(seed=6)
    m, sc = env.unwrapped.model, env.unwrapped.spacecraft
    a = np.zeros(m.constants[0]["a_rcs_torque_B"] + 3)
    a[m.constants[0]["a_rcs_torque_B"]:] = [0.7, -0.4, 0.9]
    size = rcs_work_size(sc.ip)
    throttles = []
    for fill in (0.0, 1e30):
        s = np.full(size + 64, np.nan)
        s[:size] = fill
        u = sc.u.copy()
        assert allocate_rcs(sc.p, sc.ip, sc.x, u, a, m.agent_thr, m.constants, s) == 0
        assert np.isnan(s[size:]).all()
        throttles.append(u[U_THROTTLE + m.agent_thr])
    assert throttles[0].max() > 0.1
    np.testing.assert_array_equal(throttles[0], throttles[1])
