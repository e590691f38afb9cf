"""Gain search for the strongest classical baselines, one vehicle at a time.

For a task and a vehicle (the sloshing spacecraft, or with ``--rigid`` its rigid equivalent)
this runs every candidate of the task's grid on the tuning seeds (0 .. N-1, never used for the
reported evaluations, which start at seed 10000) and prints one row per candidate, sorted by
the task's headline metric (after the number of failed episodes: ended by a rate limit or an
empty tank, and, where the task says ``require_success``, not ending within 1 deg and
0.05 deg/s of rest), then the best candidate's gains as YAML. The PD gains are set by a
loop bandwidth w_c [rad/s] and damping ratio z on the vehicle's largest nominal moment of
inertia I about the CoM (small-angle MRP sigma ~ angle / 4): K = 4 I w_c^2, P = 2 z I w_c.

    python benchmarks/tune_baselines.py steering            # ThrustSteering-v0, kick_stage
    python benchmarks/tune_baselines.py steering --rigid
    python benchmarks/tune_baselines.py pitch --seeds 20 [--rigid]  # PitchProgram-v0, kick_stage
    python benchmarks/tune_baselines.py burn [--rigid]      # Burn-v0, geo_sat_2000kg
    python benchmarks/tune_baselines.py pointing [--rigid]  # Pointing-v0, geo_sat_2000kg
    python benchmarks/tune_baselines.py spin --seeds 8 [--rigid]  # SpinNutation-v0, spin_stage (ANC)
    python benchmarks/tune_baselines.py spin_gyro --seeds 8       # the same with rate-gyro noise and bias walk

Settling times are to ``--tol-deg`` (default 0.1 deg). The spin task's grid is the ANC's phase window
and deadband (agents.baselines.nutation); a candidate fails an episode that terminates or whose nutation
exceeds 0.5 deg after the first 60 s (the capture), and the rest are sorted by propellant.
"""

from __future__ import annotations

import argparse
import itertools
import time
from typing import Any

import numpy as np

from agents.baselines.registry import make_baseline
from agents.evaluation.comparison import Horizons, headline_metrics, metric_values
from agents.evaluation.rollout import run_episodes
from agents.runs.envs import make_batch
from slosh_gym.spacecraft import Spacecraft

# task -> env id, env kwargs, baselines with their extra gain grids, PD grid, fixed gains
TASKS: dict[str, dict[str, Any]] = {
    "steering": {
        "env_id": "SloshGym/ThrustSteering-v0", "kwargs": {},
        "baselines": {"mrp_pd_ff": {}, "mrp_pd_ff_zv": {"shaper_frequency_scale": (0.9, 1.0, 1.1)},
                      "mrp_pd_ff_zvd": {"shaper_frequency_scale": (1.0,)}},
        "bandwidth": (0.5, 0.7, 0.85, 1.0, 1.2), "damping": (0.8, 1.0),
        # the allocator reaches 144 N m in pitch/yaw: the torque limit is searched, not assumed
        "torque_limit": (79.0, 110.0, 140.0),
        "fixed": {"thrusters": True, "gyroscopic": True},
    },
    "pitch": {  # the thrust baselines track the programme's commanded rate (rate feed-forward, on by default)
        "env_id": "SloshGym/PitchProgram-v0", "kwargs": {},
        "baselines": {"mrp_pd_ff": {}, "mrp_pd_ff_zv": {"shaper_frequency_scale": (1.0,)},
                      "mrp_pd_ff_zvd": {"shaper_frequency_scale": (1.0,)}},
        "bandwidth": (0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0), "damping": (0.8, 1.0),
        "torque_limit": (79.0, 140.0),
        "fixed": {"thrusters": True, "gyroscopic": True},
        # the burn must end on the programme's last direction, at rest: a candidate that wins the
        # RMS by swinging the slosh mass and ends the burn still turning is no flight controller
        "require_success": True,
    },
    "burn": {
        "env_id": "SloshGym/Burn-v0", "kwargs": {},
        "baselines": {"mrp_pd_ff": {}, "mrp_pd_ff_zv": {"shaper_frequency_scale": (1.0,)}},
        "bandwidth": (0.6, 1.2, 1.6, 2.0, 2.5, 3.0, 4.0, 5.0), "damping": (0.8, 1.0),
        "torque_limit": (9.0, 18.0),  # geo_sat_2000kg's RCS: 18 N m per axis
        "fixed": {"thrusters": True, "gyroscopic": True},
    },
    "pointing": {
        "env_id": "SloshGym/Pointing-v0", "kwargs": {},
        "baselines": {"mrp_pd": {}, "eigenaxis_slew": {"slew_rate_deg_s": (None, 2.0),
                                                      "slew_accel_fraction": (0.8, 0.95)}},
        "bandwidth": (0.12, 0.16, 0.22, 0.3, 0.4), "damping": (0.8, 1.0),
        "fixed": {"gyroscopic": True},
    },
    "spin": {
        "env_id": "SloshGym/SpinNutation-v0", "kwargs": {},
        "anc": {"anc_window_deg": (10.0, 20.0, 45.0, 60.0), "anc_on_deg": (0.15, 0.25, 0.45),
                "anc_off_deg": (0.05, 0.1, 0.2, 0.4)},
        "capture_s": 60.0, "peak_deg": 0.5,
    },
}
# the spin task with a MEMS-class rate gyro's errors (configs/tasks/spin_nutation_gyro.yaml): the same grid
TASKS["spin_gyro"] = {**TASKS["spin"], "kwargs": {"task": "spin_nutation_gyro"}}
SHAPED = ("mrp_pd_ff_zv", "mrp_pd_ff_zvd")  # shaping needs a slosh mode: not candidates on a rigid vehicle


