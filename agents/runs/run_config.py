"""The run config: defaults, the schema every value is checked against, and loading.

``load_run_config`` merges a YAML file (or dict) over ``DEFAULTS`` and the command-line
overrides, then checks every section and value (unknown keys are named, with the closest known
key for a near-miss) and builds the env once from ``env_id`` / ``env_kwargs`` (and
``eval.env_kwargs``), so that a bad config raises ``ValueError`` before a run writes anything.
The values come back as plain Python types (numpy scalars and whole floats such as ``1e6``
for counts are converted).
"""

from __future__ import annotations

import copy
import difflib
from collections.abc import Callable, Collection, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from agents.baselines.registry import baseline_from_spec
from agents.runs.algorithms import ALGORITHMS
from agents.runs.engines import ENGINES
from agents.runs.residual import GATE_ENTRY
from slosh_gym.checks import (
    check_bool,
    check_int,
    check_keys,
    check_list,
    check_name,
    check_non_negative,
    check_number,
    check_positive,
    check_text,
    field_error,
)
from slosh_gym.resources import read_config

if TYPE_CHECKING:
    from slosh_gym.envs.core import TaskModel

REPO = Path(__file__).resolve().parents[2]  # the source tree: agents/runs/ is two levels down

DEFAULTS: dict[str, Any] = {
    # sb3 (stable-baselines3, agents.training.sb3_engine) | rllib (RLlib PPO on Ray, agents.training.rllib_engine)
    "engine": "sb3",
    # ppo | recurrent_ppo | sac | td3 (agents.runs.algorithms; rllib: ppo); hyperparameters in its section below
    "algorithm": "ppo",
    # residual.baseline: a baseline spec (baseline:NAME[@GAINS]) whose action the learned one is added to
    # (agents.training.residual); null: the learned action alone. residual.gate_deg: the learned action scaled by
    # min(1, attitude error / gate_deg), full authority far from the target, none at it (agents.runs.residual);
    # null: no gate
    "residual": {"baseline": None, "gate_deg": None},
    # the deterministic action of evaluations: expected (the expected physical command of the action
    # distribution, agents.policies.expected_command) | mean (its centre, clipped) | auto (expected, unless the env
    # observes its previous action with throttle components: mean); a model whose config.yaml predates this
    # key is evaluated with mean, as it was when its figures were measured
    "deterministic_action": "auto",
    "env_id": "SloshGym/Pointing-v0",
    "env_kwargs": {},  # task=..., spacecraft=..., and task overrides, passed to gym.make_vec
    "num_envs": 32,
    "seed": 0,
    "total_timesteps": 1_000_000,
    "output_dir": "runs/pointing_ppo",
    "torch_threads": 1,
    # the policy decides every action_repeat env steps and holds its action in between
    # (agents.training.sb3_engine.ActionRepeat; PPOPolicy reads it back from the model's config.yaml)
    "action_repeat": 1,
    # the policy sees the observations of its last k decisions, oldest first (SB3 VecFrameStack in
    # training, zeros before the episode's first; PPOPolicy rebuilds the same stack at evaluation)
    "observation_history": 1,
    # the critic also sees the privileged observation entries (env_kwargs observe_slosh: true), the actor
    # does not (agents.runs.asymmetric.AsymmetricActorCriticPolicy)
    "asymmetric_critic": False,
    "normalize": {"obs": True, "reward": True, "clip_obs": 10.0, "clip_reward": 10.0},
    "ppo": {
        "learning_rate": 3.0e-4,
        "lr_schedule": "constant",  # constant | linear (decays to lr_final_fraction * learning_rate)
        "lr_final_fraction": 0.1,
        "n_steps": 256,
        "batch_size": 2048,
        "n_epochs": 5,
        "gamma": 0.995,
        "gae_lambda": 0.95,
        "clip_range": 0.2,
        "ent_coef": 0.0,
        "vf_coef": 0.5,
        "max_grad_norm": 0.5,
        "target_kl": None,
        "net_arch": [64, 64],
        "activation": "tanh",  # tanh | relu
        "log_std_init": -0.5,
    },
    # recurrent_ppo: the LSTM between the observation and the ppo section's net_arch (actor and critic each)
    "lstm": {"hidden_size": 64, "layers": 1},
    "sac": {"learning_rate": 3.0e-4, "lr_schedule": "constant", "lr_final_fraction": 0.1, "buffer_size": 1_000_000,
            "learning_starts": 10_000, "batch_size": 256, "tau": 0.005, "gamma": 0.995, "train_freq": 1,
            "gradient_steps": 1, "ent_coef": "auto", "net_arch": [256, 256], "log_std_init": -3.0},
    # action_noise_std: the Gaussian exploration noise, a fraction of the action bound
    "td3": {"learning_rate": 1.0e-3, "lr_schedule": "constant", "lr_final_fraction": 0.1, "buffer_size": 1_000_000,
            "learning_starts": 10_000, "batch_size": 256, "tau": 0.005, "gamma": 0.995, "train_freq": 1,
            "gradient_steps": 1, "policy_delay": 2, "target_policy_noise": 0.2, "target_noise_clip": 0.5,
            "action_noise_std": 0.1, "net_arch": [400, 300]},
    # extra training-only reward terms (agents.training.sb3_engine.ShapedReward); evaluation reports the env's
    # own metrics. precision_weight * exp(-error/error_scale_deg - rate/rate_scale_deg_s) per step, plus
    # progress_weight * (error before - error after the step) [rad] (potential-based; the env must observe
    # attitude_error or commanded_direction), minus delta_v_weight * (the delta-V lost to misalignment in the step)
    # [per m/s] (it sums to delta_v_weight * delta_v_loss * |delta-V| at the episode's end; tasks with a burn)
    "reward_shaping": {"precision_weight": 0.0, "error_scale_deg": 1.0, "rate_scale_deg_s": 0.05,
                       "progress_weight": 0.0, "delta_v_weight": 0.0},
    # freq 0: no periodic evaluation; env_kwargs None: the training's
    "eval": {"freq": 100_000, "episodes": 32, "seed": 5_000, "env_kwargs": None},
    "checkpoint_freq": 250_000,  # 0: no periodic checkpoints (final/ and the last checkpoint are still saved)
    # engine rllib: env runners (Ray actors, one native vector env of num_envs each; 0: sample in this process)
    "rllib": {"num_env_runners": 1},
}
OPTIONAL = {"name", "description"}  # free text, not required
LR_SCHEDULES = ("constant", "linear")
ACTIVATIONS = ("tanh", "relu")

