"""The engine registry (agents.runs.engines): train and the run-config check ask the registry, never an
engine's name, so a new engine is one registry entry."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import pytest

from agents.runs import engines
from agents.runs.algorithms import ALGORITHMS
from agents.runs.engines import ENGINES, Engine
from agents.runs.run_config import load_run_config, read_run_config
from agents.training.train import train

CALLS: list[dict[str, Any]] = []


def record_call(cfg: dict[str, Any], out: Path, **kwargs: Any) -> Path:
    """The toy engine's trainer: records what it was given."""
    CALLS.append({"cfg": cfg, "out": out, **kwargs})
    return out


def refuse_big_batches(cfg: dict[str, Any]) -> None:
    if cfg["ppo"]["batch_size"] > 64:
        raise ValueError(f"ppo.batch_size: the toy engine takes at most 64 (got {cfg['ppo']['batch_size']})")


@pytest.fixture
def toy_engine(monkeypatch: pytest.MonkeyPatch) -> Engine:
    toy = Engine("toy", "records its calls", f"{__name__}:record_call", ("address",), f"{__name__}:refuse_big_batches",
                 residual=False, actors=lambda cfg: 2)
    monkeypatch.setitem(engines.ENGINES, "toy", toy)
    monkeypatch.setitem(ALGORITHMS, "ppo", dataclasses.replace(ALGORITHMS["ppo"],
                                                             engines=(*ALGORITHMS["ppo"].engines, "toy")))
    CALLS.clear()
    return toy


def test_every_algorithms_engine_is_registered() -> None:
    assert {e for a in ALGORITHMS.values() for e in a.engines} <= set(ENGINES)
    assert [name for name, e in ENGINES.items() if e.residual] == ["sb3"]


def test_a_registered_engine_trains_with_its_own_options_and_checks(toy_engine: Engine, tmp_path: Path) -> None:
    cfg = {**read_run_config("test_tiny"), "engine": "toy", "ppo": {**read_run_config("test_tiny")["ppo"],
                                                                     "batch_size": 64}}
    out = train(cfg, output_dir=tmp_path / "run", progress_bar=False, address="10.0.0.1:6379")
    assert out == tmp_path / "run" and len(CALLS) == 1
    call = CALLS[0]
    # its declared option (address) and the common ones; not the sb3 engine's progress_bar
    assert {k: call[k] for k in ("resume", "overwrite", "verbose", "address")} == {
        "resume": None, "overwrite": False, "verbose": 0, "address": "10.0.0.1:6379"}
    assert "progress_bar" not in call and call["cfg"]["engine"] == "toy"
    assert not out.exists()  # the trainer writes the run folder, train itself nothing
    assert toy_engine.actors(call["cfg"]) == 2


def test_an_engines_own_check_runs_with_the_run_config(toy_engine: Engine) -> None:
    with pytest.raises(ValueError, match=r"ppo.batch_size: the toy engine takes at most 64 \(got 128\)"):
        load_run_config({**read_run_config("test_tiny"), "engine": "toy",
                         "ppo": {**read_run_config("test_tiny")["ppo"], "batch_size": 128}})


def test_a_residual_policy_needs_an_engine_that_trains_them() -> None:
    with pytest.raises(ValueError, match=r"residual.baseline: only with engine 'sb3' \(got engine 'rllib'\)"):
        load_run_config({**read_run_config("test_tiny_rllib"), "residual": {"baseline": "baseline:mrp_pd"}})


def test_rllib_trials_reserve_a_cpu_per_env_runner() -> None:
    cfg = load_run_config(read_run_config("test_tiny_rllib"))
    assert ENGINES["rllib"].actors({**cfg, "rllib": {"num_env_runners": 3}}) == 3
    assert ENGINES["sb3"].actors(cfg) == 0


def test_an_unknown_engine_is_named_with_the_registered_ones() -> None:
    with pytest.raises(ValueError, match=r"engine: must be one of \['sb3', 'rllib'\] \(got 'jax'\)"):
        load_run_config({**read_run_config("test_tiny"), "engine": "jax"})
