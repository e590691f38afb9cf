"""A policy is checked against the env before it runs; model, statistics and CLI errors name
the file or argument."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")

from agents.cli import main  # noqa: E402
from agents.evaluation.evaluate import evaluate  # noqa: E402
from agents.evaluation.rollout import run_episodes  # noqa: E402
from agents.policies.sb3 import PPOPolicy  # noqa: E402
from slosh_gym.resources import shipped_model  # noqa: E402

POINTING = shipped_model("pointing_ppo")  # trained on Pointing-v0, torque actions, normalised observations


@pytest.fixture
def model_copy(tmp_path: Path) -> Path:
    out = tmp_path / "model"
    out.mkdir()
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml"):
        shutil.copy(POINTING / name, out / name)
    return out


def test_a_normalised_model_without_its_statistics_is_refused(model_copy: Path) -> None:
    (model_copy / "vecnormalize.pkl").unlink()
    with pytest.raises(ValueError, match=r"model.zip: its run config .*config.yaml says the observations were "
                                         r"normalised .* no vecnormalize.pkl"):
        PPOPolicy.load(model_copy)


def test_a_truncated_model_or_statistics_file_is_named(model_copy: Path) -> None:
    stats = model_copy / "vecnormalize.pkl"
    stats.write_bytes(stats.read_bytes()[:200])
    with pytest.raises(ValueError, match=r"vecnormalize.pkl: not a loadable VecNormalize statistics file"):
        PPOPolicy.load(model_copy)
    zip_path = model_copy / "model.zip"
    zip_path.write_bytes(zip_path.read_bytes()[:1000])
    with pytest.raises(ValueError, match=r"model.zip: not a loadable stable-baselines3 model"):
        PPOPolicy.load(model_copy)


def test_a_policy_for_another_action_mode_is_refused_before_it_runs() -> None:
    policy = PPOPolicy.load(POINTING)
    with pytest.raises(ValueError, match=r"does not fit the env: .*action space Box\(\d+,\) \(trained on Box\(3,\)\); "
                                         r"action_mode 'thrusters' \(trained with 'torque'\)"):
        run_episodes(policy, "SloshGym/Pointing-v0", [1], {"action_mode": "thrusters"})


def test_a_policy_for_another_env_with_the_same_spaces_is_refused() -> None:
    policy = PPOPolicy.load(POINTING)
    policy.trained = replace(policy.trained, env_id="SloshGym/Burn-v0")
    with pytest.raises(ValueError, match=r"env id 'SloshGym/Pointing-v0' \(trained on 'SloshGym/Burn-v0'\)"):
        run_episodes(policy, "SloshGym/Pointing-v0", [1])
    policy.trained = replace(policy.trained, env_id="SloshGym/Pointing-v0", action_mode="both")
    with pytest.raises(ValueError, match=r"action_mode 'torque' \(trained with 'both'\)"):
        run_episodes(policy, "SloshGym/Pointing-v0", [1])


def test_evaluation_needs_episodes_and_policies() -> None:
    with pytest.raises(ValueError, match="episodes: must be >= 1"):
        evaluate(["baseline:mrp_pd"], episodes=0, output_dir=None)
    with pytest.raises(ValueError, match="policies: name at least one policy"):
        evaluate([], output_dir=None)
    with pytest.raises(ValueError, match="seeds: need at least one episode"):
        run_episodes(PPOPolicy.load(POINTING), "SloshGym/Pointing-v0", [])


@pytest.mark.parametrize("argv", [["evaluate", "baseline:mrp_pd", "--episodes", "0"],
                                  ["rollout", "baseline:mrp_pd", "--episodes", "0"]])
def test_cli_rejects_zero_episodes(argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main([*argv, "--output", str(tmp_path / "out")])
    assert exit_.value.code == 2
    assert "--episodes: must be a whole number >= 1 (got 0)" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_cli_errors_name_the_file_and_exit_2(model_copy: Path, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    zip_path = model_copy / "model.zip"
    zip_path.write_bytes(zip_path.read_bytes()[:1000])
    assert main(["evaluate", str(model_copy), "--episodes", "1", "--output", str(tmp_path / "e")]) == 2
    assert f"slosh-gym evaluate: error: {zip_path}: not a loadable stable-baselines3 model" in capsys.readouterr().err
    assert main(["train", "test_tiny", "--num-envs", "0", "--output", str(tmp_path / "t")]) == 2
    assert "slosh-gym train: error: test_tiny: num_envs: must be >= 1 (got 0)" in capsys.readouterr().err
    assert not (tmp_path / "t").exists()
