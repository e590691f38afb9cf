"""An episode's success: final error and rate within bounds and no failure; on a nutation task the
nutation alone, since the transverse rate there is the nutation's own."""

from __future__ import annotations

from agents.evaluation.rollout import run_episodes
from agents.policies.factory import load_policy

SEEDS = [700, 701, 702]


def test_a_nutation_episode_succeeds_on_its_nutation_whatever_its_transverse_rate() -> None:
    rows, _ = run_episodes(load_policy("baseline:anc"), "SloshGym/SpinNutation-v0", SEEDS, {"max_episode_steps": 1500},
                           success={"error_deg": 1.0, "rate_deg_s": 0.05})
    for r in rows:  # 30 s: captured to a few tenths of a degree, its transverse rate far above 0.05 deg/s
        assert r["final_error_deg"] < 1.0 < 20.0 * r["final_rate_deg_s"]
        assert r["success"]
    strict, _ = run_episodes(load_policy("baseline:anc"), "SloshGym/SpinNutation-v0", SEEDS,
                             {"max_episode_steps": 1500}, success={"error_deg": 0.01, "rate_deg_s": 0.05})
    assert not any(r["success"] for r in strict)


def test_a_pointing_episode_needs_its_rate_within_the_bound_too() -> None:
    kwargs = {"task": "pointing_easy", "max_episode_steps": 30}
    loose, _ = run_episodes(load_policy("baseline:mrp_pd"), "SloshGym/Pointing-v0", SEEDS, kwargs,
                            success={"error_deg": 180.0, "rate_deg_s": 1000.0})
    assert all(r["success"] for r in loose)
    tight, _ = run_episodes(load_policy("baseline:mrp_pd"), "SloshGym/Pointing-v0", SEEDS, kwargs,
                            success={"error_deg": 180.0, "rate_deg_s": 1e-6})
    assert not any(r["success"] for r in tight)  # 6 s into a 20 deg slew: turning
