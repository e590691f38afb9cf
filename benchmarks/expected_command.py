"""What the expected-command deterministic action changes for the shipped models (no retraining).

For each shipped model, on held-out episodes (default seeds 50000..50099, the model cards'),
the same model with ``deterministic_action="mean"`` (the Gaussian's mean clipped to [-1, 1],
the earlier behaviour) and ``"expected"`` (the expected physical command,
``agents.policies.expected_command``; today's default), beside the task's strongest classical baseline
on the same episodes: mean / median / p90 of each headline metric, success, losses of control
(episodes ended by a termination other than the task's normal end), and paired ratios of means
with bootstrap 95 % CIs (``agents.evaluation.stats``).

    python benchmarks/expected_command.py                     # every shipped model, 100 episodes
    python benchmarks/expected_command.py burn_v1_ppo --episodes 20
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from agents.evaluation.comparison import Horizons, headline_metrics, metric_values, paired_table
from agents.evaluation.rollout import NORMAL_ENDS, run_episodes
from agents.policies.factory import load_policy, model_env
from agents.policies.sb3 import PPOPolicy
from slosh_gym.resources import shipped_models

# the strongest classical baseline of each task (benchmarks/slosh_vs_rigid.py, the model cards)
STRONGEST = {
    "SloshGym/Pointing-v0": "baseline:eigenaxis_slew",
    "SloshGym/Pointing-v1": "baseline:eigenaxis_slew",
    "SloshGym/Burn-v0": "baseline:mrp_pd_ff@burn_slosh",
    "SloshGym/Burn-v1": "baseline:mrp_pd_ff@burn_slosh",
    "SloshGym/ThrustSteering-v0": "baseline:mrp_pd_ff",
}


def _summary(rows: list[dict], metrics: tuple[str, ...], horizons: Horizons) -> str:
    cells = []
    for m in metrics:
        if m in rows[0]:
            v = metric_values(rows, m, horizons)
            cells.append(f"{np.mean(v):.4g} / {np.median(v):.4g} / {np.percentile(v, 90):.4g}")
    lost = sum(bool(r["termination"]) and r["termination"] not in NORMAL_ENDS for r in rows)
    success = np.mean([r["success"] for r in rows])
    return f"{success:.0%} | {lost} | " + " | ".join(cells)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("models", nargs="*", help="shipped model names (default: all)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=50_000, help="first held-out seed (default 50000)")
    args = p.parse_args()
    seeds = list(range(args.seed, args.seed + args.episodes))
    for name in args.models or shipped_models():
        env_id, env_kwargs = model_env(name)
        metrics = tuple(dict.fromkeys(("delta_v_direction_error_deg", *headline_metrics(env_id))))
        horizons = Horizons.for_env(env_id, env_kwargs)
        start = time.time()
        rows = {mode: run_episodes(PPOPolicy.load(name, deterministic_action=mode), env_id, seeds, env_kwargs)[0]
                for mode in ("mean", "expected")}
        baseline = STRONGEST[env_id]
        rows[baseline] = run_episodes(load_policy(baseline), env_id, seeds, env_kwargs)[0]
        shown = [m for m in metrics if m in rows["mean"][0]]
        print(f"\n## {name} ({env_id}, seeds {seeds[0]}..{seeds[-1]}, {time.time() - start:.0f} s)\n")
        print("| policy | success | losses of control | " + " | ".join(f"{m} (mean / median / p90)" for m in shown)
              + " |")
        print("| --- " * (3 + len(shown)) + "|")
        for label, r in rows.items():
            print(f"| {label} | {_summary(r, tuple(shown), horizons)} |")
        for a, b in (("expected", "mean"), ("expected", baseline)):
            table = paired_table(rows[a], rows[b], tuple(shown), horizons)
            print(f"\n{a} / {b}: " + ", ".join(f"{m} {r}" for m, r in table.items()))


if __name__ == "__main__":
    main()