Check = Callable[[str, Any], Any]


def _count(minimum: int) -> Check:
    return lambda path, value: check_int(path, value, minimum)


def _between(lo: float, hi: float, open_lo: bool = False) -> Check:
    def check(path: str, value: Any) -> float:
        value = check_number(path, value)
        if value > hi or value < lo or (open_lo and value == lo):
            raise field_error(path, f"must lie in {'(' if open_lo else '['}{lo}, {hi}]", value)
        return value
    return check


def _choice(options: Collection[str]) -> Check:
    """One of ``options`` (a registry's mapping is read when a config is checked)."""
    def check(path: str, value: Any) -> str:
        if not isinstance(value, str) or value not in options:
            raise field_error(path, f"must be one of {list(options)}", value)
        return value
    return check


def _mapping(path: str, value: Any) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise field_error(path, "must be a mapping", value)
    return copy.deepcopy(dict(value))


def _optional(check: Check) -> Check:
    return lambda path, value: None if value is None else check(path, value)


def _net_arch(path: str, value: Any) -> list[int]:
    return [check_int(f"{path}[{k}]", v, 1) for k, v in enumerate(check_list(path, value))]


def _ent_coef(path: str, value: Any) -> float | str:
    """SAC's entropy coefficient: a number >= 0, ``auto`` or ``auto_<initial value>`` (learned)."""
    if isinstance(value, str) and (value == "auto" or value.startswith("auto_")):
        if value != "auto":
            check_positive(path, _number_text(path, value[len("auto_"):], value))
        return value
    return check_non_negative(path, value)


def _number_text(path: str, text: str, value: Any) -> float:
    try:
        return float(text)
    except ValueError:
        raise field_error(path, "must be a number >= 0, 'auto' or 'auto_<initial value>'", value) from None


def _baseline_spec(path: str, value: Any) -> str:
    if not isinstance(value, str) or not value.startswith("baseline:"):
        raise field_error(path, "must be a baseline spec 'baseline:NAME[@GAINS]' or null", value)
    try:
        baseline_from_spec(value)
    except (ValueError, FileNotFoundError) as exc:
        raise ValueError(f"{path}: {exc}") from None
    return value


