"""Reference policies without a model: uniform random actions and the action that commands nothing."""

from __future__ import annotations

from typing import Any

import numpy as np

from agents.policies.interface import Policy


class RandomPolicy(Policy):
    """Uniform random actions in the action space (a reference point for returns)."""

    name = "random"

    def __init__(self, seed: int = 0) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        space = env.single_action_space if hasattr(env, "single_action_space") else env.action_space
        shape = (obs.shape[0], *space.shape) if obs.ndim == 2 else space.shape
        return self.rng.uniform(-1.0, 1.0, shape).astype(np.float32)


class ZeroPolicy(Policy):
    """The action that commands nothing: zero torques and wheel torques, every throttle closed
    (the task's thruster mapping of 0); the engine of a thrust task still burns. The benchmark's
    score 0 (``agents.training.benchmark``)."""

    name = "zero"

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        table = getattr(env, "unwrapped", env).model.action
        action = np.zeros(table.size, dtype=np.float32)
        if "throttles" in table.names:
            table.write(action, "throttles", table.action_of("throttles", 0.0))
        return np.tile(action, (np.shape(obs)[0], 1)) if np.ndim(obs) == 2 else action
