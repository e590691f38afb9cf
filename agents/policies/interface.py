"""The policy interface: what evaluation, training and the ``slosh-gym`` command ask of a controller.

A policy maps a batch of observations to a batch of actions::

    action = policy.act(obs, env)     # obs: (n, obs_dim) float32; action: (n, act_dim) in [-1, 1]

``env`` is the native vector env (``slosh_gym.envs.vector.SloshVectorEnv``) the observations
came from, or a single env (then ``obs`` has shape (obs_dim,) and one action comes back).
Trained policies only use ``obs`` (and the env's ``command_floor``, and a residual's baseline what
that baseline reads); baselines may read the env's configuration (``env.task``,
``env.model``) and, if they say so, its true state.

``Policy`` is a protocol: the trained policies of this package subclass it for its default hooks,
the classical baselines (``agents.baselines.mrp``) match it without importing it.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np


class Policy(Protocol):
    """``act(obs, env) -> action``; ``reset(env)`` at the start of a batch of episodes;
    ``check_env(env, env_id)`` before the first episode (raises ``ValueError`` if the policy
    cannot drive that env)."""

    name: str

    def reset(self, env: Any) -> None:
        """Start of a batch of episodes on ``env`` (nothing to forget by default)."""
        return None

    def check_env(self, env: Any, env_id: str) -> None:
        """``ValueError`` if the policy cannot drive ``env`` of id ``env_id`` (by default it drives any)."""
        return None

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        """The action (batch) for the observation (batch) ``obs`` from ``env``."""
        ...
