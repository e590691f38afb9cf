"""``slosh-gym simulate``: integrate a spacecraft config and report what a GNC engineer checks
first — energy and momentum conservation, mass properties, propellant — optionally with plots."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from slosh_gym.spacecraft import Spacecraft

QUANTITIES = ("orb_energy", "rot_energy", "orb_ang_mom_N", "rot_ang_mom_C_N", "lin_mom_N")


def relative_change(before: dict[str, Any], after: dict[str, Any]) -> dict[str, float]:
    """Max over components of |after - before| / |before| (0 where before is 0)."""
    out = {}
    for key in QUANTITIES:
        a, b = np.atleast_1d(before[key]), np.atleast_1d(after[key])
        scale = np.where(a == 0.0, 1.0, np.abs(a))
        out[key] = float(np.max(np.abs(b - a) / scale))
    return out


def simulate(config: Any, duration: float, dt: float, torque_B: Any = None, throttle: Any = None,
             samples: int = 200, progress: bool = False) -> dict[str, Any]:
    """Run the config for ``duration`` s with constant inputs; time histories at ``samples``
    points plus the worst relative drift of each conserved quantity."""
    sc = Spacecraft(config)
    sc.set_inputs(torque_B=torque_B, throttle=throttle)
    n_total = int(round(duration / dt))
    chunk = max(1, n_total // samples)
    e0 = sc.energy_momentum()
    hist: dict[str, list] = {k: [] for k in ("t", "omega_BN_B", "sigma_BN", "slosh", "propellant", "rot_energy")}
    worst = {k: 0.0 for k in QUANTITIES}
    iterator = range(0, n_total, chunk)
    if progress:
        from tqdm import tqdm

        iterator = tqdm(iterator, unit="chunk", desc=f"simulating {duration:g} s")
    start = time.perf_counter()
    for done in iterator:
        sc.step(dt, min(chunk, n_total - done))
        e = sc.energy_momentum()
        drift = relative_change(e0, e)
        worst = {k: max(worst[k], drift[k]) for k in QUANTITIES}
        hist["t"].append(sc.time)
        hist["omega_BN_B"].append(sc.omega_BN_B)
        hist["sigma_BN"].append(sc.sigma_BN)
        hist["slosh"].append(sc.slosh_positions()[0])
        hist["propellant"].append(sc.propellant_masses())
        hist["rot_energy"].append(e["rot_energy"])
    wall = time.perf_counter() - start
    return {
        "spacecraft": sc.config.name,
        "forced": bool(np.any(sc.u != 0.0)),
        "duration_s": duration,
        "dt_s": dt,
        "rk4_steps": n_total,
        "wall_s": wall,
        "max_relative_drift": worst,
        "final_mass_properties": {k: np.asarray(v).tolist() for k, v in sc.mass_properties().items()},
        "history": {k: np.asarray(v) for k, v in hist.items()},
    }


def plot(result: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = result["history"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    ax[0, 0].plot(h["t"], np.degrees(h["omega_BN_B"]))
    ax[0, 0].set(title="body rates", xlabel="t [s]", ylabel="omega_BN_B [deg/s]")
    ax[0, 0].legend(["b1", "b2", "b3"])
    if h["slosh"].size:
        rods = h["slosh"] / np.linalg.norm(h["slosh"], axis=2, keepdims=True)
        cosang = np.clip(np.einsum("tjk,jk->tj", rods, rods[0]), -1.0, 1.0)
        ax[0, 1].plot(h["t"], np.degrees(np.arccos(cosang)))
    ax[0, 1].set(title="slosh rods: angle from their start direction (in B)", xlabel="t [s]", ylabel="[deg]")
    if result["forced"] or h["rot_energy"][0] == 0.0:
        ax[1, 0].plot(h["t"], h["rot_energy"])
        ax[1, 0].set(title="rotational energy", xlabel="t [s]", ylabel="rot_energy [J]")
    else:
        ax[1, 0].plot(h["t"], h["rot_energy"] / h["rot_energy"][0] - 1.0)
        ax[1, 0].set(title="rotational energy (zero input: conserved)", xlabel="t [s]", ylabel="relative change [-]")
    if h["propellant"].size:
        ax[1, 1].plot(h["t"], h["propellant"])
    else:
        ax[1, 1].text(0.5, 0.5, "no tanks", ha="center", va="center", transform=ax[1, 1].transAxes)
    ax[1, 1].set(title="propellant per tank", xlabel="t [s]", ylabel="[kg]")
    fig.suptitle(f"{result['spacecraft']}: {result['duration_s']:g} s at dt = {result['dt_s']:g} s")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("spacecraft", help="preset name (e.g. memo_test_case, geo_sat_2000kg) or YAML path")
    p.add_argument("--duration", type=float, default=30.0, help="simulated time [s] (default 30)")
    p.add_argument("--dt", type=float, default=1e-3, help="RK4 step [s] (default 1e-3)")
    p.add_argument("--torque", type=float, nargs=3, metavar=("L1", "L2", "L3"), help="constant body torque [N m]")
    p.add_argument("--throttle", type=float, nargs="+", help="constant throttle per thruster in [0, 1]")
    p.add_argument("--plot", type=Path, help="write a PNG of rates, slosh, energy and propellant")
    p.add_argument("--json", type=Path, help="write the summary as JSON")


def run(args: argparse.Namespace) -> int:
    res = simulate(args.spacecraft, args.duration, args.dt, args.torque, args.throttle, progress=True)
    print(f"{res['spacecraft']}: {res['rk4_steps']} RK4 steps of {res['dt_s']:g} s in {res['wall_s']:.3f} s wall")
    note = " (inputs applied: not conserved, shown for reference)" if res["forced"] else ""
    print(f"max relative drift over the run{note}:")
    for k, v in res["max_relative_drift"].items():
        print(f"  {k:<17s} {v:.3e}")
    mp = res["final_mass_properties"]
    print(f"final mass {mp['mass']:.3f} kg, CoM r_CB_B = {np.round(mp['r_CB_B'], 6).tolist()} m")
    if args.plot:
        plot(res, args.plot)
        print(f"wrote {args.plot}")
    if args.json:
        summary = {k: v for k, v in res.items() if k != "history"}
        args.json.write_text(json.dumps(summary, indent=2))
        print(f"wrote {args.json}")
    return 0
