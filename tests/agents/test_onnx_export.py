"""ONNX export of trained PPO policies (agents.policies.onnx_export): same deterministic actions as SB3."""

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")
pytest.importorskip("onnx", reason="the 'onnx' extra (onnx, onnxruntime) is not installed")
pytest.importorskip("onnxruntime", reason="the 'onnx' extra (onnx, onnxruntime) is not installed")

import onnx  # noqa: E402

from agents.policies.factory import model_env  # noqa: E402
from agents.policies.onnx_export import export_onnx, main_export, max_difference, recorded_observations  # noqa: E402
from agents.policies.sb3 import PPOPolicy  # noqa: E402


@pytest.mark.parametrize("name", ["pointing_ppo", "burn_ppo"])
def test_onnx_actions_match_sb3_deterministic_actions_on_recorded_observations(name: str, tmp_path: Path) -> None:
    policy = PPOPolicy.load(name)
    path = export_onnx(name, tmp_path / f"{name}.onnx")
    env_id, env_kwargs = model_env(name)
    obs = recorded_observations(policy, env_id, env_kwargs, num_envs=4, decisions=32, seed=3)
    assert obs.shape[0] == 128
    assert max_difference(path, policy, obs) <= 1e-5
    far = obs * 50.0  # beyond VecNormalize's clip_obs and the action bounds: both clippings are baked in
    assert max_difference(path, policy, far.astype(np.float32)) <= 1e-5


def test_metadata_names_the_env_and_the_action_repeat(tmp_path: Path) -> None:
    props = {p.key: p.value for p in onnx.load(str(export_onnx("pointing_ppo", tmp_path / "p.onnx"))).metadata_props}
    assert props["env_id"] == "SloshGym/Pointing-v0" and props["action_repeat"] == "5"


def test_the_command_writes_model_name_onnx_in_the_current_folder(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    assert main_export(["pointing_ppo", "--no-check"]) == 0
    assert (tmp_path / "pointing_ppo.onnx").stat().st_size > 10_000
    assert "wrote pointing_ppo.onnx" in capsys.readouterr().out
