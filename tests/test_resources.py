"""Package data (slosh_gym.resources): shipped configs and models by name, user paths as given."""

from pathlib import Path

import pytest

from slosh_gym.resources import locate_config, model_path, read_config, shipped_configs, shipped_model, shipped_models


def test_every_kind_ships_its_configs() -> None:
    assert {"geo_sat_2000kg", "memo_test_case"} <= set(shipped_configs("spacecraft"))
    assert {"pointing", "pointing_easy", "burn"} <= set(shipped_configs("tasks"))
    assert {"pointing_ppo", "burn_ppo", "test_tiny"} <= set(shipped_configs("training"))
    baselines = {"mrp_pd", "mrp_pd_thrusters", "mrp_pd_burn", "pitch_slosh", "pitch_rigid"}
    assert baselines <= set(shipped_configs("baselines"))
    assert {"pointing_ppo", "burn_ppo"} <= set(shipped_models())


def test_a_shipped_name_reads_the_packaged_yaml() -> None:
    assert read_config("pointing", "tasks", "task", "task")["base"] is None


def test_a_user_file_is_used_as_given_and_wins_over_a_shipped_name(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pointing").write_text("name: mine\n")
    assert read_config("pointing", "tasks", "task", "task") == {"name": "mine"}
    (tmp_path / "other.yaml").write_text("name: other\n")
    assert read_config(tmp_path / "other.yaml", "tasks", "task", "task") == {"name": "other"}


def test_unknown_names_and_missing_files_name_the_field() -> None:
    with pytest.raises(ValueError, match=r"run config: unknown run config 'nope'; run configs: \[.*'test_tiny'"):
        locate_config("nope", "training", "run config", "run config")
    with pytest.raises(ValueError, match="task: no such file 'missing.yaml'"):
        locate_config("missing.yaml", "tasks", "task", "task")
    with pytest.raises(ValueError, match="config kind: must be one of"):
        shipped_configs("weights")
    with pytest.raises(ValueError, match="model: unknown shipped model 'nope'; shipped models: .*pointing_ppo"):
        shipped_model("nope")


def test_a_shipped_model_name_resolves_to_its_folder_and_paths_stay_paths(tmp_path: Path) -> None:
    folder = model_path("pointing_ppo")
    assert (folder / "model.zip").is_file() and (folder / "vecnormalize.pkl").is_file()
    assert model_path(tmp_path) == tmp_path
    assert model_path("runs/pointing_ppo/best") == Path("runs/pointing_ppo/best")
