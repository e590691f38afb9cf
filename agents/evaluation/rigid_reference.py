"""The slosh/rigid comparison on replayed episodes.

``rigid_reference`` runs one policy on the same seeds twice: on the task as configured and on
its rigid equivalent (``slosh: false``: every slosh mass locked at its rest position, with the
same mass properties at every fill), after checking that both vehicles start every episode
identically (target, attitude, rates, observation, randomised hub, thrust and propellant), and
compares them on the task's headline metrics (``agents.evaluation.comparison``).

    slosh-gym evaluate baseline:mrp_pd --rigid-reference --episodes 100 --output eval/
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from agents.evaluation.comparison import Horizons, headline_metrics, metric_values, paired_table
from agents.evaluation.plots import plot_comparison
from agents.evaluation.rollout import run_episodes
from agents.policies.factory import load_policy
from agents.policies.interface import Policy
from agents.runs.envs import make_batch
from slosh_gym.dynamics import layout as L
from slosh_gym.envs import kernels as K
from slosh_gym.envs import records


def _episode_starts(env: Any) -> dict[str, np.ndarray]:
    """What must be equal at the start of each replayed episode, per sub-env."""
    m = env.model
    observed = [m.observation.slice(e.name) for e in m.observation.entries if not e.privileged]
    thrust = m.max_thrust(env.P)
    propellant = np.array([K.propellant_total(env.P[i], m.ip, env.X[i]) for i in range(env.num_envs)])
    starts = {"observation": np.concatenate([env.OBS[:, s] for s in observed], axis=1).astype(float),
              "attitude": env.X[:, L.X_SIGMA_BN:L.X_OMEGA_BN_B + 3], "hub": env.P[:, :L.P_HUB_SIZE],
              "thrust": thrust, "propellant": propellant}
    # every episode value but the CoM velocities, which include the swinging slosh masses' share
    starts.update({name: env.EP[name].reshape(env.num_envs, -1) for name in records.EPISODE_FIELDS
                   if name not in records.SLOSH_DEPENDENT_EPISODE_FIELDS})
    return starts


def check_same_episodes(env_id: str, seeds: list[int], env_kwargs: dict[str, Any],
                        rigid_kwargs: dict[str, Any]) -> Horizons:
    """Raise ``ValueError`` unless both configurations start every seed's episode alike; return
    the task's settling horizons."""
    starts = []
    for kwargs in (env_kwargs, rigid_kwargs):
        env = make_batch(env_id, len(seeds), kwargs)
        env.reset(seed=seeds)
        starts.append(_episode_starts(env))
        horizons = Horizons.of(env.task)
        env.close()
    for key, value in starts[0].items():
        bad = ~np.isclose(value, starts[1][key], rtol=1e-12, atol=1e-12).reshape(len(seeds), -1).all(axis=1)
        if bad.any():
            raise ValueError(f"rigid reference: the {key} at reset differs for seeds "
                             f"{[seeds[i] for i in np.flatnonzero(bad)][:5]} (the two vehicles do not replay the "
                             f"same episodes)")
    return horizons


def rigid_reference(policy: Policy, env_id: str, seeds: list[int], env_kwargs: dict[str, Any] | None = None,
                    metrics: tuple[str, ...] | None = None, rigid_policy: Policy | None = None,
                    settle_tol_deg: float | None = None, record: bool = False) -> dict[str, Any]:
    """Run ``policy`` on the configured task and ``rigid_policy`` (default: the same) on its
    rigid equivalent over the same seeds, settling to ``settle_tol_deg`` (default: the rollouts'
    1 deg); return {"ratios": {metric: PairedRatio slosh/rigid}, "slosh", "rigid": per-episode
    rows, "horizons", "metrics", "settle_tol_deg", "trajectories": {"slosh", "rigid"} (empty
    lists unless ``record``)}."""
    kwargs = dict(env_kwargs or {})
    rigid = {**kwargs, "slosh": False}
    horizons = check_same_episodes(env_id, seeds, kwargs, rigid)
    slosh_rows, slosh_trajs = run_episodes(policy, env_id, seeds, kwargs, record=record, settle_tol_deg=settle_tol_deg)
    rigid_rows, rigid_trajs = run_episodes(rigid_policy or policy, env_id, seeds, rigid, record=record,
                                           settle_tol_deg=settle_tol_deg)
    metrics = metrics or headline_metrics(env_id)
    table = paired_table(slosh_rows, rigid_rows, metrics, horizons)
    return {"ratios": table, "slosh": slosh_rows, "rigid": rigid_rows, "horizons": horizons, "metrics": metrics,
            "settle_tol_deg": settle_tol_deg, "trajectories": {"slosh": slosh_trajs, "rigid": rigid_trajs}}


