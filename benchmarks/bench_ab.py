"""Two source trees' compiled core, ns per RK4 step, timed in alternation (figures printed, never asserted).

    python benchmarks/bench_ab.py BEFORE_TREE AFTER_TREE [--rounds 60] [--steps 10000]

One worker process per tree (its root first on PYTHONPATH, so each imports its own slosh_gym and
numba cache) builds the cases below once; then the driver asks them in turn, A B B A ..., for one
timing of ``--steps`` RK4 steps of one case (the worker thread's CPU time). A change of load on a
shared machine hits both alike within ~10 ms, so the paired ratios (AFTER / BEFORE, round by
round) are steadier than best-of figures from separate runs (benchmarks/README.md). Prints per
case the best of each tree, the ratio of the bests and the median of the paired ratios.
Cases: a hub-only spacecraft, memo_test_case, geo_sat_2000kg idle and with its thrusters at
1e-4 throttle (fully coupled depletion terms), geo_sat_2000kg_wheels, kick_stage at 1e-4.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

CASES = ("hub_only", "memo_test_case", "geo_sat_2000kg", "geo_sat_2000kg_burning", "geo_sat_2000kg_wheels",
         "kick_stage_burning")


def worker(steps: int) -> None:
    """Serve timings: read a case name per line, print ns per RK4 step."""
    import numpy as np

    from slosh_gym.config import load_spacecraft_config, to_dict
    from slosh_gym.dynamics.integrator import rk4_run
    from slosh_gym.spacecraft import Spacecraft

    memo = to_dict(load_spacecraft_config("memo_test_case"))
    configs = {"hub_only": dict(memo, pendulums=[]), "memo_test_case": memo}
    spacecraft = {}
    for case in CASES:
        sc = Spacecraft(configs.get(case, case.removesuffix("_burning")))
        if case.endswith("_burning"):
            sc.set_inputs(throttle=np.full(len(sc.config.thrusters), 1e-4))
        rk4_run(sc.p, sc.ip, sc.x0.copy(), sc.u, 1e-3, 10, sc.scratch)
        spacecraft[case] = sc
    print("ready", flush=True)
    for line in sys.stdin:
        sc = spacecraft[line.strip()]
        x = sc.x0.copy()
        start = time.thread_time()
        rk4_run(sc.p, sc.ip, x, sc.u, 1e-3, steps, sc.scratch)
        print((time.thread_time() - start) / steps * 1e9, flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trees", nargs=2, metavar="TREE", help="the two repository roots: before, after")
    ap.add_argument("--rounds", type=int, default=60, help="paired timings per case (default 60)")
    ap.add_argument("--steps", type=int, default=10_000, help="RK4 steps per timing (default 10000)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.steps)
        return
    procs = []
    for tree in args.trees:
        env = dict(os.environ, PYTHONPATH=os.path.abspath(tree))
        proc = subprocess.Popen([sys.executable, os.path.abspath(__file__), *args.trees, "--worker", "--steps",
                                 str(args.steps)], cwd=tree, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                text=True)
        if proc.stdout is None or proc.stdout.readline().strip() != "ready":
            raise SystemExit(f"{tree}: the worker did not start")
        procs.append(proc)
    print(f"ns per RK4 step (thread CPU), {args.rounds} paired timings of {args.steps} steps; A = {args.trees[0]}, "
          f"B = {args.trees[1]}")
    for case in CASES:
        times: list[list[float]] = [[], []]
        for i in range(args.rounds):
            for k in ((0, 1) if i % 2 == 0 else (1, 0)):
                stdin, stdout = procs[k].stdin, procs[k].stdout
                assert stdin is not None and stdout is not None
                stdin.write(case + "\n")
                stdin.flush()
                times[k].append(float(stdout.readline()))
        ratios = [b / a for a, b in zip(*times, strict=True)]
        print(f"  {case:24s} best A {min(times[0]):6.0f}  B {min(times[1]):6.0f}  B/A of the bests "
              f"{min(times[1]) / min(times[0]):.3f}  median paired B/A {statistics.median(ratios):.3f}")
    for proc in procs:
        if proc.stdin is not None:
            proc.stdin.close()
        proc.wait()


if __name__ == "__main__":
    main()
