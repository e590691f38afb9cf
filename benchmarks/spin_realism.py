"""What SloshGym/SpinNutation-v0's optional realism costs the classical ANC on the sloshing vehicle.

For each condition (``CONDITIONS``: rate-gyro errors, a minimum impulse bit) the ANC flies the
held-out seeds 10000 .. 10000 + N - 1 with it and without it; the episodes are the same draws
(the gyro's noise key is each reset's last draw, so every other draw is unchanged). Per metric:
mean with / mean without, a paired bootstrap 95 % CI (agents/evaluation/stats.py); the peak nutation after
the first 60 s (the tuning's capture) is reported too. ``--policy`` flies the conditions
(default: the shipped ANC, ``baseline:anc``); the reference without realism always flies
``baseline:anc``.

    python benchmarks/spin_realism.py --episodes 40                       # every condition, shipped gains
    python benchmarks/spin_realism.py --episodes 40 --conditions gyro --policy baseline:anc@anc_gyro
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from agents.evaluation.comparison import Horizons, headline_metrics, metric_values, paired_table
from agents.evaluation.rollout import run_episodes
from agents.evaluation.stats import paired_ratio
from agents.policies.factory import load_policy

ENV_ID = "SloshGym/SpinNutation-v0"
REFERENCE = "baseline:anc"
CAPTURE_S = 60.0
# the shipped tasks of each condition (configs/tasks/): a MEMS-class rate gyro (white noise 0.05 deg/s
# per 20 ms sample, a bias random walk of 5e-4 deg/s/sqrt(s)); a minimum impulse bit of 0.05 N s
CONDITIONS: dict[str, dict[str, Any]] = {"gyro": {"task": "spin_nutation_gyro"}, "mib": {"task": "spin_nutation_mib"}}


def fly(spec: str, seeds: list[int], kwargs: dict[str, Any]) -> tuple[list[dict[str, Any]], np.ndarray]:
    """Per-episode metrics and each episode's peak nutation after the capture [deg]."""
    rows, trajectories = run_episodes(load_policy(spec), ENV_ID, seeds, kwargs, record=True)
    return rows, np.array([t.attitude_error_deg[t.time >= CAPTURE_S].max() for t in trajectories])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=40, help="held-out episodes (default 40)")
    p.add_argument("--conditions", nargs="+", choices=sorted(CONDITIONS), default=list(CONDITIONS))
    p.add_argument("--policy", default=REFERENCE, help=f"policy with the realism on (default {REFERENCE})")
    args = p.parse_args()
    seeds = list(range(10_000, 10_000 + args.episodes))
    horizons = Horizons.for_env(ENV_ID)
    metrics = headline_metrics(ENV_ID)
    start = time.perf_counter()
    ideal, ideal_peak = fly(REFERENCE, seeds, {})
    for name in args.conditions:
        real, real_peak = fly(args.policy, seeds, CONDITIONS[name])
        print(f"\n## {name} {CONDITIONS[name]}: {args.policy} with it / {REFERENCE} without, {args.episodes} "
              f"held-out seeds {seeds[0]}..{seeds[-1]} ({time.perf_counter() - start:.0f} s)\n")
        print("| metric | with | without | with/without [95 % CI] |\n|---|---|---|---|")
        for key, ratio in paired_table(real, ideal, metrics, horizons).items():
            print(f"| {key} | {np.mean(metric_values(real, key, horizons)):.4g} | "
                  f"{np.mean(metric_values(ideal, key, horizons)):.4g} | {ratio} |")
        print(f"| peak nutation after {CAPTURE_S:g} s [deg] | {real_peak.mean():.4g} | {ideal_peak.mean():.4g} | "
              f"{paired_ratio(real_peak, ideal_peak)} |")
        ended = [r["termination"] for r in real if r["termination"]]
        print(f"\nterminated: {len(ended)} of {args.episodes} {sorted(set(ended))}")


if __name__ == "__main__":
    main()