def candidates(task: dict[str, Any], inertia: float, rigid: bool):
    """(baseline name, gains) of the task's grid."""
    for name, extra in task["baselines"].items():
        if rigid and name in SHAPED:
            continue
        keys = list(extra)
        for wc, z, limit, *values in itertools.product(task["bandwidth"], task["damping"],
                                                       task.get("torque_limit", (None,)), *extra.values()):
            gains = {**task["fixed"], "K": round(4.0 * inertia * wc * wc, 1), "P": round(2.0 * z * inertia * wc, 1),
                     **({} if limit is None else {"thruster_max_torque": limit}),
                     **dict(zip(keys, values, strict=True))}
            yield name, {"bandwidth": wc, "damping": z, **gains}


def tune_anc(task: dict[str, Any], kwargs: dict[str, Any], seeds: list[int]) -> None:
    """The ANC grid (``task["anc"]``, off below on) on the seeds: failed episodes, then propellant."""
    env_id, grid = task["env_id"], task["anc"]
    rows = []
    start = time.perf_counter()
    for values in itertools.product(*grid.values()):
        gains = dict(zip(grid, values, strict=True))
        if gains["anc_off_deg"] >= gains["anc_on_deg"]:
            continue
        episodes, trajectories = run_episodes(make_baseline("anc", gains), env_id, seeds, kwargs, record=True)
        after = [t.attitude_error_deg[t.time >= task["capture_s"]] for t in trajectories]
        peaks = [float(a.max()) for a in after]
        failed = sum(bool(m["termination"]) or p >= task["peak_deg"] for m, p in zip(episodes, peaks, strict=True))
        rows.append((failed, float(np.mean([m["propellant_used_kg"] for m in episodes])), gains,
                     float(np.mean([m["rms_error_deg"] for m in episodes])), max(peaks)))
    rows.sort(key=lambda r: (r[0], r[1]))
    print("| " + " | ".join([*grid, "failed", "propellant_used_kg", "rms_error_deg",
                             f"peak after {task['capture_s']:g} s [deg]"]) + " |\n|" + "---|" * (len(grid) + 4))
    for failed, prop, gains, rms, peak in rows:
        cells = [*gains.values(), failed, f"{prop:.4g}", f"{rms:.4g}", f"{peak:.3f}"]
        print("| " + " | ".join(str(c) for c in cells) + " |")
    print(f"\nbest: baseline:anc ({len(rows)} candidates, {time.perf_counter() - start:.0f} s)")
    for k, v in rows[0][2].items():
        print(f"{k}: {v}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("task", choices=sorted(TASKS))
    p.add_argument("--rigid", action="store_true", help="tune for the rigid equivalent (slosh: false)")
    p.add_argument("--seeds", type=int, default=10, help="tuning seeds 0 .. N-1 (default 10)")
    p.add_argument("--tol-deg", type=float, default=0.1, help="settling tolerance [deg] (default 0.1)")
    args = p.parse_args()
    task = TASKS[args.task]
    env_id, kwargs = task["env_id"], {**task["kwargs"], **({"slosh": False} if args.rigid else {})}
    if "anc" in task:
        print(f"{env_id} {'rigid' if args.rigid else 'slosh'}: ANC, seeds 0..{args.seeds - 1}; sorted by failed "
              f"episodes, then propellant (mean over the seeds)")
        tune_anc(task, kwargs, list(range(args.seeds)))
        return
    env = make_batch(env_id, 1, kwargs)
    inertia = float(np.linalg.eigvalsh(Spacecraft(env.model.spacecraft_config).mass_properties()["I_sc_C"]).max())
    horizons = Horizons.of(env.task)
    env.close()
    metrics = headline_metrics(env_id)
    seeds = list(range(args.seeds))
    print(f"{env_id} {'rigid' if args.rigid else 'slosh'}: I = {inertia:.0f} kg m^2, seeds 0..{args.seeds - 1}, "
          f"settling to {args.tol_deg} deg; sorted by {metrics[0]} (mean over the seeds)")
    rows = []
    start = time.perf_counter()
    for name, gains in candidates(task, inertia, args.rigid):
        pd = {k: v for k, v in gains.items() if k not in ("bandwidth", "damping")}
        episodes, _ = run_episodes(make_baseline(name, pd), env_id, seeds, kwargs, settle_tol_deg=args.tol_deg)
        failed = sum((bool(m["termination"]) and m["termination"] != "burn_complete")
                     or (task.get("require_success", False) and not m["success"]) for m in episodes)
        means = [float(np.mean(metric_values(episodes, m, horizons))) for m in metrics]
        rows.append((failed, means[0], name, gains, means))
    rows.sort(key=lambda r: (r[0], r[1]))
    extra = sorted({k for _, _, _, g, _ in rows for k in g} - {"bandwidth", "damping", "K", "P"} - set(task["fixed"]))
    head = ["baseline", "w_c", "z", "K", "P", *extra, "failed", *metrics]
    print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    for failed, _, name, g, means in rows:
        cells = [name, g["bandwidth"], g["damping"], g["K"], g["P"], *[g.get(k, "-") for k in extra], failed,
                 *[f"{v:.4g}" for v in means]]
        print("| " + " | ".join(str(c) for c in cells) + " |")
    _, _, name, best, _ = rows[0]
    print(f"\nbest: baseline:{name} ({len(rows)} candidates, {time.perf_counter() - start:.0f} s)")
    for k, v in best.items():
        if k not in ("bandwidth", "damping"):
            print(f"{k}: {'null' if v is None else str(v).lower() if isinstance(v, bool) else v}")


if __name__ == "__main__":
    main()