def _env_id(path: str, value: Any) -> str:
    import gymnasium as gym

    import slosh_gym  # noqa: F401  (registers the environments)

    known = sorted(k for k in gym.registry if k.startswith("SloshGym/"))
    if not isinstance(value, str) or value not in known:
        near = difflib.get_close_matches(str(value), known, 1)
        raise field_error(path, f"must be one of {known}" + (f" (did you mean {near[0]!r}?)" if near else ""), value)
    return value


def _off_policy(**extra: Check) -> dict[str, Any]:
    return {"learning_rate": check_positive, "lr_schedule": _choice(LR_SCHEDULES), "lr_final_fraction": _between(0, 1),
            "buffer_size": _count(1), "learning_starts": _count(0), "batch_size": _count(1),
            "tau": _between(0.0, 1.0, open_lo=True), "gamma": _between(0.0, 1.0, open_lo=True),
            "train_freq": _count(1), "gradient_steps": _count(1), "net_arch": _net_arch, **extra}


SCHEMA: dict[str, Any] = {
    "engine": _choice(ENGINES),
    "algorithm": _choice(ALGORITHMS),
    "residual": {"baseline": _optional(_baseline_spec), "gate_deg": _optional(check_positive)},
    "deterministic_action": _choice(("auto", "expected", "mean")),
    "lstm": {"hidden_size": _count(1), "layers": _count(1)},
    "sac": _off_policy(ent_coef=_ent_coef, log_std_init=check_number),
    "td3": _off_policy(policy_delay=_count(1), target_policy_noise=check_non_negative,
                       target_noise_clip=check_non_negative, action_noise_std=check_non_negative),
    "env_id": _env_id,
    "env_kwargs": _mapping,
    "num_envs": _count(1),
    "seed": _count(0),
    "total_timesteps": _count(1),
    "output_dir": check_name,
    "torch_threads": _count(1),
    "action_repeat": _count(1),
    "observation_history": _count(1),
    "asymmetric_critic": check_bool,
    "normalize": {"obs": check_bool, "reward": check_bool, "clip_obs": check_positive, "clip_reward": check_positive},
    "ppo": {
        "learning_rate": check_positive,
        "lr_schedule": _choice(LR_SCHEDULES),
        "lr_final_fraction": _between(0.0, 1.0),
        "n_steps": _count(1),
        "batch_size": _count(2),  # SB3 normalises advantages per minibatch
        "n_epochs": _count(1),
        "gamma": _between(0.0, 1.0, open_lo=True),
        "gae_lambda": _between(0.0, 1.0),
        "clip_range": check_positive,
        "ent_coef": check_non_negative,
        "vf_coef": check_non_negative,
        "max_grad_norm": check_positive,
        "target_kl": _optional(check_positive),
        "net_arch": _net_arch,
        "activation": _choice(ACTIVATIONS),
        "log_std_init": check_number,
    },
    "reward_shaping": {"precision_weight": check_non_negative, "error_scale_deg": check_positive,
                       "rate_scale_deg_s": check_positive, "progress_weight": check_non_negative,
                       "delta_v_weight": check_non_negative},
    "eval": {"freq": _count(0), "episodes": _count(1), "seed": _count(0), "env_kwargs": _optional(_mapping)},
    "checkpoint_freq": _count(0),
    "rllib": {"num_env_runners": _count(0)},
}


def _check_section(path: str, data: Any, schema: Mapping[str, Any], optional: set[str]) -> dict[str, Any]:
    check_keys(path, data, set(schema) | optional, set(schema))
    out: dict[str, Any] = {}
    for key, value in data.items():
        where = f"{path}.{key}" if path else key
        rule = schema.get(key, check_text)
        out[key] = _check_section(where, value, rule, set()) if isinstance(rule, Mapping) else rule(where, value)
    return out


def _check_env(path: str, env_id: str, env_kwargs: dict[str, Any]) -> TaskModel:
    """Build the env once (one sub-env) so that a bad kwarg fails now, naming ``path``; its
    task model (observation layout, engine)."""
    from agents.runs.envs import make_batch

    try:
        batch = make_batch(env_id, 1, env_kwargs, where=path)
    except ValueError as exc:
        named = str(exc).startswith((f"{path}:", "env_id:"))
        raise (exc if named else ValueError(f"{path}: {exc}")) from None
    model = batch.model
    batch.close()
    return model


# observation entries that the progress shaping can read the error angle from (agents.training.sb3_engine)
PROGRESS_ERRORS = ("attitude_error", "commanded_direction")


