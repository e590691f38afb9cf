"""The record of a translated Basilisk scenario and what its builders share (``basilisk``,
``builders``): the install hint, the lazy import of Basilisk, the translation options and the
small conversions (column vectors, frames, the tank axis)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from slosh_gym.config import SpacecraftConfig

INSTALL_HINT = "pip install 'slosh-gym[validate]'"

def basilisk_available() -> bool:
    """True when Basilisk can be imported."""
    try:
        import Basilisk  # noqa: F401
    except ImportError:
        return False
    return True


def require_basilisk():
    """Import Basilisk or raise an ImportError that says how to install it."""
    try:
        import Basilisk
        from Basilisk.simulation import fuelTank, spacecraft, sphericalPendulum  # noqa: F401
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "Basilisk (PyPI package 'bsk' 2.12.x) is needed for the validation against the reference "
            f"implementation; install it with: {INSTALL_HINT}"
        ) from exc
    return Basilisk


def col(v: Iterable[float]) -> list[list[float]]:
    return [[float(c)] for c in v]


def frame_with_z(k3: np.ndarray) -> np.ndarray:
    """A right-handed DCM [TB] (rows: T axes in B) whose third row is the unit vector k3."""
    k3 = np.asarray(k3, float) / np.linalg.norm(k3)
    helper = np.eye(3)[int(np.argmin(np.abs(k3)))]
    e1 = np.cross(helper, k3)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(k3, e1)
    return np.array([e1, e2, k3])


def tank_axis_k3(model: str, axis: Sequence[float]) -> np.ndarray:
    """The model axis k3 in B (slosh_gym's convention: emptying k3 runs outlet -> pole, the
    config's ``axis`` centre -> outlet)."""
    a = np.asarray(axis, float)
    return -a if model == "emptying" else a


@dataclass
class BasiliskOptions:
    """Translation choices. ``thruster_jet_terms``: None follows ``depletion`` (Basilisk's
    ``THRSimConfig.updateOnly = depletion == 'update_only'``); False/True force the thrusters'
    jet-damping and Coriolis force terms off/on independently of the tanks.
    ``stop_thrust_when_empty``: command the thrusters of an empty tank off (slosh_gym's rule).
    ``damping_fixed_in_body``: after each pendulum-frame reset, rewrite Basilisk's D in the new
    P0 components so that the physical damping matrix stays fixed in B as in slosh_gym (Basilisk
    itself keeps the P0 components, i.e. turns D with the frame); a diagnostic that isolates
    that one difference."""

    thruster_jet_terms: bool | None = None
    stop_thrust_when_empty: bool = True
    damping_fixed_in_body: bool = False


@dataclass
class BuildInputs:
    """What the builders translate besides the config: constant thruster throttles and wheel
    motor torques from t = 0, the run's duration and the translation options."""

    throttle: np.ndarray
    wheel_torque: Sequence[float] | None
    duration: float
    options: BasiliskOptions


@dataclass
class BasiliskModel:
    """The Basilisk objects of one translated scenario (keep references: SWIG objects)."""

    sim: Any
    sc: Any
    dt: float
    cfg: SpacecraftConfig
    pendulums: list[Any] = field(default_factory=list)
    tanks: list[Any] = field(default_factory=list)
    tank_models: list[Any] = field(default_factory=list)
    spring_masses: list[Any] = field(default_factory=list)
    wheels: Any = None  # the ReactionWheelStateEffector, if any
    thruster_sets: dict[int, Any] = field(default_factory=dict)  # tank index -> effector
    command_msgs: dict[int, Any] = field(default_factory=dict)
    keep: list[Any] = field(default_factory=list)
    task: str = "dynTask"
    # (rank, module) of every model the builders put in the task: run by rank, before the spacecraft
    task_models: list[tuple[int, Any]] = field(default_factory=list)

    def state(self, name: str) -> np.ndarray:
        return np.array(self.sc.dynManager.getStateObject(name).getState(), dtype=float).ravel()

    def set_state(self, name: str, value: Sequence[float]) -> None:
        self.sc.dynManager.getStateObject(name).setState(col(np.atleast_1d(value)))

    def state_deriv(self, name: str) -> np.ndarray:
        return np.array(self.sc.dynManager.getStateObject(name).getStateDeriv(), dtype=float).ravel()

    def prop(self, name: str) -> np.ndarray:
        return np.array(self.sc.dynManager.getPropertyReference(name), dtype=float)
