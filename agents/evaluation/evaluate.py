"""Evaluation: K seeded episodes of one or more policies (saved PPO models or baselines) on the
same seeds; metrics tables (CSV and JSON), a printed summary and PNG plots.

    slosh-gym evaluate pointing_ppo baseline:mrp_pd --episodes 100 --seed 10000 --output eval/

Per-episode metrics (``<policy>_episodes.csv``): return, final and RMS attitude error,
settling time (the time after which the error stays <= the tolerance; NaN if it never does),
success (final error <= 1 deg and final rate <= 0.05 deg/s, not terminated), propellant used,
peak slosh angle, peak rate; for Burn-v0 also delta-V achieved and its direction error; for
ThrustSteering-v0 the headline metrics per manoeuvre (``agents.evaluation.manoeuvres``: settling time
after each commanded step, residual error before the next) and their means; for
PitchProgram-v0 also the programme's RMS and peak thrust-axis error while it runs.
``summary.csv``/``summary.json`` aggregate them per policy; ``episode_<policy>_seed<s>.png``
show chosen episodes, ``comparison.png`` the policies on the task's headline metrics
(paired per seed against the first baseline, ``agents.evaluation.plots.plot_comparison``).

The env: ``--env``/``--env-kwargs``, else the first PPO model's training config
(``config.yaml`` beside the model), else ``SloshGym/Pointing-v0`` with its default task.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

from agents.baselines.mrp import MRPFeedback
from agents.evaluation.rollout import DEFAULT_SUCCESS, run_episodes, summarize
from agents.policies.factory import load_policy, resolve_env
from agents.policies.interface import Policy
from agents.runs.run_files import check_evaluation_folder
from slosh_gym.checks import check_int

SUMMARY_COLUMNS = [
    ("success_rate", "success", "{:.0%}"),
    ("mean_final_error_deg", "final err [deg]", "{:.3f}"),
    ("median_final_error_deg", "median final err", "{:.3f}"),
    ("mean_rms_error_deg", "RMS err [deg]", "{:.2f}"),
    ("mean_final_rate_deg_s", "final rate [deg/s]", "{:.4f}"),
    ("median_settling_time_s", "settling [s]", "{:.1f}"),
    ("settled_fraction", "settled", "{:.0%}"),
    ("mean_propellant_used_kg", "propellant [kg]", "{:.3f}"),
    ("mean_peak_slosh_deg", "peak slosh [deg]", "{:.1f}"),
    ("mean_peak_rate_deg_s", "peak rate [deg/s]", "{:.2f}"),
    ("mean_return", "return", "{:.1f}"),
    ("mean_delta_v_achieved", "dV [m/s]", "{:.3f}"),
    ("mean_delta_v_direction_error_deg", "dV dir err [deg]", "{:.3f}"),
    ("mean_delta_v_loss", "dV loss", "{:.4%}"),
    ("median_manoeuvre_settling_time_s", "manoeuvre settling [s]", "{:.1f}"),
    ("manoeuvre_settled_fraction", "manoeuvres settled", "{:.0%}"),
    ("mean_manoeuvre_residual_error_deg", "residual err [deg]", "{:.3f}"),
    ("mean_programme_rms_error_deg", "programme RMS err [deg]", "{:.3f}"),
    ("mean_programme_peak_error_deg", "programme peak err [deg]", "{:.3f}"),
]


def format_table(summaries: dict[str, dict[str, float]]) -> str:
    """A plain-text table, one row per policy."""
    cols = [(k, h, f) for k, h, f in SUMMARY_COLUMNS if any(k in s for s in summaries.values())]
    head = ["policy", *[h for _, h, _ in cols]]
    rows = [[name, *[("-" if k not in s or (isinstance(s[k], float) and math.isnan(s[k])) else f.format(s[k]))
                     for k, _, f in cols]] for name, s in summaries.items()]
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]

    def line(r: list[str]) -> str:
        cells = zip(r, widths, strict=True)
        return "  ".join(str(c).rjust(w) if i else str(c).ljust(w) for i, (c, w) in enumerate(cells))
    return "\n".join([line(head), line(["-" * w for w in widths]), *[line(r) for r in rows]])


def markdown_table(summaries: dict[str, dict[str, float]]) -> str:
    cols = [(k, h, f) for k, h, f in SUMMARY_COLUMNS if any(k in s for s in summaries.values())]
    out = ["| policy | " + " | ".join(h for _, h, _ in cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for name, s in summaries.items():
        cells = [("-" if k not in s or (isinstance(s[k], float) and math.isnan(s[k])) else f.format(s[k]))
                 for k, _, f in cols]
        out.append(f"| {name} | " + " | ".join(c.replace("%", " %") for c in cells) + " |")
    return "\n".join(out)


def _plot_comparison(results: dict[str, tuple[list[dict[str, Any]], list[Any]]], reference: str | None,
                     env_id: str, env_kwargs: dict[str, Any], out: Path, success: dict[str, float]) -> Path:
    """comparison.png: the policies on ``env_id``'s headline metrics, paired against ``reference``."""
    from agents.evaluation.comparison import Horizons, headline_metrics
    from agents.evaluation.plots import plot_comparison

    return plot_comparison(results, out / "comparison.png", headline_metrics(env_id),
                           Horizons.for_env(env_id, env_kwargs), reference=reference, success=success,
                           settle_tol_deg=success["error_deg"], title=f"{' vs '.join(results)} on {env_id}")