def _mean(values: np.ndarray) -> float:
    return float(np.mean(values)) if values.size else math.nan


def format_ratio_table(result: dict[str, Any], labels: tuple[str, str] = ("slosh", "rigid")) -> str:
    """Markdown: per metric, both runs' means and the paired ratio with its 95 % CI."""
    a, b = labels
    lines = [f"| metric | {a} mean | {b} mean | {a}/{b} [95 % CI] |", "|---|---|---|---|"]
    for key, ratio in result["ratios"].items():
        ma = _mean(metric_values(result[a], key, result["horizons"]))
        mb = _mean(metric_values(result[b], key, result["horizons"]))
        lines.append(f"| {key} | {ma:.4g} | {mb:.4g} | {ratio} |")
    return "\n".join(lines)


def write_rigid_reference(result: dict[str, Any], out: Path, name: str, plots: bool = True) -> list[Path]:
    """rigid_reference_<name>.md (the table), .json (ratios and every episode) and, with
    ``plots``, .png (slosh against rigid on the headline metrics, paired per seed)."""
    out.mkdir(parents=True, exist_ok=True)
    md, js = out / f"rigid_reference_{name}.md", out / f"rigid_reference_{name}.json"
    md.write_text(format_ratio_table(result) + "\n")
    js.write_text(json.dumps({"ratios": {k: vars(v) for k, v in result["ratios"].items()},
                              "slosh": result["slosh"], "rigid": result["rigid"]}, indent=1, default=float))
    if not plots:
        return [md, js]
    runs = {run: (result[run], result["trajectories"][run]) for run in ("slosh", "rigid")}
    png = plot_comparison(runs, out / f"rigid_reference_{name}.png", result["metrics"], result["horizons"],
                          reference="rigid", settle_tol_deg=result["settle_tol_deg"],
                          title=f"{name}: sloshing vehicle vs its rigid equivalent (slosh: false)")
    return [md, js, png]


def report_rigid_reference(policies: list[str | Policy], env_id: str, env_kwargs: dict[str, Any], seeds: list[int],
                           output_dir: str | Path | None, names: list[str] | None = None,
                           settle_tol_deg: float | None = None, plots: bool = True) -> dict[str, Any]:
    """``slosh-gym evaluate --rigid-reference``: rigid_reference for each policy, printed and
    (output_dir not None) written, with the figure if ``plots``; returns {policy name: result}."""
    results = {}
    for k, spec in enumerate(policies):
        policy = load_policy(spec) if isinstance(spec, str) else spec
        name = names[k] if names and k < len(names) else policy.name
        result = rigid_reference(policy, env_id, seeds, env_kwargs, settle_tol_deg=settle_tol_deg,
                                 record=plots and output_dir is not None)
        print(f"{name} on {env_id}: slosh/rigid over {len(seeds)} replayed episodes (ratio of means, paired "
              f"bootstrap 95 % CI; settling to {settle_tol_deg or 1.0} deg)")
        print(format_ratio_table(result))
        if output_dir is not None:
            write_rigid_reference(result, Path(output_dir), name, plots)
        results[name] = result
    return results
