"""Observation layouts: each task declares its observation once, as a table of entries.

An entry has a name (one of ``records.OBSERVABLES``), a size, bounds and a scale (physical
value = observation component * scale). The table gives the observation space (its Box),
the offsets the compiled kernels write each entry at, and the accessor that reads an entry
by name::

    layout = env.unwrapped.model.observation
    omega = layout.read(obs, "rate")          # rad/s, from one observation or a batch
    layout.slice("fuel"), layout.names        # where an entry sits, the entries in order

Entries marked ``privileged`` hold what a flight computer could not measure (the slosh
state); they are there only when the task asks for them (``observe_slosh``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from slosh_gym.config import SpacecraftConfig
from slosh_gym.envs import records
from slosh_gym.envs.entry_table import entry_offsets
from slosh_gym.envs.task import TaskConfig


@dataclass(frozen=True)
class Entry:
    """One row of an observation table."""

    name: str  # one of records.OBSERVABLES
    size: int
    low: float
    high: float
    scale: float | tuple[float, ...]  # physical value = observation * scale (one, or one per component)
    meaning: str
    privileged: bool = False


class ObservationLayout:
    """The observation of a task: its entries in order, their offsets and its Box."""

    def __init__(self, entries: Sequence[Entry]) -> None:
        self.names, self.offsets, self.size = entry_offsets("observation", entries, records.OBSERVABLES, "observable")
        self.entries = tuple(entries)
        self._scale = {e.name: np.broadcast_to(np.asarray(e.scale, dtype=float), (e.size,)) for e in self.entries}
        low = np.concatenate([np.full(e.size, e.low) for e in self.entries]).astype(np.float32)
        high = np.concatenate([np.full(e.size, e.high) for e in self.entries]).astype(np.float32)
        self.space = spaces.Box(low, high, dtype=np.float32)

    def slice(self, name: str) -> slice:
        """Where entry ``name`` sits in the observation."""
        if name not in self.offsets:
            raise ValueError(f"name: the observation has no entry {name!r}; entries: {list(self.names)}")
        return slice(self.offsets[name], self.offsets[name] + self._scale[name].shape[0])

    def read(self, obs: np.ndarray, name: str) -> np.ndarray:
        """Entry ``name`` of one observation (or of each row of a batch) in physical units."""
        return np.asarray(obs, dtype=float)[..., self.slice(name)] * self._scale[name]

    def write_offsets(self, tc: np.ndarray) -> None:
        """Set the kernels' offsets ``tc["o_<entry>"]``: -1 for entries the task does not observe."""
        for name in records.OBSERVABLES:
            tc[f"o_{name}"] = self.offsets.get(name, -1)


def rate_entry(task: TaskConfig) -> Entry:
    return Entry("rate", 3, -1.0, 1.0, math.radians(task.max_rate_deg_s), "omega_BN_B / max_rate, clipped [rad/s]")


def fuel_entry(n_tank: int) -> Entry:
    return Entry("fuel", n_tank, 0.0, 1.0, 1.0, "per tank: (its propellant + its slosh masses) / capacity")


def previous_action_entry(n_action: int) -> Entry:
    return Entry("previous_action", n_action, -1.0, 1.0, 1.0, "the clipped action of the last step (zeros at reset)")


def wheel_entries(spacecraft: SpacecraftConfig) -> tuple[Entry, ...]:
    """With reaction wheels: each wheel's speed relative to B / its max speed, clipped."""
    wheels = spacecraft.reaction_wheels
    if not wheels:
        return ()
    return (Entry("wheel_speeds", len(wheels), -1.0, 1.0, tuple(w.max_speed for w in wheels),
                  "per reaction wheel: speed relative to B [rad/s] / its max speed, clipped"),)


def slosh_entries(task: TaskConfig, n_pend: int) -> tuple[Entry, ...]:
    """Only with ``observe_slosh``: per pendulum, rod unit vector in B, then its rate [1/s] /
    slosh_rate (privileged)."""
    if not task.observe_slosh:
        return ()
    slosh_rate = math.radians(task.slosh_rate_scale_deg_s)
    scale = tuple(np.tile([1.0, 1.0, 1.0, slosh_rate, slosh_rate, slosh_rate], n_pend))
    return (Entry("slosh", 6 * n_pend, -1.0, 1.0, scale,
                  "per pendulum: rod direction in B, rod rate [1/s] / slosh_rate, clipped", privileged=True),)
