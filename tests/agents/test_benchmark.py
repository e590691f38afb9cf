"""The benchmark's normalised scores: 0 for the zero-action policy, 1 for the task's reference,
aggregated across tasks with rliable; bad benchmark files are named before anything runs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rliable", reason="the 'benchmark' extra (rliable) is not installed")

from agents.training.benchmark import load_benchmark, normalised_score, run_benchmark  # noqa: E402

EASY = {"task": "pointing_easy", "max_episode_steps": 100, "max_torque": 20.0}


def _bench(tmp_path: Path) -> dict:
    """Two tasks, each with the zero policy, its reference and a random policy as arms."""
    task = {"env_id": "SloshGym/Pointing-v0", "reference": "baseline:mrp_pd", "metric": "final_error_deg"}
    arms = {"zero": ["zero"], "reference": ["baseline:mrp_pd"], "random": ["random", "random"]}
    return {"name": "tiny", "tasks": {"easy": {**task, "env_kwargs": EASY, "arms": arms},
                                      "wide": {**task, "env_kwargs": {**EASY, "task": "pointing"}, "arms": arms}},
            "evaluation": {"episodes": 6, "seed": 60_000}, "bootstrap_reps": 200, "output_dir": str(tmp_path)}


def test_the_zero_policy_scores_0_and_the_reference_1_in_every_task(tmp_path: Path) -> None:
    out = run_benchmark(_bench(tmp_path), train=False)
    saved = json.loads((out / "benchmark.json").read_text())
    np.testing.assert_array_equal(saved["scores"]["zero"], [[0.0, 0.0]])
    np.testing.assert_array_equal(saved["scores"]["reference"], [[1.0, 1.0]])
    agg = saved["aggregate"]
    assert agg["reference"]["iqm"]["value"] == 1.0 and agg["zero"]["iqm"]["value"] == 0.0
    assert agg["reference"]["optimality_gap"]["value"] == 0.0 and agg["zero"]["optimality_gap"]["value"] == 1.0
    assert agg["zero"]["p_improvement"]["value"] == 0.0
    assert agg["random"]["seeds"] == 2  # two "training seeds": two rows of scores
    assert len(saved["scores"]["random"]) == 2
    table = (out / "benchmark.md").read_text()
    assert "| zero action | - | 0.000 |" in table and "| reference | 1 (pilot) | 1.000 |" in table
    assert (out / "benchmark.png").stat().st_size > 10_000


def test_the_score_is_the_gap_closed_from_zero_action_to_the_reference() -> None:
    assert normalised_score([2.0, 4.0], zero=[10.0], reference=[2.0]) == pytest.approx(0.875)
    assert normalised_score([1.0], zero=[10.0], reference=[2.0]) == pytest.approx(1.125)  # beats the reference
    with pytest.raises(ValueError, match=r"the reference \(10\) must do better than the zero-action policy \(10\)"):
        normalised_score([1.0], zero=[10.0], reference=[10.0])


@pytest.mark.parametrize(("change", "message"), [
    (lambda b: b["tasks"]["easy"].pop("reference"), r"tasks.easy.reference: required"),
    (lambda b: b["tasks"]["easy"].update(sweep="test_tiny_lr"), r"tasks.easy: give exactly one of sweep"),
    (lambda b: b["tasks"]["easy"].update(reference="baseline:nope"), r"tasks.easy: baseline: must be one of"),
    (lambda b: b["tasks"]["easy"].update(colour=1), r"tasks.easy: unknown fields \['colour'\]"),
    (lambda b: b.update(tasks={}), r"tasks: must map task labels"),
])
def test_a_bad_benchmark_is_named_before_anything_runs(tmp_path: Path, change, message: str) -> None:
    bench = _bench(tmp_path / "out")
    change(bench)
    with pytest.raises(ValueError, match=message):
        load_benchmark(bench)
    assert not (tmp_path / "out").exists()


def test_the_shipped_tiny_benchmark_loads_with_its_sweeps_env() -> None:
    bench = load_benchmark("test_tiny_benchmark")
    task = bench["tasks"]["pointing_easy"]
    assert task["env_id"] == "SloshGym/Pointing-v0" and task["env_kwargs"]["task"] == "pointing_easy"


@pytest.mark.parametrize("name", ["thrust_steering_v1", "learned_controllers"])
def test_every_shipped_benchmark_loads_and_judges_thrust_tasks_as_declared(name: str) -> None:
    bench = load_benchmark(name)
    for task in bench["tasks"].values():
        assert task["env_id"].startswith("SloshGym/") and task["reference"].startswith("baseline:")
    if name == "learned_controllers":
        assert {t["env_id"]: t["metric"] for t in bench["tasks"].values()} == {
            "SloshGym/ThrustSteering-v1": "delta_v_loss", "SloshGym/Burn-v2": "delta_v_loss",
            "SloshGym/PitchProgram-v1": "delta_v_loss"}