def evaluate(policies: list[str | Policy], episodes: int = 100, seed: int = 10_000, env_id: str | None = None,
             env_kwargs: dict[str, Any] | None = None, output_dir: str | Path | None = "eval",
             plot_episodes: int | list[int] = 2, plots: bool = True, success: dict[str, float] | None = None,
             names: list[str] | None = None, verbose: bool = True, overwrite: bool = False) -> dict[str, Any]:
    """Evaluate each policy on seeds ``seed .. seed + episodes - 1``; write the files into
    ``output_dir`` (None: nothing written; a non-empty folder only with ``overwrite``, which
    replaces its evaluation files) and return {"summaries", "episodes", "files"}."""
    check_int("episodes", episodes, 1)
    if not policies:
        raise ValueError("policies: name at least one policy")
    success = {**DEFAULT_SUCCESS, **(success or {})}
    specs = [p if isinstance(p, str) else None for p in policies]
    env_id, env_kwargs = resolve_env([s for s in specs if s], env_id, env_kwargs)
    seeds = list(range(seed, seed + episodes))
    out = Path(output_dir) if output_dir is not None else None
    earlier = check_evaluation_folder(out, overwrite) if out else []
    loaded = [load_policy(p) if isinstance(p, str) else p for p in policies]  # every spec checked first
    if out:
        for path in earlier:  # --overwrite: the earlier evaluation's files go only now
            path.unlink()
        out.mkdir(parents=True, exist_ok=True)
    chosen = list(range(plot_episodes)) if isinstance(plot_episodes, int) else list(plot_episodes)
    results: dict[str, tuple[list[dict[str, Any]], list[Any]]] = {}
    files: list[str] = []
    reference = None  # the paired view's reference: the first baseline, else the first policy
    for k, pol in enumerate(loaded):
        name = names[k] if names and k < len(names) else pol.name
        base, j = name, 2
        while name in results:
            name, j = f"{base}_{j}", j + 1
        metrics, trajs = run_episodes(pol, env_id, seeds, env_kwargs, record=bool(out and plots), success=success)
        results[name] = (metrics, trajs)
        if reference is None and isinstance(pol, MRPFeedback):
            reference = name
        if out:
            path = out / f"{name}_episodes.csv"
            with open(path, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(metrics[0]))
                w.writeheader()
                w.writerows(metrics)
            files.append(str(path))
            if plots:
                from agents.evaluation.plots import plot_episode

                for i in chosen:
                    if i < len(trajs):
                        tr = trajs[i]
                        files.append(str(plot_episode(tr, out / f"episode_{name}_seed{tr.seed}.png",
                                                      title=f"{name} on {env_id}, seed {tr.seed}")))
    summaries = {name: summarize(m) for name, (m, _) in results.items()}
    if out:
        (out / "summary.json").write_text(json.dumps({
            "env_id": env_id, "env_kwargs": env_kwargs, "seeds": [seeds[0], seeds[-1]], "success": success,
            "policies": {n: {"spec": s if isinstance(s, str) else repr(s), **summaries[n]}
                         for n, s in zip(results, policies, strict=True)},
            "episodes": {n: m for n, (m, _) in results.items()}}, indent=1, default=float))
        keys = sorted({k for s in summaries.values() for k in s})
        with open(out / "summary.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["policy", *keys])
            for n, s in summaries.items():
                w.writerow([n, *[s.get(k, "") for k in keys]])
        (out / "summary.md").write_text(markdown_table(summaries) + "\n")
        files += [str(out / "summary.json"), str(out / "summary.csv"), str(out / "summary.md")]
        if plots:
            files.append(str(_plot_comparison(results, reference, env_id, env_kwargs, out, success)))
    if verbose:
        print(f"{env_id} {env_kwargs or ''}: {episodes} episodes, seeds {seeds[0]}..{seeds[-1]}; success = final "
              f"error <= {success['error_deg']} deg and rate <= {success['rate_deg_s']} deg/s")
        print(format_table(summaries))
        if out:
            print(f"wrote {len(files)} files to {out}/")
    return {"summaries": summaries, "episodes": {n: m for n, (m, _) in results.items()},
            "trajectories": {n: t for n, (_, t) in results.items()}, "files": files, "env_id": env_id,
            "env_kwargs": env_kwargs}
