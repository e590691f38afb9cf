"""How much slosh costs the strongest classical baseline, per task (the README's table).

For each task, on the held-out seeds 10000 .. 10000 + N - 1 (the gain search uses 0 .. 9, 0 .. 19
or 0 .. 39, as each gain file says):

- best vs best: the best baseline tuned for the sloshing vehicle on the sloshing vehicle,
  against the best baseline tuned for the rigid equivalent on the rigid equivalent;
- same baseline: the sloshing vehicle's best baseline on both vehicles.

Both on replayed episodes (same target, initial state and randomised parameters, checked),
ratio of means slosh/rigid with a paired bootstrap 95 % CI (agents/evaluation/stats.py), settling to
``--tol-deg`` (default 0.1 deg). The best baselines and gain sets (``BEST``, shipped in
``configs/baselines/``) are the winners of benchmarks/tune_baselines.py.

    python benchmarks/slosh_vs_rigid.py --episodes 100
    python benchmarks/slosh_vs_rigid.py --episodes 100 --env SloshGym/PitchProgram-v0   # one task
    python benchmarks/slosh_vs_rigid.py --episodes 40 --env SloshGym/SpinNutation-v0    # ~25 min: 600 s episodes
"""

from __future__ import annotations

import argparse
import time

from agents.evaluation.rigid_reference import format_ratio_table, rigid_reference
from agents.policies.factory import load_policy

# task: env id, best baseline on the sloshing vehicle, best on the rigid equivalent
BEST = {
    "SloshGym/ThrustSteering-v0": ("baseline:mrp_pd_ff", "baseline:mrp_pd_ff@steering_rigid"),
    "SloshGym/PitchProgram-v0": ("baseline:mrp_pd_ff@pitch_slosh", "baseline:mrp_pd_ff@pitch_rigid"),
    "SloshGym/Burn-v0": ("baseline:mrp_pd_ff@burn_slosh", "baseline:mrp_pd_ff@burn_rigid"),
    "SloshGym/Pointing-v0": ("baseline:eigenaxis_slew", "baseline:eigenaxis_slew@pointing_rigid"),
    "SloshGym/SpinNutation-v0": ("baseline:anc", "baseline:anc@anc_rigid"),
}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=100, help="held-out episodes per task (default 100)")
    p.add_argument("--tol-deg", type=float, default=0.1, help="settling tolerance [deg] (default 0.1)")
    p.add_argument("--env", nargs="+", choices=sorted(BEST), default=list(BEST), help="tasks (default: all)")
    args = p.parse_args()
    seeds = list(range(10_000, 10_000 + args.episodes))
    for env_id in args.env:
        slosh_spec, rigid_spec = BEST[env_id]
        start = time.perf_counter()
        best = rigid_reference(load_policy(slosh_spec), env_id, seeds, rigid_policy=load_policy(rigid_spec),
                               settle_tol_deg=args.tol_deg)
        same = rigid_reference(load_policy(slosh_spec), env_id, seeds, settle_tol_deg=args.tol_deg)
        print(f"\n## {env_id}: {args.episodes} held-out seeds {seeds[0]}..{seeds[-1]}, settling to {args.tol_deg} deg "
              f"({time.perf_counter() - start:.0f} s)\n")
        print(f"best vs best: {slosh_spec} (sloshing) / {rigid_spec} (rigid)\n")
        print(format_ratio_table(best))
        print(f"\nsame baseline: {slosh_spec} on both\n")
        print(format_ratio_table(same))


if __name__ == "__main__":
    main()
