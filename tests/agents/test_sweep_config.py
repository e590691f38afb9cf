"""Sweep files, trial configs, the engine choice and the statistics of the sweep tables; none of
it needs Ray (the Ray cluster tests are in test_ray_cluster.py)."""

from __future__ import annotations

import socket
from pathlib import Path

import pytest
import yaml

from agents.runs.ray_cluster import resolve_address
from agents.runs.run_config import load_run_config
from agents.training.rllib_engine import train_batch_size
from agents.training.sweep import configurations, load_sweep, trial_configs
from agents.training.sweep_table import mean_ci95, summarize_sweep
from slosh_gym.resources import read_config

SWEEP = "test_tiny_lr"  # the shipped sweep, by name
RLLIB_TINY = "test_tiny_rllib"


def sweep_file(tmp_path: Path, **changes: object) -> Path:
    """The shipped test sweep with top-level fields replaced."""
    sweep = read_config(SWEEP, "sweeps", "sweep", "sweep")
    sweep.update(changes)
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(sweep))
    return path


def closed_port() -> int:
    """A loopback port nothing listens on (bound, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_grid_sweep_makes_every_configuration_times_every_seed(tmp_path: Path) -> None:
    path = sweep_file(tmp_path, parameters={"ppo.learning_rate": [1e-4, 1e-3], "ppo.net_arch": [[32], [64, 64]]},
                      seeds=[3, 4, 5])
    trials = trial_configs(load_sweep(path), tmp_path / "out")
    assert len(trials) == 12 and len({(t["config_id"], t["seed"]) for t in trials}) == 12
    first = trials[0]["run_config"]
    assert first["ppo"]["learning_rate"] == 1e-4 and first["ppo"]["net_arch"] == [32] and first["seed"] == 3
    assert first["total_timesteps"] == 8_000 and first["ppo"]["n_steps"] == 50  # the sweep's overrides
    assert first["output_dir"] == str(tmp_path / "out" / "trials" / "c000_seed3")


def test_random_sweep_draws_configurations_from_its_seed(tmp_path: Path) -> None:
    params = {"ppo.learning_rate": {"loguniform": [1e-4, 1e-2]}, "ppo.n_epochs": {"randint": [2, 6]},
              "ppo.activation": {"choice": ["tanh", "relu"]}}
    sweep = load_sweep(sweep_file(tmp_path, search="random", num_samples=6, search_seed=7, parameters=params))
    points = configurations(sweep)
    assert points == configurations(sweep) and len(points) == 6
    assert all(1e-4 <= p["ppo.learning_rate"] < 1e-2 and 2 <= p["ppo.n_epochs"] < 6 for p in points)
    assert len({p["ppo.learning_rate"] for p in points}) == 6


@pytest.mark.parametrize("changes,message", [
    ({"parameters": {"ppo.learnin_rate": [1e-3]}}, r"parameters\.ppo\.learnin_rate: no such run-config field"),
    ({"parameters": {"pop.learning_rate": [1e-3]}}, r"parameters\.pop\.learning_rate: no such run-config field"),
    ({"parameters": {"seed": [1, 2]}}, r"parameters\.seed: .*seeds and output_dir belong to the sweep"),
    ({"parameters": {"env_kwargs.max_torqe": [5.0]}}, r"env_kwargs: task: unknown field\(s\) 'max_torqe'"),
    ({"parameters": {"engine": ["sb3", "jax"]}}, r"engine: must be one of \['sb3', 'rllib'\] \(got 'jax'\)"),
    ({"parameters": {"ppo.learning_rate": 1e-3}}, r"parameters\.ppo\.learning_rate: grid search needs a non-empty"),
    ({"search": "bayes"}, r"search: must be grid or random"),
    ({"seeds": 0}, r"seeds: must be a whole number >= 1"),
    ({"sedes": 2}, r"unknown sweep fields \['sedes'\]"),
])
def test_bad_sweeps_are_refused_naming_the_field(tmp_path: Path, changes: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        trial_configs(load_sweep(sweep_file(tmp_path, **changes)), tmp_path / "out")


def test_unknown_engine_is_refused_by_the_run_config() -> None:
    with pytest.raises(ValueError, match=r"test_tiny: engine: must be one of \['sb3', 'rllib'\] \(got 'ppo2'\)"):
        load_run_config("test_tiny", engine="ppo2")


def test_rllib_engine_refuses_fields_it_cannot_honour() -> None:
    cfg = load_run_config(RLLIB_TINY)
    assert cfg["engine"] == "rllib" and train_batch_size(cfg) == 64 * 16 * 1
    for field, value, message in [("normalize", {"obs": True}, r"normalize\.obs: not supported by engine rllib"),
                                  ("action_repeat", 5, r"action_repeat: not supported by engine rllib"),
                                  ("ppo", {"target_kl": 0.02}, r"ppo\.target_kl: not supported by engine rllib"),
                                  ("rllib", {"num_env_runners": -1}, r"rllib\.num_env_runners: must be")]:
        with pytest.raises(ValueError, match=message):
            load_run_config({**cfg, field: {**cfg[field], **value} if isinstance(value, dict) else value})


def test_an_address_nothing_answers_is_refused_naming_it() -> None:
    port = closed_port()
    with pytest.raises(ValueError, match=rf"--address 127\.0\.0\.1:{port}: no Ray cluster reachable"):
        resolve_address(f"127.0.0.1:{port}")
    with pytest.raises(ValueError, match=r"--address: must be auto or HOST:PORT \(got 'localhost'\)"):
        resolve_address("localhost")
    assert resolve_address(None) is None


def test_mean_ci95_is_students_t_interval_across_seeds() -> None:
    mean, half = mean_ci95([1.0, 2.0, 3.0])
    assert mean == 2.0 and half == pytest.approx(4.302653 / 3**0.5, rel=1e-6)  # t(0.975, 2) s / sqrt(n), s = 1
    assert mean_ci95([5.0])[0] == 5.0 and mean_ci95([5.0])[1] != mean_ci95([5.0])[1]  # NaN: one seed
    rows = [{"config_id": "c000", "seed": s, "fields": {"ppo.learning_rate": 1e-3},
             "metrics": {"success_rate": v}} for s, v in enumerate([0.5, 0.7])]
    stats = summarize_sweep(rows)["c000"]["metrics"]["success_rate"]
    assert stats["values"] == [0.5, 0.7] and stats["mean"] == pytest.approx(0.6)
    assert stats["ci95"] == pytest.approx(12.706205 * 0.1414214 / 2**0.5, rel=1e-6)


def test_a_sweep_without_fields_trains_the_base_with_every_seed(tmp_path: Path) -> None:
    trials = trial_configs(load_sweep("pointing_ppo_5seeds"), tmp_path / "out")
    assert [t["seed"] for t in trials] == [0, 1, 2, 3, 4] and {t["config_id"] for t in trials} == {"c000"}
    assert trials[0]["fields"] == {} and trials[0]["run_config"]["total_timesteps"] == 2_000_000


def test_address_auto_reads_the_address_file_where_ray_writes_it(tmp_path: Path,
                                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    monkeypatch.setenv("RAY_TMPDIR", str(tmp_path))
    with pytest.raises(ValueError, match=rf"--address auto: no Ray cluster started on this machine \(no "
                                         rf"{tmp_path}/ray/ray_current_cluster;"):
        resolve_address("auto")
    with socket.socket() as listener:  # something that answers, as a head node's GCS would
        listener.bind(("127.0.0.1", 0))
        listener.listen()
        (tmp_path / "ray").mkdir()
        (tmp_path / "ray" / "ray_current_cluster").write_text(f"127.0.0.1:{listener.getsockname()[1]}\n")
        assert resolve_address("auto") == f"127.0.0.1:{listener.getsockname()[1]}"


def test_address_auto_names_a_url_in_ray_address(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("RAY_ADDRESS", "http://127.0.0.1:8265")
    with pytest.raises(ValueError, match=r"RAY_ADDRESS='http://127.0.0.1:8265' is a URL .* HOST:PORT"):
        resolve_address("auto")
