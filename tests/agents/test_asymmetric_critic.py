"""asymmetric_critic: the critic sees the privileged slosh entry, the actor does not (agents.runs.asymmetric)."""

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")

import torch  # noqa: E402
from stable_baselines3 import PPO  # noqa: E402

from agents.cli import main_evaluate  # noqa: E402
from agents.policies.sb3 import PPOPolicy  # noqa: E402
from agents.runs.asymmetric import AsymmetricActorCriticPolicy, privileged_components  # noqa: E402
from agents.runs.envs import make_batch  # noqa: E402
from agents.runs.run_config import load_run_config  # noqa: E402
from agents.training.sb3_engine import _make_vec  # noqa: E402
from agents.training.train import train  # noqa: E402

ENV_ID = "SloshGym/ThrustSteering-v0"
ENV_KWARGS = {"observe_slosh": True, "max_episode_steps": 30}
HISTORY = 2
CONFIG = {"env_id": ENV_ID, "env_kwargs": ENV_KWARGS, "num_envs": 4, "asymmetric_critic": True,
          "observation_history": HISTORY, "ppo": {"n_steps": 32, "batch_size": 64, "n_epochs": 2},
          "eval": {"freq": 0, "episodes": 2, "seed": 900, "env_kwargs": None}, "checkpoint_freq": 0}


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    return train(CONFIG, total_timesteps=1024, output_dir=tmp_path_factory.mktemp("asym"), progress_bar=False)


@pytest.fixture(scope="module")
def fresh() -> tuple[Any, np.ndarray, list[int]]:
    """An untrained asymmetric PPO on the stacked env, a batch of its observations, the privileged components."""
    venv = _make_vec(load_run_config({**CONFIG, "num_envs": 8}))
    venv.seed(3)
    obs = venv.reset()
    for _ in range(5):
        obs = venv.step(np.random.default_rng(0).uniform(-1, 1, (8, *venv.action_space.shape)))[0]
    hidden = privileged_components(venv.get_attr("model")[0].observation, HISTORY)
    model = PPO(AsymmetricActorCriticPolicy, venv, policy_kwargs={"privileged": hidden}, seed=0, device="cpu")
    venv.close()
    return model, obs.astype(np.float32), hidden


def test_privileged_components_are_the_slosh_entry_of_every_stacked_frame() -> None:
    env = make_batch(ENV_ID, 1, ENV_KWARGS)
    layout = env.model.observation
    env.close()
    one = list(range(layout.size))[layout.slice("slosh")]
    assert len(one) > 0
    assert privileged_components(layout) == one
    assert privileged_components(layout, 2) == one + [layout.size + i for i in one]


