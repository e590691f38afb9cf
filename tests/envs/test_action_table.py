"""The action table (slosh_gym.envs.action) is the contract between an action and the physics
inputs: every env's action space is its table, every component drives the input of the effector
instance it names (whatever the registry's order of the inputs), and agents build actions by
entry name."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import slosh_gym
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.registry import EFFECTORS, REACTION_WHEEL, THRUSTER
from slosh_gym.envs import actuation, core, records
from slosh_gym.envs.action import ENTRIES, ActionLayout, Entry
from slosh_gym.envs.task import ACTION_MODES, MAX_ACTION
from slosh_gym.spacecraft import build_arrays

WHEELS = {"spacecraft": "geo_sat_2000kg_wheels", "action_mode": "wheels"}
# one env of every action mode (the Pointing task; its default thrusters pattern matches the RCS)
MODE_CASES = {
    "torque": ("SloshGym/Pointing-v0", {}),
    "thrusters": ("SloshGym/Pointing-v0", {"action_mode": "thrusters"}),
    "both": ("SloshGym/Pointing-v0", {"action_mode": "both", "thruster_action": "positive"}),
    "wheels": ("SloshGym/Pointing-v0", WHEELS),
    "rcs_torque": ("SloshGym/ThrustSteering-v1", {}),
}


def _off(table: ActionLayout) -> np.ndarray:
    """The action that commands nothing: zero torques and wheel torques, every throttle closed."""
    action = np.zeros(table.size)
    if "throttles" in table.names:
        table.write(action, "throttles", table.action_of("throttles", 0.0))
    return action


def _inputs(env: Any, action: np.ndarray) -> np.ndarray:
    """The inputs u the env's compiled action mapping (and, rcs_torque, its allocation) writes for
    ``action`` from zero inputs at the env's current state."""
    base = env.unwrapped
    m, sc = base.model, base.spacecraft
    u, a, ep = np.zeros_like(sc.u), base._a.copy(), base._ep.copy()
    assert actuation.apply_action(np.asarray(action, dtype=np.float64), a, u, ep[0], m.agent_thr, m.constants)
    work = np.empty(actuation.rcs_work_size(sc.ip))
    assert actuation.allocate_rcs(sc.p, sc.ip, sc.x, u, a, m.agent_thr, m.constants, work) == 0
    return u


def test_every_action_mode_and_actuation_has_its_declaration_and_its_case_here() -> None:
    assert set(ENTRIES) == set(records.ACTUATIONS)
    assert {name for names in ACTION_MODES.values() for name in names} == set(records.ACTUATIONS)
    assert set(MODE_CASES) == set(ACTION_MODES)


@pytest.mark.parametrize("env_id", list(slosh_gym.ENVIRONMENTS))
def test_every_registered_envs_action_space_is_its_table(env_id: str) -> None:
    env = gym.make(env_id)
    m = env.unwrapped.model
    table = m.action
    assert table.names == ACTION_MODES[m.task.action_mode]
    assert table.size == sum(e.size for e in table.entries) == m.n_action
    assert env.action_space == table.space == gym.spaces.Box(-1.0, 1.0, (table.size,), np.float32)
    np.testing.assert_array_equal(m.command_floor, table.floor)
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    assert venv.single_action_space == table.space
    env.close()
    venv.close()


@pytest.mark.parametrize("mode", list(MODE_CASES))
def test_each_component_drives_the_input_of_the_effector_it_names(mode: str) -> None:
    """Component k at full command, the rest off: exactly one input moves, the one the layout gives
    the effector instance (its table row's u offset, which the equations of motion read), by the
    entry's physical command."""
    env_id, kwargs = MODE_CASES[mode]
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    base = env.unwrapped
    m, table, ip = base.model, base.model.action, base.model.ip
    expected_slot = {"torque_B": [L.U_TORQUE_B + i for i in range(3)],
                     "throttles": L.table(ip, THRUSTER)[m.agent_thr, L.ROW_U].tolist(),
                     "wheel_torques": L.table(ip, REACTION_WHEEL)[:, L.ROW_U].tolist()}
    full = {"torque_B": base._ep[0]["torque_max"], "throttles": np.ones(len(m.agent_thr)),
            "wheel_torques": [w.max_torque for w in m.spacecraft_config.reaction_wheels]}
    off = _off(table)
    u_off = _inputs(env, off)
    moved_any = 0
    for e in table.entries:
        if e.allocated:
            continue
        for k in range(e.size):
            action = off.copy()
            action[table.offsets[e.name] + k] = 1.0
            moved = np.flatnonzero(_inputs(env, action) != u_off)
            assert moved.tolist() == [expected_slot[e.name][k]] == [table.inputs[table.offsets[e.name] + k]]
            assert _inputs(env, action)[moved[0]] == pytest.approx(full[e.name][k], rel=1e-15)
            moved_any += 1
    assert moved_any == sum(e.size for e in table.entries if not e.allocated)
    env.close()


def test_an_allocated_torque_drives_only_the_agents_throttles() -> None:
    """rcs_torque: a unit torque about each axis opens some of the agent's thrusters and writes no
    torque input."""
    env = gym.make("SloshGym/ThrustSteering-v1")
    env.reset(seed=0)
    m = env.unwrapped.model
    entry = m.action.entry("rcs_torque_B")
    assert entry.allocated and list(entry.inputs) == L.table(m.ip, THRUSTER)[m.agent_thr, L.ROW_U].tolist()
    np.testing.assert_array_equal(m.action.inputs, [-1, -1, -1])
    for i in range(3):
        for sense in (1.0, -1.0):
            action = np.zeros(3)
            action[i] = sense
            moved = set(np.flatnonzero(_inputs(env, action)).tolist())
            assert moved and moved <= set(entry.inputs)
    env.close()


