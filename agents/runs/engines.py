"""The training engines, one registry: what ``train``, ``sweep`` and the run-config check ask of an
engine, so that none of them branches on an engine's name.

| engine  | trains                                                    | residual | Ray actors per trial |
|---------|-----------------------------------------------------------|----------|----------------------|
| `sb3`   | every algorithm of ``agents.runs.algorithms`` in this process  | yes      | 0                    |
| `rllib` | PPO on Ray (``agents.training.rllib_engine``), env runner actors   | no       | ``rllib.num_env_runners`` |

A trainer is named ``"module:function"`` and imported when it runs, so the registry costs no
import of torch, stable-baselines3 or Ray. It is called as ``trainer(cfg, out, resume=...,
overwrite=..., verbose=..., **options)`` with the options it declares (``progress_bar``,
``address``) on a checked run config and a checked output folder.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class Engine:
    """A training engine: its trainer, its own run-config check, what it supports and costs."""

    name: str
    description: str
    trainer: str  # "module:function", see the module docstring
    options: tuple[str, ...]  # the trainer's keyword options beyond resume, overwrite, verbose
    checker: str | None  # "module:function"(cfg): ValueError naming the field it cannot honour
    residual: bool  # trains residual policies (``residual.baseline``)
    actors: Callable[[dict[str, Any]], int]  # Ray actors a sweep trial needs beside its own process

    def train(self, cfg: dict[str, Any], out: Path, *, resume: str | Path | None, overwrite: bool, verbose: int,
              **options: Any) -> Path:
        """Run the trainer with the options it takes (the others are not its concern)."""
        kwargs = {k: v for k, v in options.items() if k in self.options}
        return _resolve(self.trainer)(cfg, out, resume=resume, overwrite=overwrite, verbose=verbose, **kwargs)

    def check(self, cfg: dict[str, Any]) -> None:
        """The engine's own checks of a run config (the common ones are ``agents.runs.run_config``'s)."""
        if self.checker is not None:
            _resolve(self.checker)(cfg)


def _resolve(target: str) -> Callable[..., Any]:
    module, _, function = target.partition(":")
    return getattr(importlib.import_module(module), function)


ENGINES: dict[str, Engine] = {
    "sb3": Engine("sb3", "stable-baselines3 in this process, over the native vector env",
                  "agents.training.sb3_engine:train_sb3", ("progress_bar",), None, True, lambda cfg: 0),
    "rllib": Engine("rllib", "RLlib PPO on Ray, sampling in env runner actors (address: the cluster to join)",
                    "agents.training.rllib_engine:train_rllib", ("address",),
                    "agents.training.rllib_engine:check_rllib_config", False,
                    lambda cfg: int(cfg["rllib"]["num_env_runners"])),
}
