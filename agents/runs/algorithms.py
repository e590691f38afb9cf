"""The training algorithms, one registry: what ``train``, ``evaluate``, ``rollout``, ``sweep`` and
``export-onnx`` look up by the run config's ``algorithm`` and ``engine``.

Each entry says where its class lives, its hyperparameter section in the run config, how a
model is built from a checked config, and what its policy's action distribution is, so that a
deterministic action can command the distribution's expected physical command
(``agents.policies.expected_command``):

=================  ==============  ===========  ===================================================
algorithm          engine(s)       section      action distribution (deterministic action)
=================  ==============  ===========  ===================================================
``ppo``            sb3, rllib      ``ppo``      Gaussian (expected clipped command, closed form)
``recurrent_ppo``  sb3             ``ppo`` +    Gaussian after an LSTM (the same, the LSTM state
                                   ``lstm``     carried across decisions, reset at episode starts)
``sac``            sb3             ``sac``      tanh-squashed Gaussian (expected command by quadrature)
``td3``            sb3             ``td3``      deterministic actor (its output; the exploration
                                                noise is not the policy)
=================  ==============  ===========  ===================================================

Any of them can be residual (``residual.baseline``, ``agents.training.residual``): its action is added to a
classical baseline's before the env clips the sum.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

GAUSSIAN, SQUASHED, POINT = "gaussian", "squashed", "point"  # kinds of action distribution


@dataclass(frozen=True)
class Algorithm:
    """One entry of ``ALGORITHMS``."""

    name: str
    module: str  # where the class lives
    class_name: str
    section: str  # its hyperparameter section of the run config
    distribution: str  # GAUSSIAN, SQUASHED or POINT
    engines: tuple[str, ...]
    build: Callable[[dict[str, Any], Any, Path, int], Any]  # (cfg, venv, output folder, verbose) -> model
    recurrent: bool = False

    def model_class(self) -> type[Any]:
        try:
            return getattr(importlib.import_module(self.module), self.class_name)
        except ImportError as exc:
            extra = "train" if self.module.startswith(("stable_baselines3", "sb3_contrib")) else "ray"
            raise ImportError(f"algorithm {self.name!r} needs {self.module.split('.')[0]} ({exc}); install the "
                              f"'{extra}' extra: pip install 'slosh-gym[{extra}]'") from None

    def load(self, zip_path: Path, **kwargs: Any) -> Any:
        """The saved model (``ValueError`` naming the file when it is not one of this algorithm)."""
        cls = self.model_class()
        try:
            return cls.load(str(zip_path), device="cpu", **kwargs)
        except ValueError as exc:
            if "spaces do not match" in str(exc):  # SB3's check of the env given to load()
                raise ValueError(f"{zip_path}: {exc}") from None
            raise ValueError(f"{zip_path}: not a loadable stable-baselines3 model of {self.class_name} ({exc})"
                             ) from None
        except Exception as exc:  # a cut-off or foreign zip: AssertionError, BadZipFile, KeyError, EOFError, ...
            raise ValueError(f"{zip_path}: not a loadable stable-baselines3 model of {self.class_name} "
                             f"({type(exc).__name__}: {exc})") from None


def _activation(name: str) -> Any:
    import torch

    return {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[name]


def learning_rate(section: dict[str, Any]) -> Any:
    """A constant, or the linear decay to lr_final_fraction of it (SB3 progress_remaining 1 -> 0)."""
    lr0 = section["learning_rate"]
    if section.get("lr_schedule", "constant") == "constant":
        return lr0
    frac = section["lr_final_fraction"]

    def lr(progress_remaining: float) -> float:
        return lr0 * (frac + (1.0 - frac) * progress_remaining)
    return lr


def _ppo_kwargs(cfg: dict[str, Any], venv: Any, out: Path, verbose: int) -> dict[str, Any]:
    pp = cfg["ppo"]
    policy_kwargs: dict[str, Any] = {"net_arch": list(pp["net_arch"]), "activation_fn": _activation(pp["activation"]),
                                     "log_std_init": pp["log_std_init"]}
    if cfg["asymmetric_critic"]:
        from agents.runs.asymmetric import privileged_components

        layout = venv.get_attr("model")[0].observation
        policy_kwargs["privileged"] = privileged_components(layout, int(cfg["observation_history"]))
    return dict(learning_rate=learning_rate(pp), n_steps=pp["n_steps"], batch_size=pp["batch_size"],
                n_epochs=pp["n_epochs"], gamma=pp["gamma"], gae_lambda=pp["gae_lambda"], clip_range=pp["clip_range"],
                ent_coef=pp["ent_coef"], vf_coef=pp["vf_coef"], max_grad_norm=pp["max_grad_norm"],
                target_kl=pp["target_kl"], policy_kwargs=policy_kwargs, seed=cfg["seed"], device="cpu",
                verbose=verbose, tensorboard_log=str(out / "tb"))


def _build_ppo(cfg: dict[str, Any], venv: Any, out: Path, verbose: int) -> Any:
    from stable_baselines3 import PPO

    policy: Any = "MlpPolicy"
    if cfg["asymmetric_critic"]:
        from agents.runs.asymmetric import AsymmetricActorCriticPolicy

        policy = AsymmetricActorCriticPolicy
    return PPO(policy, venv, **_ppo_kwargs(cfg, venv, out, verbose))


def _build_recurrent_ppo(cfg: dict[str, Any], venv: Any, out: Path, verbose: int) -> Any:
    RecurrentPPO = ALGORITHMS["recurrent_ppo"].model_class()

    kwargs = _ppo_kwargs(cfg, venv, out, verbose)
    kwargs["policy_kwargs"].update(lstm_hidden_size=cfg["lstm"]["hidden_size"], n_lstm_layers=cfg["lstm"]["layers"])
    return RecurrentPPO("MlpLstmPolicy", venv, **kwargs)


def _off_policy_kwargs(cfg: dict[str, Any], section: dict[str, Any], out: Path, verbose: int) -> dict[str, Any]:
    return dict(learning_rate=learning_rate(section), buffer_size=section["buffer_size"],
                learning_starts=section["learning_starts"], batch_size=section["batch_size"], tau=section["tau"],
                gamma=section["gamma"], train_freq=section["train_freq"], gradient_steps=section["gradient_steps"],
                seed=cfg["seed"], device="cpu", verbose=verbose, tensorboard_log=str(out / "tb"))


def _build_sac(cfg: dict[str, Any], venv: Any, out: Path, verbose: int) -> Any:
    from stable_baselines3 import SAC

    s = cfg["sac"]
    return SAC("MlpPolicy", venv, ent_coef=s["ent_coef"], **_off_policy_kwargs(cfg, s, out, verbose),
               policy_kwargs={"net_arch": list(s["net_arch"]), "log_std_init": s["log_std_init"]})


def _build_td3(cfg: dict[str, Any], venv: Any, out: Path, verbose: int) -> Any:
    from stable_baselines3 import TD3
    from stable_baselines3.common.noise import NormalActionNoise

    t = cfg["td3"]
    n = venv.action_space.shape[0]
    noise = NormalActionNoise(np.zeros(n), t["action_noise_std"] * venv.action_space.high)
    return TD3("MlpPolicy", venv, action_noise=noise, policy_delay=t["policy_delay"],
               target_policy_noise=t["target_policy_noise"], target_noise_clip=t["target_noise_clip"],
               policy_kwargs={"net_arch": list(t["net_arch"])}, **_off_policy_kwargs(cfg, t, out, verbose))


ALGORITHMS: dict[str, Algorithm] = {a.name: a for a in (
    Algorithm("ppo", "stable_baselines3", "PPO", "ppo", GAUSSIAN, ("sb3", "rllib"), _build_ppo),
    Algorithm("recurrent_ppo", "sb3_contrib", "RecurrentPPO", "ppo", GAUSSIAN, ("sb3",), _build_recurrent_ppo,
              recurrent=True),
    Algorithm("sac", "stable_baselines3", "SAC", "sac", SQUASHED, ("sb3",), _build_sac),
    Algorithm("td3", "stable_baselines3", "TD3", "td3", POINT, ("sb3",), _build_td3),
)}


def algorithm(name: str) -> Algorithm:
    """The registry entry of ``name`` (``ValueError`` listing the known ones)."""
    if name not in ALGORITHMS:
        raise ValueError(f"algorithm: must be one of {sorted(ALGORITHMS)} (got {name!r})")
    return ALGORITHMS[name]


@dataclass
class Decision:
    """A policy's decision for a batch: its action distribution's parameters in action-space units
    (GAUSSIAN: a = mean + std eps; SQUASHED: a = high tanh(mean + std eps); POINT: a = mean), or a
    sampled action (``sample``, stochastic evaluation)."""

    kind: str
    mean: np.ndarray
    std: np.ndarray | None = None
    high: np.ndarray | None = None
    sample: np.ndarray | None = None


def decide(algo: Algorithm, model: Any, obs: np.ndarray, deterministic: bool, state: dict[str, Any]) -> Decision:
    """The decision of ``model`` for a batch of normalised observations (n, obs_dim); ``state``
    carries a recurrent policy's LSTM state between decisions (key ``episode_start``: bool (n,),
    True at each episode's first decision)."""
    import torch

    policy = model.policy
    with torch.no_grad():
        tensor, _ = policy.obs_to_tensor(obs)
        if algo.distribution == POINT:
            mean = policy.actor(tensor) * torch.as_tensor(model.action_space.high, dtype=torch.float32)
            return Decision(POINT, mean.numpy().astype(np.float64))
        if algo.distribution == SQUASHED:
            mean, log_std, _ = policy.actor.get_action_dist_params(tensor)
            high = np.asarray(model.action_space.high, dtype=np.float64)
            decision = Decision(SQUASHED, mean.numpy().astype(np.float64), np.exp(log_std.numpy().astype(np.float64)),
                                high)
            if not deterministic:
                decision.sample = high * torch.tanh(mean + log_std.exp() * torch.randn_like(mean)).numpy().astype(
                    np.float64)
            return decision
        if algo.recurrent:  # the LSTM state from zeros at the first decision of a batch of episodes
            lstm = state.get("lstm")
            if lstm is None or lstm[0].shape[1] != tensor.shape[0]:
                shape = (policy.lstm_actor.num_layers, tensor.shape[0], policy.lstm_actor.hidden_size)
                lstm = (torch.zeros(shape), torch.zeros(shape))
            starts = torch.as_tensor(state.get("episode_start", np.ones(tensor.shape[0])), dtype=torch.float32)
            dist, state["lstm"] = policy.get_distribution(tensor, lstm, starts)
            state["episode_start"] = np.zeros(tensor.shape[0])
        else:
            dist = policy.get_distribution(tensor)
        normal = dist.distribution
        decision = Decision(GAUSSIAN, normal.mean.numpy().astype(np.float64), normal.stddev.numpy().astype(np.float64))
        if not deterministic:
            decision.sample = normal.sample().numpy().astype(np.float64)
        return decision
