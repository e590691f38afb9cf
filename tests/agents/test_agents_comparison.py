"""Paired statistics and the slosh/rigid comparison on replayed episodes."""

from __future__ import annotations

import numpy as np
import pytest

from agents.baselines.registry import make_baseline
from agents.cli import main
from agents.evaluation.comparison import Horizons, headline_metrics, metric_values, paired_table
from agents.evaluation.rigid_reference import rigid_reference
from agents.evaluation.stats import PairedRatio, paired_ratio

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


def test_the_ratio_is_of_the_means_not_the_mean_of_per_episode_ratios() -> None:
    """a = (0, 3), b = (1, 2): mean(a) / mean(b) = 1, while the per-episode ratios average 0.75;
    an episode with 0 in one run counts (module doc)."""
    assert paired_ratio([0.0, 3.0], [1.0, 2.0]).ratio == 1.0


def test_the_interval_is_the_normal_one_for_a_large_sample() -> None:
    """b = 1, a = 1 + N(0, 0.1^2) over 400 episodes: the ratio is mean(a), and the paired
    bootstrap 95 % interval is close to the normal one, mean(a) -+ 1.96 s / sqrt(n) (half-width
    0.0091 here; measured 0.215 % wider below and 0.130 % narrower above with the seeded
    resamples, 0.1 % allowed: the 2.5 and 97.5 percentiles, 2.55 and 97.45 would be 0.31 % and
    0.36 % narrower); a 50 % interval is
    0.674 / 1.96 as wide (measured within 1 %, 5 % allowed)."""
    rng = np.random.default_rng(7)
    a = 1.0 + rng.normal(0.0, 0.1, 400)
    r = paired_ratio(a, np.ones(400))
    half = 1.959964 * a.std(ddof=1) / np.sqrt(a.size)
    assert r.ratio == pytest.approx(a.mean(), rel=1e-15) and r.n == 400
    assert (r.ratio - r.low) / half == pytest.approx(1.00215, abs=1e-3)
    assert (r.high - r.ratio) / half == pytest.approx(0.99870, abs=1e-3)
    narrow = paired_ratio(a, np.ones(400), confidence=0.5)
    assert narrow.high - narrow.low == pytest.approx((r.high - r.low) * 0.674490 / 1.959964, rel=0.05)
    assert paired_ratio(a, np.ones(400), seed=1) != r  # another seed, other resamples
    assert paired_ratio(a, np.ones(400)) == r  # the same seed: reproducible


def test_resamples_with_no_b_are_left_out() -> None:
    """b = (0, 1): a quarter of the resamples of the 2 pairs pick only the first, whose b sums
    to 0; they are dropped, and the interval spans the others: 4 / 2 (the second pair twice)
    and 3 / 1 (both pairs)."""
    r = paired_ratio([1.0, 2.0], [0.0, 1.0])
    assert r.ratio == 3.0 and r.low == 2.0 and r.high == 3.0


def test_an_interval_excludes_a_value_only_when_it_lies_wholly_on_one_side() -> None:
    assert PairedRatio(1.2, 1.1, 1.3, 5).excludes(1.0)
    assert PairedRatio(0.8, 0.7, 0.9, 5).excludes(1.0)
    assert not PairedRatio(1.0, 0.9, 1.1, 5).excludes(1.0)
    assert not PairedRatio(1.1, 1.0, 1.2, 5).excludes(1.0) and not PairedRatio(0.9, 0.8, 1.0, 5).excludes(1.0)
    assert str(PairedRatio(1.5, 1.404, 1.6, 5)) == "x1.50 [1.40, 1.60]"


@pytest.mark.parametrize("a,b,message", [
    ([1.0, 2.0], [1.0], "same length"),
    ([1.0, 2.0], [1.0, 2.0, 3.0], "same length"),
    ([1.0], [1.0], "at least 2 pairs"),
    ([1.0, np.nan], [1.0, 1.0], "finite"),
    ([1.0, 1.0], [0.0, 0.0], "positive sum of b"),
    ([1.0, -1.0], [1.0, 1.0], "values must be >= 0"),
    ([1.0, 1.0], [1.0, -0.5], "values must be >= 0"),
    ([[1.0, 1.0]], [[1.0, 1.0]], "1-D"),
    (1.0, 1.0, "1-D"),
])
def test_paired_ratio_rejects_bad_input(a: list[float], b: list[float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        paired_ratio(a, b)


@pytest.mark.parametrize("confidence", [0.0, 1.0, 1.5])
def test_the_confidence_must_lie_strictly_between_0_and_1(confidence: float) -> None:
    with pytest.raises(ValueError, match=rf"confidence must be in \(0, 1\) \(got {confidence}\)"):
        paired_ratio([1.0, 2.0], [1.0, 1.0], confidence=confidence)


def test_thrust_tasks_lead_with_the_delta_v_lost_and_v1_envs_are_judged_as_v0() -> None:
    for env_id in ("Burn-v0", "ThrustSteering-v1", "PitchProgram-v0"):
        assert headline_metrics(f"SloshGym/{env_id}")[0] == "delta_v_loss"
    for name in ("Pointing", "Burn", "ThrustSteering"):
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
