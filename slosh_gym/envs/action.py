"""Action layouts: each action mode declares its action once, as a table of entries.

An entry has a name (one of ``records.ACTUATIONS``), a size, the physical command of each
component, ``command = scale * (clip(a, floor, 1) + shift)`` in ``unit``, and the inputs of u
it drives, offsets the layout gives (``layout.u_of``), never arithmetic on the registry's order.
The table gives the action space (every component in [-1, 1], the kernels' clip), each
component's command floor (``agents.policies.expected_command``), the offsets and input slots the
compiled kernels map the action with, and access by name::

    table = env.unwrapped.model.action
    table.read(action, "torque_B")                    # that entry of one action (or of each row of a batch)
    table.write(action, "throttles", table.action_of("throttles", 0.0))  # every throttle closed
    table.command(action, "wheel_torques")            # N m

``torque_B``'s scale is the nominal max torque (``task.randomization.torque_scale`` draws each
episode's). An ``allocated`` entry is a body torque the env allocates to the thrusters whose
throttles it lists (``rcs_torque``). The modes name their entries in ``task.ACTION_MODES``: a new
action mode is its row there; a new kind of entry is its builder in ``ENTRIES``, its name in
``records.ACTUATIONS`` and its mapping in ``actuation.apply_action``.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from slosh_gym.allocation import torque_envelope
from slosh_gym.config import SpacecraftConfig
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.equations import mass_properties
from slosh_gym.dynamics.registry import REACTION_WHEEL, THRUSTER
from slosh_gym.envs import records
from slosh_gym.envs.entry_table import entry_offsets
from slosh_gym.envs.task import ACTION_MODES, MAX_ACTION, MAX_RCS_THRUSTERS, MAX_WHEELS, TaskConfig

LOW, HIGH = -1.0, 1.0  # every component's bounds (the kernels clip the action to them)


@dataclass(frozen=True)
class Entry:
    """One row of an action table."""

    name: str  # one of records.ACTUATIONS
    size: int
    scale: tuple[float, ...]  # per component: command = scale * (clip(a, floor, 1) + shift)
    unit: str  # of the command
    inputs: tuple[int, ...]  # offsets in u it drives: one per component, or (allocated) the thrusters' throttles
    meaning: str
    floor: float = LOW  # below it the command no longer changes
    shift: float = 0.0
    allocated: bool = False  # a body torque the env allocates to the throttles ``inputs``


@dataclass(frozen=True)
class Vehicle:
    """What an entry is built from: the task, its spacecraft (config and nominal arrays) and the
    thrusters the agent commands (indices into ``spacecraft.thrusters``)."""

    task: TaskConfig
    spacecraft: SpacecraftConfig
    ip: np.ndarray
    p0: np.ndarray
    x0: np.ndarray
    agent: tuple[int, ...]


def torque_entry(v: Vehicle) -> Entry:
    return Entry("torque_B", 3, (float(v.task.max_torque),) * 3, "N m", tuple(L.U_TORQUE_B + i for i in range(3)),
                 "external torque L_B about each body axis / max_torque")


def throttle_mapping(thruster_action: str) -> tuple[float, float, float]:
    """(scale, floor, shift) of a throttle: max(a, 0) (``thruster_action: positive``) or (a + 1) / 2
    (``affine``), the kernels' ``throttle``."""
    return (1.0, 0.0, 0.0) if thruster_action == "positive" else (0.5, LOW, 1.0)


def throttle_entry(v: Vehicle) -> Entry:
    scale, floor, shift = throttle_mapping(v.task.thruster_action)
    inputs = L.input_offsets(v.ip, THRUSTER)[list(v.agent)]
    return Entry("throttles", len(v.agent), (scale,) * len(v.agent), "1 (full throttle)", tuple(inputs.tolist()),
                 "per agent thruster (task.thrusters): its throttle in [0, 1]", floor=floor, shift=shift)


def wheel_entry(v: Vehicle) -> Entry:
    wheels = v.spacecraft.reaction_wheels
    if not 0 < len(wheels) <= MAX_WHEELS:
        raise ValueError(f"task.action_mode: 'wheels' needs 1 to {MAX_WHEELS} reaction wheels on "
                         f"{v.spacecraft.name!r} (it has {len(wheels)})")
    return Entry("wheel_torques", len(wheels), tuple(float(w.max_torque) for w in wheels), "N m",
                 tuple(L.input_offsets(v.ip, REACTION_WHEEL).tolist()),
                 "per reaction wheel: motor torque command / its max torque")


def rcs_torque_entry(v: Vehicle) -> Entry:
    """A body torque allocated to the agent's thrusters; action 1 per axis is rcs_torque_fraction of the
    RCS's pure-torque authority about the nominal centre of mass (``allocation.torque_envelope``, the
    smaller sense)."""
    if len(v.agent) > MAX_RCS_THRUSTERS:
        raise ValueError(f"task.thrusters: action_mode 'rcs_torque' allocates to at most {MAX_RCS_THRUSTERS} "
                         f"thrusters (matched {len(v.agent)})")
    mp = np.zeros(13)
    mass_properties(v.p0, v.ip, v.x0, mp)
    envelope = torque_envelope([v.spacecraft.thrusters[k] for k in v.agent], mp[1:4], pure=True)
    scale = v.task.rcs_torque_fraction * np.abs(envelope).min(axis=1)
    if not (scale > 0.0).all():
        raise ValueError(f"task.thrusters: action_mode 'rcs_torque' needs thrusters that give a pure torque "
                         f"about every body axis (their envelope: {scale.tolist()} N m)")
    inputs = L.input_offsets(v.ip, THRUSTER)[list(v.agent)]
    return Entry("rcs_torque_B", 3, tuple(scale.tolist()), "N m", tuple(inputs.tolist()),
                 "body torque about each axis / its scale, allocated to the agent's thrusters", allocated=True)


