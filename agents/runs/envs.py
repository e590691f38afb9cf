"""The native vector env of a run, a rollout or a check: ``make_batch`` (``gym.make_vec`` of a
slosh_gym env id, same-step autoreset), with errors that name the field at fault."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from gymnasium.vector import AutoresetMode

import slosh_gym  # noqa: F401  (registers the environments)
from slosh_gym.envs.vector import SloshVectorEnv


def make_batch(env_id: str, num_envs: int, env_kwargs: dict[str, Any] | None = None,
               where: str = "env_kwargs") -> SloshVectorEnv:
    """``gym.make_vec`` of a slosh_gym env; ``ValueError`` naming env_id, or ``where`` for a
    keyword the env does not take."""
    try:
        env = gym.make_vec(env_id, num_envs=num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **(env_kwargs or {}))
    except gym.error.Error as exc:
        raise ValueError(f"env_id: {exc}") from None
    except TypeError as exc:
        raise ValueError(f"{where}: {exc}") from None
    if not isinstance(env, SloshVectorEnv):
        raise ValueError(f"env_id: must name a slosh_gym environment (got {env_id!r})")
    return env


def task_model(env: Any) -> Any:
    """The task model (``slosh_gym.envs.core.TaskModel``) of a single env (wrapped or not), a native
    vector env or anything with a ``model``; None for ``None`` or an env without one."""
    return getattr(getattr(env, "unwrapped", env), "model", None) if env is not None else None
