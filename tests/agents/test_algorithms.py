"""Every registered algorithm trains, saves, reloads and evaluates deterministically to the actions
of the model that was trained; a residual policy starts at its baseline."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")
pytest.importorskip("sb3_contrib", reason="the 'train' extra (sb3-contrib) is not installed")

from agents.evaluation.rollout import run_episodes, summarize  # noqa: E402
from agents.policies.factory import load_policy  # noqa: E402
from agents.policies.sb3 import SB3Policy  # noqa: E402
from agents.runs.algorithms import ALGORITHMS  # noqa: E402
from agents.runs.run_config import load_run_config, read_run_config  # noqa: E402
from agents.training.train import train  # noqa: E402

STEPS = 2_048
EVAL_SEEDS = list(range(900, 904))
SB3_ALGORITHMS = [name for name, a in ALGORITHMS.items() if "sb3" in a.engines]


def _config(algorithm: str, **extra: object) -> dict:
    cfg = copy.deepcopy(read_run_config("test_tiny"))
    cfg.update({"algorithm": algorithm, "num_envs": 8, "total_timesteps": STEPS, "checkpoint_freq": 0,
                "eval": {"freq": STEPS, "episodes": len(EVAL_SEEDS), "seed": EVAL_SEEDS[0], "env_kwargs": None},
                **extra})
    small = {"buffer_size": 5_000, "learning_starts": 256, "batch_size": 64, "net_arch": [32, 32]}
    cfg["sac"], cfg["td3"] = dict(small), dict(small)
    cfg["ppo"] = {**cfg["ppo"], "n_steps": 32, "batch_size": 128, "n_epochs": 2}
    return cfg


@pytest.fixture(scope="module", params=SB3_ALGORITHMS)
def run(request, tmp_path_factory) -> tuple[str, Path]:
    out = tmp_path_factory.mktemp(request.param)
    return request.param, train(_config(request.param), output_dir=out, progress_bar=False)


def test_the_run_trains_the_algorithm_of_its_config(run: tuple[str, Path]) -> None:
    name, out = run
    policy = SB3Policy.load(out / "final")
    assert policy.algorithm.name == name
    assert type(policy.model).__name__ == ALGORITHMS[name].class_name
    assert json.loads((out / "run_info.json").read_text())["timesteps"] >= STEPS


def test_the_reloaded_model_evaluates_to_the_trained_models_closing_evaluation(run: tuple[str, Path]) -> None:
    """The closing evaluation ran the in-memory model deterministically on EVAL_SEEDS; the model
    read back from final/ gets the same return on the same episodes, so it takes the same actions."""
    _, out = run
    closing = (out / "evaluations.csv").read_text().splitlines()
    header, last = closing[0].split(","), closing[-1].split(",")
    expected_return = float(last[header.index("mean_return")])
    kwargs = load_run_config(out / "config.yaml")["env_kwargs"]
    got = summarize(run_episodes(SB3Policy.load(out / "final"), "SloshGym/Pointing-v0", EVAL_SEEDS, kwargs)[0])
    assert got["mean_return"] == pytest.approx(expected_return, rel=1e-9)


def test_two_loads_take_identical_deterministic_actions(run: tuple[str, Path]) -> None:
    _, out = run
    kwargs = load_run_config(out / "config.yaml")["env_kwargs"]
    first = run_episodes(SB3Policy.load(out / "final"), "SloshGym/Pointing-v0", EVAL_SEEDS[:2], kwargs, record=True)[1]
    again = run_episodes(SB3Policy.load(out / "final"), "SloshGym/Pointing-v0", EVAL_SEEDS[:2], kwargs, record=True)[1]
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a.actions, b.actions)


def test_an_engine_trains_only_its_algorithms() -> None:
    cfg = read_run_config("test_tiny_rllib")
    with pytest.raises(ValueError, match=r"algorithm: engine 'rllib' trains \['ppo'\] \(got 'sac'\)"):
        load_run_config({**cfg, "algorithm": "sac"})


def test_an_unknown_algorithm_is_named_with_the_known_ones() -> None:
    with pytest.raises(ValueError, match=r"algorithm: must be one of \['ppo', 'recurrent_ppo', 'sac', 'td3'\]"):
        load_run_config({**read_run_config("test_tiny"), "algorithm": "a2c"})


def test_a_residual_baseline_must_exist() -> None:
    with pytest.raises(ValueError, match=r"residual.baseline: baseline: must be one of"):
        load_run_config({**read_run_config("test_tiny"), "residual": {"baseline": "baseline:nope"}})


def test_a_residual_policy_with_zero_output_reproduces_its_baseline_bit_for_bit(tmp_path: Path) -> None:
    """Zero network output (weights of the action layer zeroed) and the distribution's centre as
    the deterministic action: each episode is the baseline's, action for action."""
    import torch

    spec = "baseline:mrp_pd"
    out = train(_config("ppo", residual={"baseline": spec}, total_timesteps=256,
                        eval={"freq": 0, "episodes": 1, "seed": 0, "env_kwargs": None}),
                output_dir=tmp_path, progress_bar=False)
    policy = SB3Policy.load(out / "final", deterministic_action="mean")
    assert policy.model.action_space.high.max() == 2.0  # the residual's doubled bound
    with torch.no_grad():
        policy.model.policy.action_net.weight.zero_()
        policy.model.policy.action_net.bias.zero_()
    kwargs = load_run_config(out / "config.yaml")["env_kwargs"]
    learned = run_episodes(policy, "SloshGym/Pointing-v0", EVAL_SEEDS, kwargs, record=True)
    classical = run_episodes(load_policy(spec), "SloshGym/Pointing-v0", EVAL_SEEDS, kwargs, record=True)
    assert learned[0] == classical[0]
    for a, b in zip(learned[1], classical[1], strict=True):
        np.testing.assert_array_equal(a.actions, b.actions)
