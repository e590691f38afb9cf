"""A policy trained by the rllib engine: its RLlib module (``rl_module/`` in a model folder).

``slosh-gym evaluate runs/x/best`` loads it like a PPO model folder; actions are deterministic:
the expected command of its Gaussian (mean and log std, RLlib's diagonal Gaussian inputs) within
the action bounds, as for ``PPOPolicy`` (``agents.policies.expected_command``). Loading needs the ``ray``
extra, not a running Ray.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from agents.policies.expected_command import command_floor, expected_clip
from agents.policies.interface import Policy

RLLIB_MODULE_DIR = "rl_module"


def is_rllib_model(path: str | Path) -> bool:
    """Whether ``path`` is a model folder written by the rllib engine."""
    return (Path(path) / RLLIB_MODULE_DIR).is_dir()


class RLlibPolicy(Policy):
    """An RLlib ``RLModule`` as a policy (``act(obs, env)``, batched or single observations)."""

    def __init__(self, module: Any, name: str = "rllib_ppo") -> None:
        self.module = module
        self.name = name

    @classmethod
    def load(cls, path: str | Path, name: str | None = None) -> RLlibPolicy:
        """From a model folder holding ``rl_module/`` (the engine's ``best/`` or ``final/``)."""
        from agents.runs.ray_cluster import import_ray

        import_ray()
        from ray.rllib.core.rl_module.rl_module import RLModule

        folder = Path(path) / RLLIB_MODULE_DIR
        if not folder.is_dir():
            raise FileNotFoundError(f"{path}: no {RLLIB_MODULE_DIR}/ in this folder (not an rllib engine model)")
        return cls(RLModule.from_checkpoint(str(folder.resolve())), name=name or Path(path).name)

    def act(self, obs: np.ndarray, env: Any = None) -> np.ndarray:
        import torch

        batch = np.atleast_2d(np.asarray(obs, dtype=np.float32))
        with torch.no_grad():
            out = self.module.forward_inference({"obs": torch.from_numpy(batch)})
            mean, log_std = torch.chunk(out["action_dist_inputs"], 2, dim=-1)
            floor = torch.as_tensor(command_floor(env, mean.shape[-1]), dtype=mean.dtype)
            action = expected_clip(mean, torch.exp(log_std), floor).numpy().astype(np.float32)
        return action if np.ndim(obs) == 2 else action[0]
