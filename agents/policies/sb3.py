"""Policies of models trained by the sb3 engine (``agents.runs.algorithms``: PPO, RecurrentPPO,
SAC, TD3): ``SB3Policy`` and the files of a model (its zip, its VecNormalize statistics, its run's
``config.yaml``).
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.baselines.registry import baseline_from_spec
from agents.policies.expected_command import command, command_floor, resolve
from agents.policies.interface import Policy
from agents.runs.residual import RESIDUAL_BOUND, check_gate, gate_gain, observation_layout

# how a deterministic action is made: the expected physical command, the clipped mean, or the
# expected command unless the env echoes throttles in its observation (agents.policies.expected_command.resolve)
DETERMINISTIC_ACTIONS = ("auto", "expected", "mean")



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
    algorithm: str = "ppo"
    residual: str | None = None  # the residual's baseline spec
    residual_gate_deg: float | None = None  # its authority gate (agents.runs.residual)
    deterministic_action: str = "mean"  # the run config's; mean for a config.yaml that predates the key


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
    from agents.runs.envs import make_batch
    from agents.runs.run_config import load_run_config

    found = run_config_of(model_path)
    if found is None:
        return None
    cfg_path, raw = found
    cfg = load_run_config(cfg_path)
    deterministic_action = raw.get("deterministic_action", "mean")
    env = make_batch(cfg["env_id"], 1, cfg["env_kwargs"])
    mode = env.task.action_mode
    env.close()
    return TrainedFor(cfg["env_id"], cfg["env_kwargs"], mode, cfg["normalize"]["obs"], cfg["action_repeat"],
                      cfg["observation_history"], cfg_path, cfg["algorithm"], cfg["residual"]["baseline"],
                      cfg["residual"]["gate_deg"], deterministic_action)


def load_model(zip_path: Path, algorithm: str = "ppo", **kwargs: Any) -> Any:
    """The saved model of ``algorithm`` (``agents.runs.algorithms``) with a ``ValueError`` naming the
    file when it is not a loadable model."""
    from agents.runs.algorithms import ALGORITHMS

    return ALGORITHMS[algorithm].load(zip_path, **kwargs)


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


class SB3Policy(Policy):
    """A stable-baselines3 model (PPO, RecurrentPPO, SAC, TD3: ``agents.runs.algorithms``) plus its
    VecNormalize statistics; deterministic actions unless ``deterministic=False`` (then samples,
    clipped to [-1, 1]).

    The deterministic action commands the policy's expected physical command, the mean over its
    action distribution of what the env makes of a clipped sample (``agents.policies.expected_command``;
    the env's ``command_floor`` says which components are throttles that only open above 0);
    ``deterministic_action="mean"`` gives the distribution's centre clipped to [-1, 1] instead
    (biased wherever the distribution reaches a bound); ``"auto"`` (the default) the expected
    command, except on an env that observes its previous action with throttle components, where the
    expected throttle would be echoed back outside what training saw (then the centre). A
    ``residual`` baseline's action is added to every step's command (``agents.training.residual``),
    the learned one scaled by the authority gate with ``residual_gate_deg`` (``agents.runs.residual``).

    ``observation_history`` k > 1: the model's input is the observations of the last k decisions
    (``model_input``). ``trained`` (read by ``load`` from the run's config.yaml, with
    ``action_repeat``, ``observation_history``, the algorithm and the residual) lets ``check_env``
    refuse an env of another id or action mode; the spaces are always checked."""

    def __init__(self, model: Any, vecnormalize: Any = None, name: str = "ppo", deterministic: bool = True,
                 action_repeat: int = 1, trained: TrainedFor | None = None, observation_history: int = 1,
                 deterministic_action: str = "auto", algorithm: str = "ppo", residual: Policy | None = None,
                 residual_gate_deg: float | None = None) -> None:
        from agents.runs.algorithms import algorithm as algorithm_entry

        if deterministic_action not in DETERMINISTIC_ACTIONS:
            raise ValueError(f"deterministic_action: must be one of {list(DETERMINISTIC_ACTIONS)} "
                             f"(got {deterministic_action!r})")
        self.model = model
        self.algorithm = algorithm_entry(algorithm)
        self.residual = residual
        if residual_gate_deg is not None and residual is None:
            raise ValueError(f"residual_gate_deg: gates a residual policy's action; there is no residual baseline "
                             f"(got residual_gate_deg={residual_gate_deg!r}, residual=None)")
        self.residual_gate_deg = residual_gate_deg
        self.deterministic_action = deterministic_action
        self.vecnormalize = vecnormalize
        self.name = name
        self.deterministic = deterministic
        self.action_repeat = int(action_repeat)
        self.observation_history = int(observation_history)
        self.trained = trained
        self.last_input: np.ndarray | None = None  # the model's input at the latest decision (not normalised)
        self._decision: Any = None  # the held decision (agents.runs.algorithms.Decision)
        self._count = 0
        self._history: Any = None  # SB3 StackedObservations of the current episodes
        self._state: dict[str, Any] = {}  # a recurrent policy's LSTM state

    def reset(self, env: Any = None) -> None:
        """Start of episodes: the next act() decides afresh (action_repeat > 1 holds decisions
        for action_repeat calls, counted from here; all sub-envs are assumed in phase), the
        observation history and a recurrent policy's state start again from zeros."""
        self._decision = None
        self._count = 0
        self._history = None
        self._state = {}
        if self.residual is not None and env is not None:
            self.residual.reset(env)

    @classmethod
    def load(cls, path: str | Path, name: str | None = None, deterministic: bool = True,
             deterministic_action: str | None = None) -> SB3Policy:
        """From a model folder (``model.zip`` + ``vecnormalize.pkl``) or a ``.zip`` path (its
        statistics: ``vecnormalize.pkl`` beside it, or the checkpoint's
        ``*_vecnormalize_<steps>_steps.pkl``); the algorithm, residual and deterministic action
        (unless given) from the run's config.yaml (PPO, none and ``auto`` without one; ``mean``
        for a config.yaml that predates the key). ``ValueError`` naming the file for a model or
        statistics file that cannot be read, an invalid run config, or statistics missing
        although the run config says the observations were normalised."""
        import torch

        torch.set_num_threads(1)
        zip_path, stats_path = resolve_model_files(path)
        trained = trained_for(zip_path)
        algorithm = trained.algorithm if trained else "ppo"
        model = load_model(zip_path, algorithm)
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
        residual = baseline_from_spec(trained.residual) if trained is not None and trained.residual else None
        if deterministic_action is None:
            deterministic_action = trained.deterministic_action if trained is not None else "auto"
        return cls(model, stats, name=name or algorithm, deterministic=deterministic,
                   action_repeat=trained.action_repeat if trained else 1, trained=trained,
                   observation_history=trained.observation_history if trained else 1,
                   deterministic_action=deterministic_action, algorithm=algorithm, residual=residual,
                   residual_gate_deg=trained.residual_gate_deg if residual is not None and trained else None)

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

    def action_space_for(self, env_space: Any) -> Any:
        """The model's action space for an env with ``env_space``: that space, or with a residual
        its bounds times ``RESIDUAL_BOUND``."""
        if self.residual is None:
            return env_space
        from gymnasium import spaces

        return spaces.Box(RESIDUAL_BOUND * env_space.low, RESIDUAL_BOUND * env_space.high, env_space.shape,
                          env_space.dtype)

    def check_env(self, env: Any, env_id: str) -> None:
        """``ValueError`` unless ``env`` has the spaces, id and action mode the model was trained with."""
        problems = []
        obs_space, act_space = env.single_observation_space, env.single_action_space
        if not _same_box(self.model.observation_space, self.input_space(obs_space)):
            stacked = f" x observation_history {self.observation_history}" if self.observation_history > 1 else ""
            kwargs = f" with env_kwargs {self.trained.env_kwargs}" if self.trained is not None else ""
            problems.append(f"observation space {_space_text(obs_space)}{stacked} (trained on "
                            f"{_space_text(self.model.observation_space)}{kwargs})")
        if not _same_box(self.model.action_space, self.action_space_for(act_space)):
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
        if self.residual is not None:
            self.residual.check_env(env, env_id)
        if self.residual_gate_deg is not None:
            check_gate(observation_layout(env), self.residual_gate_deg)

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        return _normalize_obs(self.vecnormalize, np.asarray(obs, dtype=np.float32))

    def decide(self, model_input: np.ndarray) -> Any:
        """The model's decision (``agents.runs.algorithms.Decision``, batched) for a (not normalised)
        model input, batched or single."""
        from agents.runs.algorithms import decide

        batch = self.normalize(np.atleast_2d(model_input))
        return decide(self.algorithm, self.model, batch, self.deterministic, self._state)

    def deterministic_mode(self, env: Any) -> str:
        """``expected`` or ``mean``: this policy's ``deterministic_action`` for ``env`` (``auto``
        resolved by ``agents.policies.expected_command.resolve``)."""
        return resolve(self.deterministic_action, env, self.model.action_space.shape[0])

    def command(self, decision: Any, floor: np.ndarray, mode: str, offset: np.ndarray | float = 0.0,
                gain: np.ndarray | None = None) -> np.ndarray:
        """The env action (batched, float32) of a decision (``agents.policies.expected_command.command``;
        ``mode`` from ``deterministic_mode``; ``gain``: a gated residual's, per row)."""
        return command(decision, offset, floor, expected=mode == "expected", gain=gain, bound=RESIDUAL_BOUND)

    def act(self, obs: np.ndarray, env: Any = None) -> np.ndarray:
        rows = np.atleast_2d(obs).shape[0]
        if self._decision is None or self._count % self.action_repeat == 0 or self._decision.mean.shape[0] != rows:
            self.last_input = self.model_input(obs)
            self._decision = self.decide(self.last_input)
        self._count += 1
        offset = 0.0 if self.residual is None else np.atleast_2d(self.residual.act(obs, env))
        floor = command_floor(env, self.model.action_space.shape[0])
        gain = None
        if self.residual_gate_deg is not None:
            gain = gate_gain(obs, observation_layout(env), self.residual_gate_deg)
        action = self.command(self._decision, floor, self.deterministic_mode(env), offset, gain)
        return action if np.ndim(obs) == 2 else action[0]


PPOPolicy = SB3Policy  # the name of earlier releases, when PPO was the only algorithm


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
