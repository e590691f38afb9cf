"""One policy interface for PPO models and classical baselines.

A policy maps a batch of observations to a batch of actions::

    action = policy.act(obs, env)     # obs: (n, obs_dim) float32; action: (n, act_dim) in [-1, 1]

``env`` is the native vector env (``slosh_gym.envs.vector.SloshVectorEnv``) the observations
came from, or a single env (then ``obs`` has shape (obs_dim,) and one action comes back).
PPO policies only use ``obs``; baselines may read the env's configuration (``env.task``,
``env.model``) and, if they say so, its true state.

``load_policy(spec)`` builds one from a string:

- ``"baseline:mrp_pd"`` / ``"baseline:mrp_pd_thrusters"`` (optional ``@gains.yaml``): the MRP
  PD baseline (``agents.baselines``);
- a model folder (a run's ``best/``), a ``.zip`` saved by ``agents.train`` with its
  ``vecnormalize*.pkl`` beside it, or the name of a shipped model (``pointing_ppo``, ``burn_ppo``:
  ``slosh_gym/models/``);
- a model folder of the rllib engine (``rl_module/`` inside, ``agents.rllib_policy``).
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


class Policy:
    """Base class: ``act(obs, env) -> action``; ``reset(env)`` at the start of a batch of episodes;
    ``check_env(env, env_id)`` before the first episode (raises ``ValueError`` if the policy
    cannot drive that env)."""

    name = "policy"

    def reset(self, env: Any) -> None:  # noqa: B027 - optional hook
        pass

    def check_env(self, env: Any, env_id: str) -> None:  # noqa: B027 - optional hook
        pass

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        raise NotImplementedError


class RandomPolicy(Policy):
    """Uniform random actions in the action space (a reference point for returns)."""

    name = "random"

    def __init__(self, seed: int = 0) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        space = env.single_action_space if hasattr(env, "single_action_space") else env.action_space
        shape = (obs.shape[0], *space.shape) if obs.ndim == 2 else space.shape
        return self.rng.uniform(-1.0, 1.0, shape).astype(np.float32)


def _normalize_obs(stats: Any, obs: np.ndarray) -> np.ndarray:
    """VecNormalize's observation normalisation (training=False) from its saved statistics."""
    if stats is None or not getattr(stats, "norm_obs", False):
        return obs
    rms = stats.obs_rms
    return np.clip((obs - rms.mean) / np.sqrt(rms.var + stats.epsilon), -stats.clip_obs, stats.clip_obs).astype(
        np.float32)


@dataclass(frozen=True)
class TrainedFor:
    """What a PPO model was trained on, read from its run's ``config.yaml``."""

    env_id: str
    env_kwargs: dict[str, Any]
    action_mode: str
    normalize_obs: bool
    action_repeat: int
    observation_history: int
    config_path: Path


def run_config_of(model_path: Path) -> tuple[Path, dict[str, Any]] | None:
    """(path, content) of the ``config.yaml`` of the run a model file belongs to (beside it, or in
    the folder above: ``best/``, ``final/``, ``checkpoints/``), or None."""
    from slosh_gym.yaml_loader import load_file

    folder = model_path if model_path.is_dir() else model_path.parent
    for cfg_path in (folder / "config.yaml", folder.parent / "config.yaml"):
        if cfg_path.is_file():
            return cfg_path, load_file(cfg_path, "model config")
    return None


def trained_for(model_path: Path) -> TrainedFor | None:
    """The training setup of a model (None without a run config); ``ValueError`` naming the
    config file if it is not a valid run config."""
    from agents.rollout import make_batch
    from agents.run_config import load_run_config

    found = run_config_of(model_path)
    if found is None:
        return None
    cfg_path, raw = found
    cfg = load_run_config(cfg_path)
    env = make_batch(cfg["env_id"], 1, cfg["env_kwargs"])
    mode = env.task.action_mode
    env.close()
    return TrainedFor(cfg["env_id"], cfg["env_kwargs"], mode, cfg["normalize"]["obs"], cfg["action_repeat"],
                      cfg["observation_history"], cfg_path)


def load_model(zip_path: Path, **kwargs: Any) -> Any:
    """``PPO.load`` with a ``ValueError`` naming the file when it is not a loadable model."""
    from stable_baselines3 import PPO

    try:
        return PPO.load(str(zip_path), device="cpu", **kwargs)
    except ValueError as exc:
        if "spaces do not match" in str(exc):  # SB3's check of the env given to load()
            raise ValueError(f"{zip_path}: {exc}") from None
        raise ValueError(f"{zip_path}: not a loadable stable-baselines3 model ({exc})") from None
    except Exception as exc:  # a cut-off or foreign zip: AssertionError, BadZipFile, KeyError, EOFError, ...
        raise ValueError(f"{zip_path}: not a loadable stable-baselines3 model ({type(exc).__name__}: {exc})") from None