def check_run_config(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """Every section and value of a complete run config (DEFAULTS filled in); the cleaned copy."""
    out = _check_section("", cfg, SCHEMA, OPTIONAL)
    algo = ALGORITHMS[out["algorithm"]]
    if out["engine"] not in algo.engines:
        trains = [name for name, a in ALGORITHMS.items() if out["engine"] in a.engines]
        raise field_error("algorithm", f"engine {out['engine']!r} trains {trains}", out["algorithm"])
    if out["asymmetric_critic"] and out["algorithm"] != "ppo":
        raise field_error("asymmetric_critic", f"only with algorithm 'ppo' (got algorithm {out['algorithm']!r})", True)
    if out["residual"]["baseline"] is not None and not ENGINES[out["engine"]].residual:
        residual = [name for name, e in ENGINES.items() if e.residual]
        raise field_error("residual.baseline", f"only with engine {' or '.join(map(repr, residual))} "
                                               f"(got engine {out['engine']!r})", out["residual"]["baseline"])
    pp = out["ppo"]
    if algo.section == "ppo" and pp["batch_size"] > out["num_envs"] * pp["n_steps"]:
        raise field_error("ppo.batch_size", f"must be <= num_envs * ppo.n_steps = {out['num_envs'] * pp['n_steps']}",
                          pp["batch_size"])
    for key, value in (("checkpoint_freq", out["checkpoint_freq"]), ("eval.freq", out["eval"]["freq"])):
        if 0 < value < out["num_envs"]:
            raise field_error(key, f"must be 0 (off) or >= num_envs ({out['num_envs']}): counted in steps of "
                                   f"all sub-envs together", value)
    ENGINES[out["engine"]].check(out)
    model = _check_env("env_kwargs", out["env_id"], out["env_kwargs"])
    observed = model.observation
    progress = out["reward_shaping"]["progress_weight"]
    gate = out["residual"]["gate_deg"]
    if gate is not None and out["residual"]["baseline"] is None:
        raise field_error("residual.gate_deg", "gates a residual policy: set residual.baseline too, or gate_deg: null",
                          gate)
    if gate is not None and GATE_ENTRY not in observed.names:
        raise field_error("residual.gate_deg", f"reads the observation's {GATE_ENTRY!r} entry, which {out['env_id']} "
                          f"does not observe (it observes {list(observed.names)})", gate)
    if progress > 0.0 and not set(PROGRESS_ERRORS) & set(observed.names):
        raise field_error("reward_shaping.progress_weight", f"must be 0 for {out['env_id']}, which observes no error "
                          f"angle ({' or '.join(PROGRESS_ERRORS)}; it observes {list(observed.names)})", progress)
    delta_v = out["reward_shaping"]["delta_v_weight"]
    if delta_v > 0.0 and model.engine < 0:
        raise field_error("reward_shaping.delta_v_weight", f"must be 0 for {out['env_id']}, whose task fires no engine "
                          f"(the delta-V lost is measured over a burn)", delta_v)
    if out["asymmetric_critic"] and not any(e.privileged and e.size for e in observed.entries):
        raise field_error("asymmetric_critic", f"needs a privileged observation entry for the critic: set env_kwargs "
                          f"observe_slosh: true, on a spacecraft with slosh masses (the env observes "
                          f"{list(observed.names)})", True)
    if out["eval"]["env_kwargs"] is not None:
        _check_env("eval.env_kwargs", out["env_id"], out["eval"]["env_kwargs"])
    return out


def deep_merge(base: dict[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """``over`` merged into a copy of ``base``; env_kwargs (and non-mapping values) replace."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), dict) and k != "env_kwargs":
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def read_run_config(config: str | Path | Mapping[str, Any]) -> dict[str, Any]:
    """The raw mapping of a run config: a dict, a YAML path or the name of a shipped one."""
    if isinstance(config, Mapping):
        return dict(config)
    if not isinstance(config, (str, Path)) or str(config) == "":
        raise field_error("config", "must be a run-config YAML path, the name of one or a mapping", config)
    return read_config(config, "training", "run config", "run config")


def load_run_config(config: str | Path | Mapping[str, Any], **overrides: Any) -> dict[str, Any]:
    """The validated run config: ``config`` merged over DEFAULTS, then ``overrides`` (None ignored)."""
    merged = deep_merge(DEFAULTS, read_run_config(config))
    merged.update({k: v for k, v in overrides.items() if v is not None})
    try:
        return check_run_config(merged)
    except ValueError as exc:
        if isinstance(config, Mapping):
            raise
        raise ValueError(f"{config}: {exc}") from None
