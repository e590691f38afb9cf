"""Training seeds of one run config against baselines, on held-out evaluation seeds.

Each RUN is a ``slosh-gym train`` output folder (one training seed). The script

- picks the median-seed run by the training objective as the training itself measured it (the
  mean return of the ``--model`` on the run config's own evaluation seeds: the last row of
  ``evaluations.csv`` for ``final``, ``best/eval.json`` for ``best``), so the held-out seeds
  below take no part in model selection;
- evaluates every run's ``--model`` (``final/``, the end of the schedule, or ``best/``, the
  training's pick by success rate and mean return) and each baseline on the held-out seeds
  ``--seed .. --seed + --episodes - 1`` of the env's default task (``--env-kwargs`` to change it);
- prints, per run, the training seed, wall time, success rate, the fraction of episodes whose
  final error is within ``--precision-deg``, and the mean of each of the env's headline metrics
  (``agents.evaluation.comparison.headline_metrics``: e.g. settling time, RMS and final error and
  propellant; ThrustSteering-v0's per-manoeuvre settling time and residual error); their mean
  and Student's t 95 % CI across training seeds; the same for each baseline; and the median-seed
  run against each baseline on the same episodes (ratio of means with a paired bootstrap 95 % CI,
  ``agents.evaluation.comparison``). Settling and success use ``--tol-deg`` (as ``slosh-gym evaluate``);
- draws the learning curves of every run (``evaluations.csv``) to ``--output``/learning_curves.png
  and writes the tables to ``--output``/study.md and study.json.

    python benchmarks/seed_study.py /work/runs/pointing_v1_ppo_s1 ... --baselines baseline:eigenaxis_slew \\
        baseline:mrp_pd --episodes 100 --seed 50000 --output /work/runs/pointing_v1_study
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.evaluation.comparison import Horizons, headline_metrics, metric_values, paired_table
from agents.evaluation.plots import plot_learning_curves
from agents.evaluation.rollout import DEFAULT_SUCCESS, run_episodes
from agents.policies.factory import load_policy
from agents.training.sweep_table import mean_ci95

# per-run columns besides the headline metrics: (key, header, format)
FIXED_COLUMNS = (("success_rate", "success", "{:.0%}"), ("within_precision", "final err <= precision", "{:.0%}"))
# the headline metrics' columns (agents.evaluation.comparison.headline_metrics): key -> (header, format);
# another metric is headed by its key
METRIC_COLUMNS = {
    "settling_time_s": ("mean settling [s]", "{:.1f}"),
    "rms_error_deg": ("mean RMS err [deg]", "{:.3f}"),
    "final_error_deg": ("mean final err [deg]", "{:.4f}"),
    "propellant_used_kg": ("mean propellant [kg]", "{:.3f}"),
    "delta_v_direction_error_deg": ("mean dV dir err [deg]", "{:.3f}"),
    "delta_v_loss": ("mean dV lost [fraction]", "{:.3g}"),
    "manoeuvre_settling_time_s": ("mean manoeuvre settling [s]", "{:.2f}"),
    "manoeuvre_residual_error_deg": ("mean residual err [deg]", "{:.4f}"),
    "programme_rms_error_deg": ("mean programme RMS err [deg]", "{:.4f}"),
    "programme_peak_error_deg": ("mean programme peak err [deg]", "{:.3f}"),
}


def columns(env_id: str) -> tuple[tuple[str, str, str], ...]:
    """The per-run columns for ``env_id``: FIXED_COLUMNS, then its headline metrics."""
    return FIXED_COLUMNS + tuple((m, *METRIC_COLUMNS.get(m, (f"mean {m}", "{:.4g}"))) for m in headline_metrics(env_id))


def episode_figures(rows: list[dict[str, Any]], horizons: Horizons, precision_deg: float,
                    metrics: tuple[str, ...]) -> dict[str, float]:
    """Success rate, the fraction of final errors within ``precision_deg`` and the mean of each
    metric (a settling that never came counts as the time left, ``agents.evaluation.comparison.metric_values``)."""
    final = np.array([r["final_error_deg"] for r in rows])
    return {"success_rate": float(np.mean([r["success"] for r in rows])),
            "within_precision": float(np.mean(final <= precision_deg)),
            **{m: float(metric_values(rows, m, horizons).mean()) for m in metrics}}


def training_return(run: Path, model: str) -> float:
    """The mean return of the run's ``model`` (final or best) on the training's evaluation seeds."""
    if model == "best":
        return float(json.loads((run / "best" / "eval.json").read_text())["mean_return"])
    return float(list(csv.DictReader(open(run / "evaluations.csv")))[-1]["mean_return"])


def median_run(runs: list[Path], model: str) -> Path:
    """The run whose ``training_return`` is the median (the lower middle one for an even count)."""
    returns = [training_return(r, model) for r in runs]
    return runs[int(np.argsort(returns)[(len(runs) - 1) // 2])]


def markdown(header: list[str], rows: list[list[str]]) -> str:
    return "\n".join(["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
                     + ["| " + " | ".join(r) + " |" for r in rows])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", type=Path, help="slosh-gym train output folders, one per training seed")
    p.add_argument("--baselines", nargs="+", required=True, help="baseline policy specs, e.g. baseline:mrp_pd")
    p.add_argument("--model", choices=("final", "best"), default="final", help="which model of each run (final)")
    p.add_argument("--episodes", type=int, default=100, help="held-out episodes (default 100)")
    p.add_argument("--seed", type=int, default=50_000, help="first held-out seed (default 50000)")
    p.add_argument("--env-kwargs", type=json.loads, default={}, help="task overrides as JSON (default: none)")
    p.add_argument("--precision-deg", type=float, default=0.01, help="precision column's bound [deg] (0.01)")
    p.add_argument("--tol-deg", type=float, default=DEFAULT_SUCCESS["error_deg"],
                   help="settling tolerance and success's final-error bound [deg] (1.0)")
    p.add_argument("--output", type=Path, required=True, help="folder for study.md, study.json and the PNG")
    args = p.parse_args()
    configs = [yaml.safe_load((r / "config.yaml").read_text()) for r in args.runs]
    env_id = configs[0]["env_id"]
    if any(c["env_id"] != env_id for c in configs):
        raise ValueError("runs: every run must train the same env_id")
    seeds = list(range(args.seed, args.seed + args.episodes))
    used = {s for c in configs for s in range(c["eval"]["seed"], c["eval"]["seed"] + c["eval"]["episodes"])}
    if used & set(seeds):
        raise ValueError(f"--seed: the held-out seeds overlap the runs' evaluation seeds {min(used)}..{max(used)}")
    if not args.tol_deg > 0.0:
        raise ValueError(f"--tol-deg: must be > 0 (got {args.tol_deg})")
    horizons = Horizons.for_env(env_id, args.env_kwargs)
    cols, metrics = columns(env_id), headline_metrics(env_id)
    success = {**DEFAULT_SUCCESS, "error_deg": args.tol_deg}

    def episodes(spec: str) -> list[dict[str, Any]]:
        return run_episodes(load_policy(spec), env_id, seeds, args.env_kwargs, success=success,
                            settle_tol_deg=args.tol_deg)[0]

    baseline_rows = {b: episodes(b) for b in args.baselines}
    per_run, rows_of = [], {}
    for run, cfg in zip(args.runs, configs, strict=True):
        rows_of[run] = episodes(str(run / args.model))
        info = json.loads((run / "run_info.json").read_text())
        per_run.append({"run": run.name, "training_seed": cfg["seed"], "wall_time_s": info["wall_time_s"],
                        "timesteps": info["timesteps"], "revision": info["git"]["revision"],
                        "dirty": info["git"]["dirty"],
                        **episode_figures(rows_of[run], horizons, args.precision_deg, metrics)})
    base = {b: episode_figures(rows, horizons, args.precision_deg, metrics) for b, rows in baseline_rows.items()}
    across = {k: mean_ci95([r[k] for r in per_run]) for k, _, _ in cols}
    chosen = median_run(args.runs, args.model)
    tables = {b: paired_table(rows_of[chosen], rows, metrics, horizons)
              for b, rows in baseline_rows.items()}

    fmt = {k: f for k, _, f in cols}
    head = ["run (training seed)", "wall time [s]", *[h.replace("precision", f"{args.precision_deg} deg")
                                                      for _, h, _ in cols]]
    lines = [[f"{r['run']} ({r['training_seed']})", f"{r['wall_time_s']:.0f}",
              *[fmt[k].format(r[k]) for k, _, _ in cols]] for r in per_run]
    lines.append(["mean, 95 % CI across seeds", f"{np.mean([r['wall_time_s'] for r in per_run]):.0f}",
                  *[f"{fmt[k].format(m)} +- {fmt[k].format(h)}" for k, (m, h) in across.items()]])
    lines += [[b, "-", *[fmt[k].format(figures[k]) for k, _, _ in cols]] for b, figures in base.items()]
    paired_head = ["metric", *[f"{chosen.name} / {b} (paired 95 % CI)" for b in args.baselines]]
    paired = [[m, *[str(tables[b][m]) for b in args.baselines]] for m in tables[args.baselines[0]]]
    text = (f"# {env_id}: {args.model}/ models of {len(per_run)} training seeds, "
            f"held-out seeds {seeds[0]}..{seeds[-1]}, settling and success to {args.tol_deg} deg\n\n"
            f"{markdown(head, lines)}\n\n"
            f"median-seed run (by its {args.model} model's training-evaluation return): {chosen.name}\n\n"
            f"{markdown(paired_head, paired)}\n")
    print(text)
    args.output.mkdir(parents=True, exist_ok=True)
    (args.output / "study.md").write_text(text)
    (args.output / "study.json").write_text(json.dumps(
        {"env_id": env_id, "held_out_seeds": [seeds[0], seeds[-1]], "tol_deg": args.tol_deg,
         "model": args.model, "baselines": base, "runs": per_run, "across_seeds": across, "median_run": chosen.name,
         "paired": {b: {m: vars(r) for m, r in t.items()} for b, t in tables.items()}}, indent=2))
    curves = {f"seed {cfg['seed']}": list(csv.DictReader(open(r / "evaluations.csv")))
              for r, cfg in zip(args.runs, configs, strict=True)}
    plot_learning_curves(curves, args.output / "learning_curves.png", title=f"{env_id}: PPO learning curves")


if __name__ == "__main__":
    main()