def _values(model: Any, obs: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        return model.policy.predict_values(torch.as_tensor(obs)).numpy()


def test_perturbing_privileged_components_changes_the_value_but_not_the_action(fresh) -> None:
    model, obs, hidden = fresh
    perturbed = obs.copy()
    perturbed[:, hidden] = np.random.default_rng(1).uniform(-1, 1, (obs.shape[0], len(hidden)))
    np.testing.assert_array_equal(model.predict(perturbed, deterministic=True)[0],
                                  model.predict(obs, deterministic=True)[0])
    assert np.all(np.abs(_values(model, perturbed) - _values(model, obs)) > 1e-6)


def test_the_actor_reads_every_other_component(fresh) -> None:
    model, obs, hidden = fresh
    for i in sorted(set(range(obs.shape[1])) - set(hidden)):
        nudged = obs.copy()
        nudged[:, i] += 0.5
        assert not np.array_equal(model.predict(nudged, deterministic=True)[0],
                                  model.predict(obs, deterministic=True)[0]), i


def test_save_load_round_trip_keeps_the_policy_and_its_actions(run: Path, fresh) -> None:
    _, obs, hidden = fresh
    loaded, again = PPOPolicy.load(run / "final"), PPOPolicy.load(run / "final")
    assert isinstance(loaded.model.policy, AsymmetricActorCriticPolicy)
    assert loaded.model.policy.privileged == hidden
    np.testing.assert_array_equal(loaded.model.predict(obs, deterministic=True)[0],
                                  again.model.predict(obs, deterministic=True)[0])
    np.testing.assert_array_equal(_values(loaded.model, obs), _values(again.model, obs))


def test_evaluate_command_runs_an_asymmetric_model(run: Path, tmp_path: Path) -> None:
    assert main_evaluate([str(run / "final"), "--episodes", "2", "--output", str(tmp_path), "--no-plots"]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["policies"]["final"]["episodes"] == 2


def test_naming_the_training_env_keeps_its_training_kwargs(run: Path, tmp_path: Path) -> None:
    args = [str(run / "final"), "--env", ENV_ID, "--episodes", "1", "--output", str(tmp_path), "--no-plots"]
    assert main_evaluate(args) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["env_kwargs"] == ENV_KWARGS


def test_an_env_without_the_privileged_entry_is_refused_naming_the_training_kwargs(run: Path) -> None:
    env = make_batch(ENV_ID, 1, {"max_episode_steps": 30})
    with pytest.raises(ValueError, match=r"observation space Box\(\d+,\) x observation_history 2 \(trained on "
                                         r"Box\(\d+,\) with env_kwargs \{'observe_slosh': True"):
        PPOPolicy.load(run / "final").check_env(env, ENV_ID)
    env.close()


def test_resume_continues_an_asymmetric_run(run: Path, tmp_path: Path) -> None:
    ckpt = next((run / "checkpoints").glob("ppo_*_steps.zip"))
    steps = int(ckpt.stem.split("_")[1])
    out = train(CONFIG, total_timesteps=steps + 256, output_dir=tmp_path, resume=ckpt, progress_bar=False)
    assert json.loads((out / "run_info.json").read_text())["timesteps"] >= steps + 256
    assert isinstance(PPOPolicy.load(out / "final").model.policy, AsymmetricActorCriticPolicy)


def test_onnx_actor_ignores_the_privileged_components(run: Path, fresh, tmp_path: Path) -> None:
    ort = pytest.importorskip("onnxruntime", reason="the 'onnx' extra (onnx, onnxruntime) is not installed")
    from agents.policies.onnx_export import export_onnx, max_difference

    _, obs, hidden = fresh
    policy = PPOPolicy.load(run / "final")
    path = export_onnx(run / "final", tmp_path / "a.onnx")
    assert max_difference(path, policy, obs) <= 1e-5
    perturbed = obs.copy()
    perturbed[:, hidden] = 0.9
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    np.testing.assert_array_equal(session.run(["action"], {"obs": perturbed})[0],
                                  session.run(["action"], {"obs": obs})[0])


def test_asymmetric_critic_needs_the_privileged_entry() -> None:
    with pytest.raises(ValueError, match=r"asymmetric_critic: needs a privileged observation entry for the critic: "
                                         r"set env_kwargs observe_slosh: true"):
        load_run_config({**CONFIG, "env_kwargs": {"max_episode_steps": 30}})


def test_the_policy_needs_a_privileged_component(fresh) -> None:
    model, _, _ = fresh
    with pytest.raises(ValueError, match="privileged: name at least one"):
        AsymmetricActorCriticPolicy(model.observation_space, model.action_space, lambda _: 1e-3)
    with pytest.raises(ValueError, match=r"privileged: components \[1000\] lie outside the observation"):
        AsymmetricActorCriticPolicy(model.observation_space, model.action_space, lambda _: 1e-3, privileged=[1000])


def test_the_rllib_engine_refuses_an_asymmetric_critic() -> None:
    from agents.training.rllib_engine import check_rllib_config

    with pytest.raises(ValueError, match=r"asymmetric_critic: not supported by engine rllib \(must be false\)"):
        check_rllib_config({**load_run_config("test_tiny_rllib"), "asymmetric_critic": True})


def test_the_documented_pilot_config_gives_the_critic_the_slosh_entry() -> None:
    cfg = load_run_config("thrust_steering_ppo_asymmetric")
    assert cfg["asymmetric_critic"] and cfg["env_kwargs"]["observe_slosh"] and cfg["observation_history"] == 1