ENTRIES: dict[str, Callable[[Vehicle], Entry]] = {
    "torque_B": torque_entry,
    "throttles": throttle_entry,
    "wheel_torques": wheel_entry,
    "rcs_torque_B": rcs_torque_entry,
}
THRUSTER_ENTRIES = ("throttles", "rcs_torque_B")  # the entries that command the agent's thrusters


def agent_thrusters(task: TaskConfig, spacecraft: SpacecraftConfig, engine: int) -> tuple[int, ...]:
    """Indices of the thrusters the agent commands: those ``task.thrusters`` matches when the
    mode's action commands thrusters, else none (``engine``: the burn engine's index, or -1)."""
    if not set(ACTION_MODES[task.action_mode]) & set(THRUSTER_ENTRIES):
        return ()
    names = [t.name for t in spacecraft.thrusters]
    agent = tuple(k for k, n in enumerate(names) if fnmatch.fnmatchcase(n, task.thrusters))
    if not agent:
        raise ValueError(f"task.thrusters: must match a thruster of {spacecraft.name!r} {names} "
                         f"(got {task.thrusters!r})")
    if engine in agent:
        raise ValueError(f"task.thrusters: must not match the burn engine {names[engine]!r} "
                         f"(got {task.thrusters!r})")
    return agent


class ActionLayout:
    """The action of a task: its entries in order, their offsets, the inputs they drive and its Box."""

    def __init__(self, entries: Sequence[Entry]) -> None:
        self.names, self.offsets, self.size = entry_offsets("action", entries, records.ACTUATIONS, "actuations")
        for e in entries:
            if len(e.scale) != e.size or (not e.allocated and len(e.inputs) != e.size):
                raise ValueError(f"action: entry {e.name!r} needs a scale per component and, unless allocated, "
                                 f"an input per component (size {e.size}: {len(e.scale)} scales, "
                                 f"{len(e.inputs)} inputs)")
        self.entries = tuple(entries)
        if self.size > MAX_ACTION:
            raise ValueError(f"task.thrusters: the action would have {self.size} components "
                             f"({', '.join(f'{e.name} {e.size}' for e in self.entries)}), at most {MAX_ACTION}")
        self._by_name = {e.name: e for e in self.entries}
        self.floor = np.concatenate([np.full(e.size, e.floor) for e in self.entries] or [np.zeros(0)])
        # the input each component drives (-1: an allocated entry's, which the allocator spreads over its inputs)
        self.inputs = np.concatenate([np.full(e.size, -1) if e.allocated else np.array(e.inputs)
                                      for e in self.entries] or [np.zeros(0)]).astype(np.int64)
        self.space = spaces.Box(LOW, HIGH, (self.size,), np.float32)

    def entry(self, name: str) -> Entry:
        if name not in self._by_name:
            raise ValueError(f"name: the action has no entry {name!r}; entries: {list(self.names)}")
        return self._by_name[name]

    def slice(self, name: str) -> slice:
        """Where entry ``name`` sits in the action."""
        size = self.entry(name).size
        return slice(self.offsets[name], self.offsets[name] + size)

    def read(self, action: np.ndarray, name: str) -> np.ndarray:
        """Entry ``name`` of one action (or of each row of a batch), in action units (a copy)."""
        return np.array(action)[..., self.slice(name)]

    def write(self, action: np.ndarray, name: str, values: np.ndarray | float) -> None:
        """Set entry ``name`` of one action (or of each row of a batch) to ``values`` (action units)."""
        action[..., self.slice(name)] = values

    def command(self, action: np.ndarray, name: str) -> np.ndarray:
        """The physical command (in the entry's unit) of entry ``name`` of an action or batch."""
        e = self.entry(name)
        return np.asarray(e.scale) * (np.clip(self.read(action, name).astype(float), e.floor, HIGH) + e.shift)

    def action_of(self, name: str, command: np.ndarray | float) -> np.ndarray:
        """The components of entry ``name`` that give the physical ``command`` (the inverse of
        ``command`` inside the bounds; not clipped)."""
        e = self.entry(name)
        return np.asarray(command, dtype=float) / np.asarray(e.scale) - e.shift

    @property
    def thruster_inputs(self) -> np.ndarray:
        """Offsets in u of the throttles of the agent's thrusters (the entries that command them)."""
        inputs = [i for e in self.entries if e.name in THRUSTER_ENTRIES for i in e.inputs]
        return np.array(inputs, dtype=np.int64)

    def write_constants(self, tc: np.ndarray) -> None:
        """Set the kernels' action constants: the offsets ``tc["a_<entry>"]`` (-1 for entries not in
        the action), the entries' sizes, the input each component drives and the agent's throttles."""
        for name in records.ACTUATIONS:
            tc[f"a_{name}"] = self.offsets.get(name, -1)
        tc["n_thr_action"] = self._by_name["throttles"].size if "throttles" in self.names else 0
        tc["n_wheels"] = self._by_name["wheel_torques"].size if "wheel_torques" in self.names else 0
        tc["action_u"][0, :self.size] = self.inputs
        thrusters = self.thruster_inputs
        tc["agent_u"][0, :len(thrusters)] = thrusters
        if "wheel_torques" in self.names:
            tc["wheel_torque_max"][0, :tc["n_wheels"][0]] = self._by_name["wheel_torques"].scale
        if "rcs_torque_B" in self.names:
            tc["rcs_scale"] = self._by_name["rcs_torque_B"].scale


def action_layout(vehicle: Vehicle) -> ActionLayout:
    """The action table of the task's action mode."""
    return ActionLayout([ENTRIES[name](vehicle) for name in ACTION_MODES[vehicle.task.action_mode]])