def load_stats(pkl_path: Path) -> Any:
    """VecNormalize statistics from a pickle, ``ValueError`` naming the file if it is cut off or not one."""
    try:
        with open(pkl_path, "rb") as f:
            stats = pickle.load(f)
    except Exception as exc:  # UnpicklingError, EOFError, ... of a cut-off or foreign file
        raise ValueError(f"{pkl_path}: not a loadable VecNormalize statistics file ({type(exc).__name__}: {exc})"
                         ) from None
    if not hasattr(stats, "obs_rms") or not hasattr(stats, "norm_obs"):
        raise ValueError(f"{pkl_path}: not VecNormalize statistics (got a {type(stats).__name__})")
    return stats


def _space_text(space: Any) -> str:
    return f"{type(space).__name__}{tuple(space.shape)}"


def _same_box(a: Any, b: Any) -> bool:
    return (type(a) is type(b) and a.shape == b.shape and np.array_equal(a.low, b.low)
            and np.array_equal(a.high, b.high))


class PPOPolicy(Policy):
    """A stable-baselines3 PPO model plus its VecNormalize statistics; deterministic actions
    (the mean of the Gaussian, clipped to [-1, 1]) unless ``deterministic=False``.

    ``observation_history`` k > 1: the model's input is the observations of the last k decisions
    (``model_input``). ``trained`` (read by ``load`` from the run's config.yaml, with
    ``action_repeat`` and ``observation_history``) lets ``check_env`` refuse an env of another id
    or action mode; the spaces are always checked."""

    def __init__(self, model: Any, vecnormalize: Any = None, name: str = "ppo", deterministic: bool = True,
                 action_repeat: int = 1, trained: TrainedFor | None = None, observation_history: int = 1) -> None:
        self.model = model
        self.vecnormalize = vecnormalize
        self.name = name
        self.deterministic = deterministic
        self.action_repeat = int(action_repeat)
        self.observation_history = int(observation_history)
        self.trained = trained
        self.last_input: np.ndarray | None = None  # the model's input at the latest decision (not normalised)
        self._held: np.ndarray | None = None
        self._count = 0
        self._history: Any = None  # SB3 StackedObservations of the current episodes

    def reset(self, env: Any = None) -> None:
        """Start of episodes: the next act() decides afresh (action_repeat > 1 holds actions
        for action_repeat calls, counted from here; all sub-envs are assumed in phase) and the
        observation history starts again from zeros."""
        self._held = None
        self._count = 0
        self._history = None

    @classmethod
    def load(cls, path: str | Path, name: str | None = None, deterministic: bool = True) -> PPOPolicy:
        """From a model folder (``model.zip`` + ``vecnormalize.pkl``) or a ``.zip`` path (its
        statistics: ``vecnormalize.pkl`` beside it, or the checkpoint's
        ``*_vecnormalize_<steps>_steps.pkl``). ``ValueError`` naming the file for a model or
        statistics file that cannot be read, an invalid run config, or statistics missing
        although the run config says the observations were normalised."""
        import torch

        torch.set_num_threads(1)
        zip_path, stats_path = resolve_model_files(path)
        trained = trained_for(zip_path)
        model = load_model(zip_path)
        stats = load_stats(stats_path) if stats_path is not None else None
        if trained is not None and trained.normalize_obs and stats is None:
            raise ValueError(f"{zip_path}: its run config {trained.config_path} says the observations were "
                             f"normalised (normalize.obs: true), but there is no vecnormalize.pkl (or checkpoint "
                             f"statistics) beside the model; without it the policy would see unnormalised inputs")
        if stats is not None and getattr(stats, "norm_obs", False):
            n_stats, n_model = np.shape(stats.obs_rms.mean), model.observation_space.shape
            if tuple(n_stats) != tuple(n_model):
                raise ValueError(f"{stats_path}: statistics for observations of shape {tuple(n_stats)}, the model "
                                 f"{zip_path} takes {tuple(n_model)}")
        return cls(model, stats, name=name or "ppo", deterministic=deterministic,
                   action_repeat=trained.action_repeat if trained else 1, trained=trained,
                   observation_history=trained.observation_history if trained else 1)

    def input_space(self, observation_space: Any) -> Any:
        """The space of the model's input for an env with ``observation_space``: that space, or
        VecFrameStack's stacked space of ``observation_history`` of its observations."""
        from stable_baselines3.common.vec_env.stacked_observations import StackedObservations

        if self.observation_history == 1:
            return observation_space
        return StackedObservations(1, self.observation_history, observation_space).stacked_observation_space

    def model_input(self, obs: np.ndarray) -> np.ndarray:
        """The model's (not normalised) input for a decision on ``obs``: ``obs`` itself, or with
        ``observation_history`` k the observations of the last k decisions since ``reset()``
        concatenated oldest first, zeros before the first, as VecFrameStack builds it in training.
        Call once per decision."""
        from gymnasium import spaces
        from stable_baselines3.common.vec_env.stacked_observations import StackedObservations

        obs = np.asarray(obs, dtype=np.float32)
        if self.observation_history == 1:
            return obs
        batch = obs.reshape(-1, obs.shape[-1])
        if self._history is None or self._history.stacked_obs.shape[0] != batch.shape[0]:
            space = spaces.Box(-np.inf, np.inf, (obs.shape[-1],), np.float32)
            self._history = StackedObservations(batch.shape[0], self.observation_history, space)
            stacked = self._history.reset(batch)
        else:
            stacked = self._history.update(batch, np.zeros(batch.shape[0], dtype=bool), [{} for _ in batch])[0]
        return stacked.reshape(*obs.shape[:-1], -1).copy()

    def check_env(self, env: Any, env_id: str) -> None:
        """``ValueError`` unless ``env`` has the spaces, id and action mode the model was trained with."""
        problems = []
        obs_space, act_space = env.single_observation_space, env.single_action_space
        if not _same_box(self.model.observation_space, self.input_space(obs_space)):
            stacked = f" x observation_history {self.observation_history}" if self.observation_history > 1 else ""
            kwargs = f" with env_kwargs {self.trained.env_kwargs}" if self.trained is not None else ""
            problems.append(f"observation space {_space_text(obs_space)}{stacked} (trained on "
                            f"{_space_text(self.model.observation_space)}{kwargs})")
        if not _same_box(self.model.action_space, act_space):
            problems.append(f"action space {_space_text(act_space)} (trained on "
                            f"{_space_text(self.model.action_space)})")
        if self.trained is not None:
            if env_id != self.trained.env_id:
                problems.append(f"env id {env_id!r} (trained on {self.trained.env_id!r})")
            if env.task.action_mode != self.trained.action_mode:
                problems.append(f"action_mode {env.task.action_mode!r} (trained with {self.trained.action_mode!r})")
        if problems:
            source = f" ({self.trained.config_path})" if self.trained else ""
            raise ValueError(f"policy {self.name!r}{source} does not fit the env: " + "; ".join(problems))

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        return _normalize_obs(self.vecnormalize, np.asarray(obs, dtype=np.float32))

    def act(self, obs: np.ndarray, env: Any = None) -> np.ndarray:
        if self._held is None or self._count % self.action_repeat == 0 or self._held.shape[:-1] != obs.shape[:-1]:
            self.last_input = self.model_input(obs)
            action, _ = self.model.predict(self.normalize(self.last_input), deterministic=self.deterministic)
            self._held = np.clip(action, -1.0, 1.0)
        self._count += 1
        return self._held.copy()