def _reversed_inputs(cfg: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``build_arrays`` with the effectors' inputs in reverse order in u (wheels before thrusters,
    the last thruster first): a registry that orders the inputs otherwise. The equations read each
    instance's input at its row's offset, so the physics is the same."""
    ip, p, x = build_arrays(cfg)
    rows = [(t, j) for t, kind in enumerate(EFFECTORS) if kind.U_SIZE for j in range(len(L.table(ip, t)))]
    assert all(EFFECTORS[t].U_SIZE == 1 for t, _ in rows)
    slots = [int(L.table(ip, t)[j, L.ROW_U]) for t, j in rows]
    for (t, j), slot in zip(rows, reversed(slots), strict=True):
        L.table(ip, t)[j, L.ROW_U] = slot
    return ip, p, x


@pytest.mark.parametrize(("env_id", "kwargs"), [
    ("SloshGym/Pointing-v0", {"action_mode": "both"}),
    ("SloshGym/Pointing-v0", {**WHEELS, "desaturation": {"enabled": True, "start_fraction": 0.05,
                                                          "stop_fraction": 0.02}, "initial": {"max_rate_deg_s": 3.0}}),
    ("SloshGym/ThrustSteering-v1", {}),  # rcs_torque, and a burn engine
    ("SloshGym/Burn-v0", {}),
])
def test_an_other_order_of_the_inputs_in_u_changes_nothing_but_their_places(env_id: str, kwargs: dict,
                                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    """The same episode, bit for bit, when the layout puts the inputs elsewhere in u: every
    action, allocation, desaturation and burn input is written where the layout says, none where
    the registry's order would put it."""
    reference = gym.make(env_id, **kwargs).unwrapped
    monkeypatch.setattr(core, "build_arrays", _reversed_inputs)
    moved = gym.make(env_id, **kwargs).unwrapped
    a_u, b_u = reference.model.thruster_u, moved.model.thruster_u
    assert len(a_u) and not np.array_equal(a_u, b_u)  # the inputs did move
    # where each input of the reference sits in the moved env's u
    place = np.arange(reference.model.n_u)
    for t in (THRUSTER, REACTION_WHEEL):
        place[L.table(reference.model.ip, t)[:, L.ROW_U]] = L.table(moved.model.ip, t)[:, L.ROW_U]
    obs_a, _ = reference.reset(seed=4)
    obs_b, _ = moved.reset(seed=4)
    rng = np.random.default_rng(9)
    desaturated = False
    for _ in range(30):
        action = rng.uniform(-1.2, 1.2, reference.action_space.shape).astype(np.float32)
        obs_a, r_a, term_a, _, info_a = reference.step(action)
        obs_b, r_b, term_b, _, info_b = moved.step(action)
        np.testing.assert_array_equal(obs_b, obs_a)
        assert (r_b, term_b) == (r_a, term_a)
        np.testing.assert_array_equal(moved.spacecraft.u[place], reference.spacecraft.u)
        desaturated |= bool(info_a.get("desaturating", 0.0))
        if term_a:
            break
    assert desaturated or "desaturation" not in kwargs  # the desaturation's thrusters fired


def test_the_table_reads_writes_and_maps_entries_by_name() -> None:
    env = gym.make("SloshGym/Pointing-v0", action_mode="both", thruster_action="affine")
    table = env.unwrapped.model.action
    batch = np.zeros((2, table.size))
    table.write(batch, "throttles", table.action_of("throttles", [[0.0] * 12, [1.0] * 12]))
    table.write(batch, "torque_B", [0.5, -1.0, 0.25])
    np.testing.assert_array_equal(table.read(batch, "throttles"), [[-1.0] * 12, [1.0] * 12])  # affine: 2 u - 1
    np.testing.assert_array_equal(table.command(batch, "throttles"), [[0.0] * 12, [1.0] * 12])
    # the nominal max torque of the Pointing task: 2 N m
    np.testing.assert_array_equal(table.command(batch[0], "torque_B"), np.array([0.5, -1.0, 0.25]) * 2.0)
    np.testing.assert_array_equal(table.floor, [-1.0] * 15)
    with pytest.raises(ValueError, match=r"name: the action has no entry 'wheel_torques'; entries: \['torque_B'"):
        table.read(batch, "wheel_torques")
    positive = gym.make("SloshGym/Pointing-v0", action_mode="both", thruster_action="positive").unwrapped.model
    np.testing.assert_array_equal(positive.action.floor, [-1.0] * 3 + [0.0] * 12)
    np.testing.assert_array_equal(positive.action.command(np.full(15, -0.5), "throttles"), np.zeros(12))
    env.close()


def test_a_table_refuses_more_components_than_the_kernels_hold() -> None:
    big = MAX_ACTION + 1
    with pytest.raises(ValueError, match=f"task.thrusters: the action would have {big} components .* at most "
                                         f"{MAX_ACTION}"):
        ActionLayout([Entry("throttles", big, (1.0,) * big, "1", tuple(range(3, 3 + big)), "throttles")])
    with pytest.raises(ValueError, match=r"action: entries \['thrust_vector'\] are not actuations"):
        ActionLayout([Entry("thrust_vector", 1, (1.0,), "1", (3,), "?")])
