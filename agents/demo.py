"""``slosh-gym demo``: the main job of the README — the shipped PPO pointing controller against
the MRP PD baseline and the strongest classical baseline (the rate-limited eigenaxis slew with
PD tracking) on the same seeded episodes of SloshGym/Pointing-v0 (default
spacecraft and task: slosh and domain randomisation on). Writes the metrics (CSV, JSON,
Markdown), episode plots and the comparison figure, and prints the summary table."""

from __future__ import annotations

import argparse
from pathlib import Path


def demo_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="slosh-gym demo", description=__doc__)
    p.add_argument("--episodes", type=int, default=100,
                   help="seeded episodes per controller (default 100, the README table; ~10 s)")
    p.add_argument("--seed", type=int, default=10_000, help="first seed (default 10000, as in the README table)")
    p.add_argument("--output", type=Path, default=Path("outputs/demo"), help="output folder (default outputs/demo)")
    p.add_argument("--model", default="pointing_ppo",
                   help="PPO model folder or shipped model name (default: the shipped pointing_ppo)")
    return p


def main_demo(argv: list[str] | None = None) -> int:
    args = demo_parser().parse_args(argv)
    from agents.evaluation.evaluate import evaluate

    print(f"evaluating {args.model}, the MRP PD and eigenaxis-slew baselines on {args.episodes} seeded episodes")
    evaluate([str(args.model), "baseline:mrp_pd", "baseline:eigenaxis_slew"], episodes=args.episodes, seed=args.seed,
             output_dir=args.output, names=["ppo", "mrp_pd", "eigenaxis_slew"], overwrite=True)
    return 0
