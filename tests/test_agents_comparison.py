"""Paired statistics and the slosh/rigid comparison on replayed episodes."""

from __future__ import annotations

import numpy as np
import pytest

from agents.baselines import make_baseline
from agents.cli import main
from agents.comparison import Horizons, headline_metrics, metric_values, paired_table, rigid_reference
from agents.stats import paired_ratio

# Burn-v0 on kick_stage, 20 s, the 18 % slosh mass released 30 deg off its rest direction
EXCITED = {"spacecraft": "kick_stage", "initial": {"slosh_angle_deg": 30.0, "max_error_deg": 1.0},
           "burn": {"duration": 20.0}}
SEEDS = list(range(8))


def test_paired_ratio_is_the_ratio_of_means_with_an_interval_around_it() -> None:
    rng = np.random.default_rng(1)
    b = rng.uniform(1.0, 2.0, 50)
    r = paired_ratio(1.5 * b + rng.normal(0.0, 0.05, 50), b)
    assert r.ratio == pytest.approx(1.5, abs=0.02) and r.low < r.ratio < r.high and r.n == 50
    assert r.high - r.low < 0.05  # pairing removes the between-episode spread
    same = paired_ratio(b, b)
    assert (same.ratio, same.low, same.high) == (1.0, 1.0, 1.0) and not same.excludes(1.0)


@pytest.mark.parametrize("a,b,message", [
    ([1.0, 2.0], [1.0], "same length"),
    ([1.0], [1.0], "at least 2 pairs"),
    ([1.0, np.nan], [1.0, 1.0], "finite"),
    ([1.0, 1.0], [0.0, 0.0], "positive sum of b"),
])
def test_paired_ratio_rejects_bad_input(a: list[float], b: list[float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        paired_ratio(a, b)


def test_v1_envs_are_judged_on_their_v0_headline_metrics() -> None:
    assert headline_metrics("SloshGym/Burn-v1")[0] == "delta_v_direction_error_deg"
    for name in ("Pointing", "Burn"):
        assert headline_metrics(f"SloshGym/{name}-v1") == headline_metrics(f"SloshGym/{name}-v0")


def test_unsettled_episodes_count_their_duration_and_seeds_must_match() -> None:
    rows = [{"seed": 0, "settling_time_s": float("nan"), "length": 50},
            {"seed": 1, "settling_time_s": 3.0, "length": 9}]
    np.testing.assert_array_equal(metric_values(rows, "settling_time_s", Horizons(0.2)), [10.0, 3.0])
    steering = [{"settling_time_m1_s": 4.0, "settling_time_m2_s": float("nan")}]
    np.testing.assert_array_equal(metric_values(steering, "manoeuvre_settling_time_s", Horizons(0.2, (20.0, 30.0))),
                                  [17.0])
    with pytest.raises(ValueError, match="same seeds"):
        paired_table(rows, rows[::-1], ("settling_time_s",), Horizons(0.2))


def test_rigid_reference_is_one_when_slosh_is_off_in_both_runs() -> None:
    policy = make_baseline("mrp_pd_thrusters", "mrp_pd_burn")
    result = rigid_reference(policy, "SloshGym/Burn-v0", SEEDS, {**EXCITED, "slosh": False})
    for ratio in result["ratios"].values():
        assert (ratio.ratio, ratio.low, ratio.high) == (1.0, 1.0, 1.0)


def test_rigid_reference_exceeds_one_when_the_slosh_mode_is_excited() -> None:
    policy = make_baseline("mrp_pd_thrusters", "mrp_pd_burn")
    result = rigid_reference(policy, "SloshGym/Burn-v0", SEEDS, EXCITED)
    assert result["ratios"]["rms_error_deg"].low > 1.2
    assert [r["seed"] for r in result["slosh"]] == [r["seed"] for r in result["rigid"]] == SEEDS


def test_evaluate_rigid_reference_writes_the_table(tmp_path, capsys) -> None:
    main(["evaluate", "baseline:mrp_pd", "--episodes", "2", "--no-plots", "--output", str(tmp_path),
          "--env-kwargs", '{"max_episode_steps": 20}', "--rigid-reference"])
    table = (tmp_path / "rigid_reference_mrp_pd.md").read_text()
    assert "slosh/rigid" in table and "settling_time_s" in table
    assert "slosh/rigid over 2 replayed episodes" in capsys.readouterr().out
