"""RLlib sampling throughput of one env runner: the native vector env vs Gymnasium's SyncVectorEnv.

    python benchmarks/bench_rllib.py [--envs 16 64 256] [--steps 20000] [--repeats 3]

For each number of sub-envs, one PPO algorithm per vectorisation (``vector_entry_point``: the
native batch; ``sync``: ``SyncVectorEnv`` of single envs) with one remote env runner (a Ray
actor); the env runner samples ``--steps`` env steps with the policy (exploration on) inside
the actor, timed there, so the figure is RLlib's sampling loop (env steps, module forward
passes, connectors, episode bookkeeping) without the transfer of the episodes. Prints the best
of ``--repeats`` per case, both vectorisations measured in the same run, alternating. Needs
the ``ray`` extra; uses 2 CPUs (the driver and the env runner).
"""

from __future__ import annotations

import argparse
import time

import slosh_gym  # noqa: F401  (registers the environments)
from agents.runs.run_config import load_run_config
from agents.training.rllib_engine import ppo_config

MODES = {"native": "vector_entry_point", "sync": "sync"}


def build(num_envs: int, mode: str):
    cfg = load_run_config("test_tiny_rllib", num_envs=num_envs)
    return ppo_config(cfg).env_runners(gym_env_vectorize_mode=MODES[mode]).build_algo()


def sample_seconds(algo, steps: int) -> float:
    """Wall time [s] of ``steps`` env steps sampled inside the (one) remote env runner."""

    def timed(runner) -> float:
        start = time.perf_counter()
        runner.sample(num_timesteps=steps, explore=True)
        return time.perf_counter() - start

    return algo.env_runner_group.foreach_env_runner(timed, local_env_runner=False)[0]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--envs", type=int, nargs="+", default=[16, 64, 256])
    p.add_argument("--steps", type=int, default=20_000)
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    print(f"ray {ray.__version__}: env steps/s sampled by one RLlib env runner (best of {args.repeats} x "
          f"{args.steps} steps), SloshGym/Pointing-v0 task pointing_easy")
    print(f"{'envs':>6} {'native':>10} {'sync':>10} {'native/sync':>12}")
    for n in args.envs:
        algos = {mode: build(n, mode) for mode in MODES}
        for algo in algos.values():
            sample_seconds(algo, min(args.steps, 2_000))  # compile, first episodes
        best = {mode: float("inf") for mode in MODES}
        for _ in range(args.repeats):
            for mode, algo in algos.items():
                best[mode] = min(best[mode], sample_seconds(algo, args.steps))
        rate = {mode: args.steps / t for mode, t in best.items()}
        print(f"{n:>6} {rate['native']:>10,.0f} {rate['sync']:>10,.0f} {rate['native'] / rate['sync']:>11.2f}x",
              flush=True)
        for algo in algos.values():
            algo.stop()
    ray.shutdown()


if __name__ == "__main__":
    main()