def resolve_model_files(path: str | Path) -> tuple[Path, Path | None]:
    """(model zip, VecNormalize pickle or None) of a model folder or zip, or of a shipped
    model's name; ``ValueError`` naming the path if there is no model."""
    from slosh_gym.resources import model_path

    p = model_path(path)
    if p.is_dir():
        for name in ("model.zip", "best_model.zip", "final_model.zip"):
            if (p / name).exists():
                p = p / name
                break
        else:
            raise ValueError(f"{path}: no model.zip, best_model.zip or final_model.zip in this folder")
    if p.suffix != ".zip":
        p = p.with_suffix(".zip")
    if not p.is_file():
        from slosh_gym.resources import shipped_models

        if not Path(path).suffix and len(Path(path).parts) == 1:  # meant as a shipped model's name?
            raise ValueError(f"{path}: no such model folder or file, nor a shipped model (shipped: "
                             f"{', '.join(shipped_models())})")
        raise ValueError(f"{p}: no such model file")
    candidates = [p.with_name(p.stem + "_vecnormalize.pkl"), p.parent / "vecnormalize.pkl"]
    if "_steps" in p.stem:  # CheckpointCallback naming: <prefix>_<n>_steps.zip, <prefix>_vecnormalize_<n>_steps.pkl
        prefix, steps = p.stem.rsplit("_", 2)[0], p.stem.rsplit("_", 2)[1]
        candidates.insert(0, p.with_name(f"{prefix}_vecnormalize_{steps}_steps.pkl"))
    stats = next((c for c in candidates if c.exists()), None)
    return p, stats


def load_policy(spec: str, env_id: str | None = None) -> Policy:
    """A policy from a spec string (see the module docstring)."""
    if spec.startswith("baseline:"):
        from agents.baselines import make_baseline

        name, _, gains = spec[len("baseline:"):].partition("@")
        return make_baseline(name, gains or None)
    if spec == "random":
        return RandomPolicy()
    from agents.rllib_policy import RLlibPolicy, is_rllib_model

    if is_rllib_model(spec):
        return RLlibPolicy.load(spec)
    return PPOPolicy.load(spec, name=Path(spec).stem if Path(spec).suffix == ".zip" else Path(spec).name)
