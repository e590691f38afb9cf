"""Cost per call of the RCS allocator (slosh_gym.allocation.allocate), for the 12-thruster RCS of
``kick_stage`` and ``geo_sat_2000kg``, against two references measured in the same run: one
``env.step`` of the task that flies the preset with zero action (the env's step budget) and
scipy's HiGHS solving the same two linear programmes (``scipy.optimize.linprog``; needs the
``dev`` extra). Commands are random torques, a third of them outside the envelope.

    python benchmarks/bench_allocation.py [--calls 5000] [--repeats 5]

Prints the best of the repeats per call in microseconds and the ratios.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import gymnasium as gym
import numpy as np

import slosh_gym  # noqa: F401  (registers the envs)
from slosh_gym.allocation import allocate, propellant_rates, rcs_torque_matrix, torque_envelope
from slosh_gym.config import load_spacecraft_config
from slosh_gym.spacecraft import Spacecraft

CASES = {"kick_stage": "SloshGym/ThrustSteering-v0", "geo_sat_2000kg": "SloshGym/Pointing-v1"}


def best_per_call(fn: Callable[[int], object], calls: int, repeats: int) -> float:
    """Best of ``repeats`` runs of ``calls`` calls, seconds per call."""
    fn(0)  # compile / warm up
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for i in range(calls):
            fn(i)
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def measure(preset: str, env_id: str, calls: int, repeats: int) -> tuple[float, float, float]:
    """(allocate, HiGHS, env.step) seconds per call for one preset."""
    from scipy.optimize import linprog

    cfg = load_spacecraft_config(preset)
    rcs = [t for t in cfg.thrusters if t.name.startswith("rcs_")]
    r_C = Spacecraft(cfg).mass_properties()["r_CB_B"]
    B, cost = rcs_torque_matrix(rcs, r_C), propellant_rates(rcs)
    reach = torque_envelope(rcs, r_C).min(axis=1)
    rng = np.random.default_rng(0)
    commands = rng.uniform(-1.0, 1.0, (calls, 3)) * reach * rng.choice([0.5, 1.5], (calls, 1), p=[2 / 3, 1 / 3])
    n = len(rcs)

    def highs(i: int) -> None:
        L = commands[i]
        s = linprog(np.r_[np.zeros(n), -1.0], A_eq=np.c_[B, -L], b_eq=np.zeros(3),
                    bounds=[(0, 1)] * (n + 1), method="highs").x[n]
        linprog(cost, A_eq=B, b_eq=s * L, bounds=[(0, 1)] * n, method="highs")

    env = gym.make(env_id)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape, dtype=np.float32)

    def step(i: int) -> None:
        if env.step(zero)[2:4] != (False, False):
            env.reset(seed=i)

    return (best_per_call(lambda i: allocate(B, commands[i], cost), calls, repeats),
            best_per_call(highs, max(calls // 10, 1), repeats), best_per_call(step, calls, repeats))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--calls", type=int, default=5000)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    print("| preset | allocate [us] | HiGHS [us] | env.step [us] | allocate / env.step | HiGHS / allocate |")
    print("|---|---|---|---|---|---|")
    for preset, env_id in CASES.items():
        t_alloc, t_highs, t_step = measure(preset, env_id, args.calls, args.repeats)
        print(f"| {preset} | {t_alloc * 1e6:.1f} | {t_highs * 1e6:.0f} | {t_step * 1e6:.1f} ({env_id}) | "
              f"{t_alloc / t_step:.2f} | {t_highs / t_alloc:.0f} |")


if __name__ == "__main__":
    main()
