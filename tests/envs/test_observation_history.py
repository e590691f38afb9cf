"""observation_history: the policy sees its last k decisions' observations (agents.training.train, agents.policies)."""

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")

from stable_baselines3 import PPO  # noqa: E402

from agents.cli import main_evaluate  # noqa: E402
from agents.policies.sb3 import PPOPolicy  # noqa: E402
from agents.runs.envs import make_batch  # noqa: E402
from agents.runs.run_config import load_run_config  # noqa: E402
from agents.training.sb3_engine import _make_vec  # noqa: E402
from agents.training.train import train  # noqa: E402

HISTORY, REPEAT = 3, 2
STEERING = {"env_id": "SloshGym/ThrustSteering-v0", "env_kwargs": {"max_episode_steps": 24}, "num_envs": 1,
            "action_repeat": REPEAT, "observation_history": HISTORY, "ppo": {"n_steps": 16, "batch_size": 16},
            "eval": {"freq": 0}}


def _tiny(**fields: Any) -> dict[str, Any]:
    return {**load_run_config("test_tiny"), "eval": {"freq": 0, "episodes": 4, "seed": 900, "env_kwargs": None},
            "checkpoint_freq": 0, **fields}


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("history")
    periodic = {"freq": 1024, "episodes": 2, "seed": 900, "env_kwargs": None}
    return train(_tiny(observation_history=HISTORY, eval=periodic), total_timesteps=2048, output_dir=out,
                 progress_bar=False)


def test_policy_inputs_are_the_stack_vecframestack_trained_on() -> None:
    """On the same seeded episode PPOPolicy's model inputs equal the training env's stacked
    observations at every decision (action_repeat 2: one frame per decision, not per step)."""
    cfg = load_run_config(STEERING)
    venv = _make_vec(cfg)
    venv.seed(11)
    stacked = venv.reset()
    env = make_batch(cfg["env_id"], 1, cfg["env_kwargs"])
    obs, _ = env.reset(seed=[11])
    dim = obs.shape[-1]
    policy = PPOPolicy(PPO("MlpPolicy", venv, seed=0, device="cpu"), action_repeat=REPEAT,
                       observation_history=HISTORY)
    policy.reset(env)
    step = 0
    while True:
        action = policy.act(obs, env)  # once per env step, as every rollout calls it
        if step % REPEAT == 0:
            np.testing.assert_array_equal(policy.last_input, stacked)
            np.testing.assert_array_equal(policy.last_input[:, -dim:], obs)  # the newest observation last
            if step == 0:
                assert not policy.last_input[:, :-dim].any()  # zeros before the episode's first
        obs, _, term, trunc, _ = env.step(action)
        step += 1
        if step % REPEAT == 0:
            stacked, _, dones, _ = venv.step(action)  # the decision held for REPEAT steps
            assert bool(dones[0]) == bool(term[0] or trunc[0])
        if term[0] or trunc[0]:
            break
    assert step == 24
    env.close()
    venv.close()


def test_the_periodic_evaluation_feeds_the_stack(run: Path) -> None:
    """The evaluation during training scores best/ as the stacked policy flies: its recorded mean
    return is what PPOPolicy (which rebuilds the stack) gets on the same seeds."""
    from agents.evaluation.rollout import run_episodes

    rows = (run / "evaluations.csv").read_text().splitlines()
    recorded = json.loads((run / "best" / "eval.json").read_text())
    assert len(rows) >= 3 and recorded["seeds"] == [900, 901]
    policy = PPOPolicy.load(run / "best")
    assert policy.observation_history == HISTORY
    episodes, _ = run_episodes(policy, _tiny()["env_id"], [900, 901], _tiny()["env_kwargs"])
    assert np.mean([m["return"] for m in episodes]) == pytest.approx(recorded["mean_return"], rel=1e-9)


def test_normalisation_statistics_and_the_model_cover_the_stacked_vector(run: Path) -> None:
    policy = PPOPolicy.load(run / "final")
    env = make_batch("SloshGym/Pointing-v0", 1, _tiny()["env_kwargs"])
    dim = env.single_observation_space.shape[0]
    policy.check_env(env, "SloshGym/Pointing-v0")
    env.close()
    assert policy.observation_history == HISTORY
    assert policy.model.observation_space.shape == (HISTORY * dim,)
    assert policy.vecnormalize.obs_rms.mean.shape == (HISTORY * dim,)


def test_a_model_without_history_does_not_fit_the_stacked_input(run: Path) -> None:
    policy = PPOPolicy.load(run / "final")
    policy.observation_history = 1
    env = make_batch("SloshGym/Pointing-v0", 1, _tiny()["env_kwargs"])
    with pytest.raises(ValueError, match=r"does not fit the env: observation space Box\(\d+,\) \(trained on"):
        policy.check_env(env, "SloshGym/Pointing-v0")
    env.close()


def test_evaluate_command_runs_a_model_with_history(run: Path, tmp_path: Path) -> None:
    assert main_evaluate([str(run / "final"), "--episodes", "2", "--output", str(tmp_path), "--no-plots"]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["policies"]["final"]["episodes"] == 2


def test_onnx_export_takes_the_stacked_input_and_says_so(run: Path, tmp_path: Path, capsys) -> None:
    pytest.importorskip("onnxruntime", reason="the 'onnx' extra (onnx, onnxruntime) is not installed")
    import onnx

    from agents.policies.onnx_export import export_onnx, main_export, max_difference, recorded_observations

    path = export_onnx(run / "final", tmp_path / "h.onnx")
    props = {p.key: p.value for p in onnx.load(str(path)).metadata_props}
    assert props["observation_history"] == str(HISTORY)
    policy = PPOPolicy.load(run / "final")
    inputs = recorded_observations(policy, "SloshGym/Pointing-v0", _tiny()["env_kwargs"], num_envs=2, decisions=8)
    assert inputs.shape == (16, policy.model.observation_space.shape[0])
    assert max_difference(path, policy, inputs) <= 1e-5
    assert main_export([str(run / "final"), "-o", str(tmp_path / "c.onnx")]) == 0
    assert "recorded model inputs" in capsys.readouterr().out


@pytest.mark.parametrize("value", [0, 1.5, "2"])
def test_observation_history_must_be_a_whole_number_of_at_least_one(value: Any) -> None:
    with pytest.raises(ValueError, match="observation_history"):
        load_run_config({"observation_history": value})


def test_the_rllib_engine_refuses_a_history() -> None:
    from agents.training.rllib_engine import check_rllib_config

    cfg = load_run_config("test_tiny_rllib")
    check_rllib_config(cfg)
    with pytest.raises(ValueError, match=r"observation_history: not supported by engine rllib \(must be 1\)"):
        check_rllib_config({**cfg, "observation_history": 2})


def test_the_documented_pilot_config_stacks_four_decisions() -> None:
    cfg = load_run_config("thrust_steering_ppo_history")
    assert cfg["observation_history"] == 4 and not cfg["asymmetric_critic"]
