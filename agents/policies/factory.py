"""Policies from spec strings (``load_policy``) and the env a spec was trained on (``resolve_env``).

``load_policy(spec)`` builds one from a string:

- ``"baseline:mrp_pd"`` / ``"baseline:mrp_pd_thrusters"`` (optional ``@gains.yaml``): a
  classical baseline (``agents.baselines``);
- a model folder (a run's ``best/``), a ``.zip`` saved by the sb3 engine with its
  ``vecnormalize*.pkl`` beside it, or the name of a shipped model (``pointing_ppo``, ``burn_ppo``:
  ``slosh_gym/models/``): ``agents.policies.sb3``;
- a model folder of the rllib engine (``rl_module/`` inside, ``agents.policies.rllib``);
- ``"random"``, ``"zero"``: uniform random actions, the action that commands nothing
  (``agents.policies.reference``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from agents.baselines.registry import baseline_from_spec
from agents.policies.interface import Policy
from agents.policies.reference import RandomPolicy, ZeroPolicy
from agents.policies.rllib import RLlibPolicy, is_rllib_model
from agents.policies.sb3 import SB3Policy, run_config_of
from slosh_gym.resources import model_path


def load_policy(spec: str, env_id: str | None = None) -> Policy:
    """A policy from a spec string (see the module docstring)."""
    if spec.startswith("baseline:"):
        return baseline_from_spec(spec)
    if spec == "random":
        return RandomPolicy()
    if spec == "zero":
        return ZeroPolicy()
    if is_rllib_model(spec):
        return RLlibPolicy.load(spec)
    return SB3Policy.load(spec, name=Path(spec).stem if Path(spec).suffix == ".zip" else Path(spec).name)


def model_env(spec: str) -> tuple[str, dict[str, Any]] | None:
    """(env_id, env_kwargs) from a PPO model's config.yaml, if there is one."""
    if spec.startswith("baseline:") or spec == "random":
        return None
    found = run_config_of(model_path(spec))
    if found is None:
        return None
    cfg_path, raw = found
    env_id, env_kwargs = raw.get("env_id", "SloshGym/Pointing-v0"), raw.get("env_kwargs") or {}
    if not isinstance(env_id, str) or not isinstance(env_kwargs, dict):
        raise ValueError(f"{cfg_path}: env_id must be a string and env_kwargs a mapping")
    return env_id, env_kwargs


def resolve_env(specs: list[str], env_id: str | None = None,
                env_kwargs: dict[str, Any] | None = None) -> tuple[str, dict[str, Any]]:
    """The env to run ``specs`` on: ``env_id`` or the first PPO model's training env (else
    Pointing-v0), and ``env_kwargs`` or that model's training kwargs when the model was trained on
    that env id (e.g. ``observe_slosh`` for an asymmetric critic's privileged entry)."""
    found = next((e for e in (model_env(s) for s in specs) if e), None)
    if env_id is None:
        env_id = found[0] if found else "SloshGym/Pointing-v0"
    if env_kwargs is None:
        env_kwargs = found[1] if found and found[0] == env_id else {}
    return env_id, env_kwargs
