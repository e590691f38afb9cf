"""Speed of the environments, with the figures of issue 4 in one run.

    .venv/bin/python benchmarks/bench_envs.py            # PYTHONPATH=. if not installed

1. ``env.step`` of SloshGym/Pointing-v0 (``gym.make``, default config) against Gymnasium's
   Pendulum-v1 ``env.step`` (also ``gym.make``), random actions, resets included;
   target: at most 2x Pendulum-v1's time.
2. env-steps/s of the native vector env at 64, 256 and 1024 envs, random actions,
   autoresets included; target: >= 100,000 at 256 envs on 2 cores.
3. For context: reset time, and the energy drift of one zero-action default episode without
   slosh damping (the accuracy of the default control period and integrator step).

Every figure is the best of several repeats (the least disturbed by other load); the two
single-env figures are taken in turn, so a change of load hits both.
"""

from __future__ import annotations

import copy
import os
import time

import gymnasium as gym
import numba
import numpy as np

import slosh_gym  # noqa: F401  (registers the environments)
from slosh_gym.config import load_spacecraft_config, to_dict
from slosh_gym.envs import PointingEnv

REPEATS = 3


def best(run, repeats: int = REPEATS) -> float:
    """The smallest of several timings [s]."""
    return min(run() for _ in range(repeats))


def step_timer(env: gym.Env, n: int):
    """A function timing n env.step calls (resets included) [s per step]."""
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, (n, *env.action_space.shape)).astype(np.float32)
    for a in actions[:200]:  # warm up
        env.step(a)

    def run() -> float:
        start = time.perf_counter()
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
        return (time.perf_counter() - start) / n

    return run


def step_times(envs: dict[str, gym.Env], n: int = 10_000, repeats: int = 5) -> dict[str, float]:
    """Best seconds per env.step of each env, the envs timed in turn (so load changes hit all)."""
    timers = {name: step_timer(env, n) for name, env in envs.items()}
    times = {name: [] for name in envs}
    for _ in range(repeats):
        for name, run in timers.items():
            times[name].append(run())
    return {name: min(t) for name, t in times.items()}


def vector_rate(num_envs: int, env_steps: int = 400_000) -> float:
    """env-steps/s of the native vector env."""
    envs = gym.make_vec("SloshGym/Pointing-v0", num_envs=num_envs)
    envs.reset(seed=0)
    steps = max(100, env_steps // num_envs)
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, (16, *envs.action_space.shape)).astype(np.float32)
    for k in range(20):
        envs.step(actions[k % 16])

    def run() -> float:
        start = time.perf_counter()
        for k in range(steps):
            envs.step(actions[k % 16])
        return time.perf_counter() - start

    return num_envs * steps / best(run)


def reset_time(n: int = 2000) -> float:
    env = PointingEnv()
    env.reset(seed=0)

    def run() -> float:
        start = time.perf_counter()
        for _ in range(n):
            env.reset()
        return (time.perf_counter() - start) / n

    return best(run)


def episode_drift() -> dict[str, float]:
    """Relative energy / angular momentum change over 600 zero-action steps, no damping."""
    cfg = copy.deepcopy(to_dict(load_spacecraft_config("geo_sat_2000kg")))
    for pend in cfg["pendulums"]:
        pend["damping"] = 0.0
    cfg["initial_state"].update(r_BN_N=[100.0, 200.0, -50.0], v_BN_N=[1.0, -0.5, 0.2])
    env = PointingEnv(spacecraft=cfg)
    env.reset(seed=1)
    before = env.spacecraft.energy_momentum()
    for _ in range(600):
        env.step(np.zeros(3))
    after = env.spacecraft.energy_momentum()
    return {k: float(np.linalg.norm(np.asarray(after[k]) - before[k]) / np.linalg.norm(before[k]))
            for k in ("rot_energy", "rot_ang_mom_C_N", "orb_energy", "orb_ang_mom_N")}


def main() -> None:
    task = PointingEnv().task
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; control_period "
          f"{task.control_period} s, integrator_dt {task.integrator_dt} s ({task.substeps} RK4 step per env "
          f"step)")
    times = step_times({"pointing": gym.make("SloshGym/Pointing-v0"), "pendulum": gym.make("Pendulum-v1"),
                        "unwrapped": gym.make("SloshGym/Pointing-v0").unwrapped})
    pointing, pendulum = times["pointing"], times["pendulum"]
    print(f"Pointing-v0 env.step: {pointing * 1e6:6.1f} us   (unwrapped {times['unwrapped'] * 1e6:.1f} us)")
    print(f"Pendulum-v1 env.step: {pendulum * 1e6:6.1f} us")
    verdict = "meets" if pointing <= 2.0 * pendulum else "misses"
    print(f"ratio: {pointing / pendulum:.2f}x Pendulum-v1 ({verdict} the <= 2x target)")
    rates = {}
    for n in (64, 256, 1024):
        rates[n] = vector_rate(n)
        print(f"native vector env, {n:4d} envs: {rates[n]:9,.0f} env-steps/s   ({numba.get_num_threads()} "
              f"{numba.threading_layer()} threads)")
    verdict = "meets" if rates[256] >= 100_000 else "misses"
    print(f"256 envs: {verdict} the >= 100,000 env-steps/s target")
    print(f"reset (randomised spacecraft + initial state): {reset_time() * 1e6:.0f} us")
    drift = episode_drift()
    print("zero-action default episode (120 s) without damping, relative drift: "
          + ", ".join(f"{k} {v:.1e}" for k, v in drift.items()))


if __name__ == "__main__":
    main()
