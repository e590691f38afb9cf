"""The benchmark: algorithms x tasks x training seeds, scored against classical control.

    slosh-gym benchmark BENCHMARK.yaml|NAME [--output DIR] [--address auto|HOST:PORT] [--no-train]

A benchmark file (``configs/benchmarks/test_tiny_benchmark.yaml`` documents every
field) lists tasks. Each task names the sweep that trains its arms (``agents.training.sweep``: a base run
config, a grid over fields such as ``algorithm`` and ``residual.baseline``, the training seeds),
or lists already trained ``arms`` (label -> one policy spec per training seed), and names its
``reference``, the strongest classical baseline. Training runs through the sweep machinery, so
it runs locally or on a Ray cluster (``--address``) and is resumable: a task whose sweep has
state in the output folder is resumed, its finished trials never trained again.

Every arm's ``best/`` policy of each training seed, the zero-action policy (``zero``: nothing
commanded; the engine of a thrust task still burns) and the reference are evaluated on the same
held-out episodes (``evaluation``: seeds disjoint from training and its model selection). Per task
and training seed the score is normalised, for the task's headline metric m (lower is better;
default ``agents.evaluation.comparison.headline_metrics``'s first):

    score = (mean m of zero - mean m of the arm) / (mean m of zero - mean m of the reference)

0 is the zero-action policy, 1 the reference; above 1 beats it. Across tasks the scores are
aggregated with rliable (interquartile mean, median, mean, optimality gap, and the probability
of improving on the reference, each with a stratified bootstrap 95 % CI). An arm with a single
training seed is marked as a pilot. Per task the table gives the metric's mean / median / p90,
success, losses of control (episodes ended by a termination other than the task's normal end,
counted apart), the paired ratio of means against the reference with its bootstrap 95 % CI
(``agents.evaluation.stats``) and the propellant ratio. Output::

    DIR/benchmark.md, benchmark.json   the tables and every per-episode value behind them
    DIR/benchmark.png                  the aggregate scores with their CIs (rliable)
    DIR/tasks/<task>/                  each task's sweep (results.csv, trials/, tune/)
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
from pathlib import Path
from typing import Any

import numpy as np

from agents.evaluation.comparison import Horizons, headline_metrics, metric_values
from agents.evaluation.rollout import NORMAL_ENDS, run_episodes
from agents.evaluation.stats import paired_ratio
from agents.training.sweep_table import label
from slosh_gym.resources import read_config, shipped_configs

BENCHMARK_DEFAULTS: dict[str, Any] = {
    "name": "benchmark",
    "description": "",
    "tasks": {},  # task label -> TASK_DEFAULTS
    "evaluation": {"episodes": 100, "seed": 60_000},  # held-out episodes of every policy
    "bootstrap_reps": 2_000,  # rliable's stratified bootstrap resamples
    "output_dir": "runs/benchmark",
}
TASK_DEFAULTS: dict[str, Any] = {
    "sweep": None,  # the sweep that trains this task's arms (a path or a shipped name)
    "arms": None,  # or: arm label -> [policy spec per training seed] (already trained)
    "env_id": None,  # default: the sweep's base run config's
    "env_kwargs": None,
    "reference": None,  # the strongest classical baseline's spec (required)
    "metric": None,  # the headline metric (lower is better); default: the env's first headline metric
}
ZERO = "zero"
AGGREGATES = ("iqm", "median", "mean", "optimality_gap")


def load_benchmark(path: str | Path | dict[str, Any]) -> dict[str, Any]:
    """The benchmark file merged over the defaults; every task checked (its sweep or arms, its
    env, reference and metric) before anything runs: ``ValueError`` naming the field."""
    from agents.policies.factory import load_policy
    from agents.runs.envs import make_batch
    from agents.runs.run_config import load_run_config
    from agents.training.sweep import load_sweep

    raw = path if isinstance(path, dict) else read_config(path, "benchmarks", "benchmark", "benchmark") or {}
    unknown = sorted(set(raw) - set(BENCHMARK_DEFAULTS))
    if unknown:
        raise ValueError(f"{path}: unknown benchmark fields {unknown} (known: {sorted(BENCHMARK_DEFAULTS)})")
    bench = {**copy.deepcopy(BENCHMARK_DEFAULTS), **copy.deepcopy(raw)}
    bench["evaluation"] = {**BENCHMARK_DEFAULTS["evaluation"], **(raw.get("evaluation") or {})}
    if not isinstance(bench["tasks"], dict) or not bench["tasks"]:
        raise ValueError("tasks: must map task labels to their sweep (or arms) and reference (got none)")
    for name, given in bench["tasks"].items():
        where = f"tasks.{name}"
        if not isinstance(given, dict):
            raise ValueError(f"{where}: must be a mapping (got {given!r})")
        bad = sorted(set(given) - set(TASK_DEFAULTS))
        if bad:
            raise ValueError(f"{where}: unknown fields {bad} (known: {sorted(TASK_DEFAULTS)})")
        task = {**TASK_DEFAULTS, **given}
        if (task["sweep"] is None) == (task["arms"] is None):
            raise ValueError(f"{where}: give exactly one of sweep (to train the arms) and arms (trained policies)")
        if task["sweep"] is not None:
            sweep = load_sweep(task["sweep"])
            base = load_run_config(sweep["base"], **{k: v for k, v in sweep["overrides"].items()
                                                      if k in ("env_id", "env_kwargs")})
            task["env_id"] = task["env_id"] or base["env_id"]
            task["env_kwargs"] = base["env_kwargs"] if task["env_kwargs"] is None else task["env_kwargs"]
        else:
            if not isinstance(task["arms"], dict) or not all(isinstance(v, list) and v for v in task["arms"].values()):
                raise ValueError(f"{where}.arms: must map arm labels to lists of policy specs (got {task['arms']!r})")
            if task["env_id"] is None:
                raise ValueError(f"{where}.env_id: required with arms")
        task["env_kwargs"] = dict(task["env_kwargs"] or {})
        if task["reference"] is None:
            raise ValueError(f"{where}.reference: required (the strongest classical baseline's spec)")
        try:
            load_policy(task["reference"])
            env = make_batch(task["env_id"], 1, task["env_kwargs"], where=f"{where}.env_kwargs")
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
        env.close()
        task["metric"] = task["metric"] or headline_metrics(task["env_id"])[0]
        bench["tasks"][name] = task
    return bench


def _arms_from_sweep(folder: Path) -> dict[str, list[tuple[int, str]]]:
    """Arm label -> [(training seed, best policy folder)] from a finished sweep's results.csv."""
    configurations = json.loads((folder / "configurations.json").read_text())  # config_id -> its fields
    arms: dict[str, list[tuple[int, str]]] = {}
    with open(folder / "results.csv", newline="") as f:
        for row in csv.DictReader(f):
            arm = label(configurations[row["config_id"]])
            arms.setdefault(arm, []).append((int(row["seed"]), str(Path(row["run"]) / "best")))
    return {k: sorted(v) for k, v in arms.items()}


def train_arms(bench: dict[str, Any], out: Path, address: str | None) -> None:
    """Run (or resume) each task's sweep into ``out/tasks/<task>``."""
    from agents.training.sweep import run_sweep

    for name, task in bench["tasks"].items():
        if task["sweep"] is not None:
            folder = out / "tasks" / name
            run_sweep(task["sweep"], resume=(folder / "tune").is_dir(), address=address, output_dir=folder)


def _episodes(spec: str, task: dict[str, Any], seeds: list[int]) -> list[dict[str, Any]]:
    from agents.policies.factory import load_policy

    return run_episodes(load_policy(spec, task["env_id"]), task["env_id"], seeds, task["env_kwargs"])[0]


def evaluate_task(name: str, task: dict[str, Any], seeds: list[int], out: Path) -> dict[str, Any]:
    """Every arm (each training seed), the zero policy and the reference on ``seeds``: per policy
    the headline metric, propellant, success and termination of each episode."""
    arms = ({k: list(enumerate(v)) for k, v in task["arms"].items()} if task["arms"] is not None
            else _arms_from_sweep(out / "tasks" / name))
    horizons = Horizons.for_env(task["env_id"], task["env_kwargs"])

    def record(spec: str) -> dict[str, Any]:
        rows = _episodes(spec, task, seeds)
        return {"spec": spec, "metric": metric_values(rows, task["metric"], horizons).tolist(),
                "propellant_kg": [r["propellant_used_kg"] for r in rows], "success": [r["success"] for r in rows],
                "termination": [r["termination"] for r in rows]}

    result = {"env_id": task["env_id"], "metric": task["metric"], "reference": task["reference"],
              ZERO: record(ZERO), "ref": record(task["reference"]), "arms": {}}
    for arm, runs in arms.items():
        result["arms"][arm] = {str(seed): record(spec) for seed, spec in runs}
    return result


def normalised_score(values: list[float], zero: list[float], reference: list[float]) -> float:
    """(mean zero - mean values) / (mean zero - mean reference): 0 zero-action, 1 the reference."""
    gap = float(np.mean(zero) - np.mean(reference))
    if gap <= 0.0:
        raise ValueError(f"the reference ({np.mean(reference):.4g}) must do better than the zero-action policy "
                         f"({np.mean(zero):.4g}) on the headline metric for a normalised score")
    return float((np.mean(zero) - np.mean(values)) / gap)


def score_matrix(results: dict[str, Any]) -> dict[str, np.ndarray]:
    """Arm -> (training seeds, tasks) normalised scores, for the arms every task has with the same
    number of seeds (rliable's layout); the zero policy and the reference as one-row arms."""
    tasks = list(results)
    arms = set.intersection(*(set(results[t]["arms"]) for t in tasks))
    out = {}
    for arm in sorted(arms):
        counts = {len(results[t]["arms"][arm]) for t in tasks}
        if len(counts) != 1:
            continue
        cols = []
        for t in tasks:
            r = results[t]
            cols.append([normalised_score(run["metric"], r[ZERO]["metric"], r["ref"]["metric"])
                         for run in r["arms"][arm].values()])
        out[arm] = np.array(cols, dtype=float).T
    return out


def aggregate(scores: dict[str, np.ndarray], reps: int, seed: int = 0) -> dict[str, dict[str, Any]]:
    """rliable's aggregates of each arm's scores with stratified bootstrap 95 % CIs, and the
    probability of improvement over the reference (score 1 in every task)."""
    from rliable import library as rly
    from rliable import metrics

    def aggregates(x: np.ndarray) -> np.ndarray:
        return np.array([metrics.aggregate_iqm(x), metrics.aggregate_median(x), metrics.aggregate_mean(x),
                         metrics.aggregate_optimality_gap(x)])

    def state() -> np.random.RandomState:  # rliable takes numpy's legacy generator; seeded: reproducible CIs
        return np.random.RandomState(seed)  # noqa: NPY002

    points, intervals = rly.get_interval_estimates(scores, aggregates, reps=reps, random_state=state())
    pairs = {arm: (x, np.ones_like(x)) for arm, x in scores.items()}
    p_points, p_intervals = rly.get_interval_estimates(pairs, metrics.probability_of_improvement, reps=reps,
                                                       random_state=state())
    out: dict[str, dict[str, Any]] = {}
    for arm in scores:
        out[arm] = {name: {"value": float(points[arm][k]), "low": float(intervals[arm][0, k]),
                           "high": float(intervals[arm][1, k])} for k, name in enumerate(AGGREGATES)}
        out[arm]["p_improvement"] = {"value": float(p_points[arm]), "low": float(np.ravel(p_intervals[arm])[0]),
                                     "high": float(np.ravel(p_intervals[arm])[1])}
        out[arm]["seeds"] = int(scores[arm].shape[0])
    return out


def _lost(termination: list[str]) -> int:
    return sum(bool(t) and t not in NORMAL_ENDS for t in termination)


def task_table(name: str, r: dict[str, Any]) -> list[str]:
    """Markdown rows of one task: zero, reference and every arm (its seeds pooled)."""
    m = r["metric"]
    lines = [f"### {name} ({r['env_id']}; {m}, lower is better; reference `{r['reference']}`)", "",
             f"| policy | seeds | score | success | losses of control | {m} mean / median / p90 | "
             f"/ reference [95 % CI] | propellant / reference |", "| --- " * 8 + "|"]

    def row(label_: str, runs: list[dict[str, Any]], trained: bool = True) -> str:
        values = np.concatenate([run["metric"] for run in runs])
        ref = np.tile(r["ref"]["metric"], len(runs))
        prop, ref_prop = np.concatenate([run["propellant_kg"] for run in runs]), np.tile(r["ref"]["propellant_kg"],
                                                                                         len(runs))
        scores = [normalised_score(run["metric"], r[ZERO]["metric"], r["ref"]["metric"]) for run in runs]
        ratio = paired_ratio(values, ref) if ref.sum() > 0 else None
        prop_ratio = f"x{prop.sum() / ref_prop.sum():.2f}" if ref_prop.sum() > 0 else "-"
        success = np.mean(np.concatenate([run["success"] for run in runs]))
        lost = sum(_lost(run["termination"]) for run in runs)
        seeds = (f"{len(runs)}" + (" (pilot)" if len(runs) == 1 else "")) if trained else "-"
        return (f"| {label_} | {seeds} | {np.mean(scores):.3f} | {success:.0%} | {lost} | {np.mean(values):.4g} / "
                f"{np.median(values):.4g} / {np.percentile(values, 90):.4g} | {ratio or '-'} | {prop_ratio} |")

    lines.append(row("zero action", [r[ZERO]], trained=False))
    lines.append(row(f"reference `{r['reference']}`", [r["ref"]], trained=False))
    lines += [row(arm, list(runs.values())) for arm, runs in r["arms"].items()]
    return lines


def report(bench: dict[str, Any], results: dict[str, Any], summary: dict[str, Any]) -> str:
    ev = bench["evaluation"]
    last = ev["seed"] + ev["episodes"] - 1
    lines = [f"# Benchmark {bench['name']}", "", f"Held-out episodes: seeds {ev['seed']}..{last} for every policy; "
             "normalised score 0 = zero action, 1 = the task's reference.", "",
             "## Aggregate over tasks (rliable, stratified bootstrap 95 % CI)", "",
             "| arm | seeds | IQM | median | mean | optimality gap | P(improvement over reference) |",
             "| --- " * 7 + "|"]
    for arm, agg in summary.items():
        cells = [f"{agg[k]['value']:.3f} [{agg[k]['low']:.3f}, {agg[k]['high']:.3f}]"
                 for k in (*AGGREGATES, "p_improvement")]
        seeds = f"{agg['seeds']}" + (" (pilot)" if agg["seeds"] == 1 else "")
        lines.append(f"| {arm} | {seeds} | " + " | ".join(cells) + " |")
    for name, r in results.items():
        lines += ["", *task_table(name, r)]
    return "\n".join(lines) + "\n"


def plot(summary: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arms = list(summary)
    fig, axes = plt.subplots(1, len(AGGREGATES), figsize=(3.2 * len(AGGREGATES), 0.6 * len(arms) + 1.6))
    for ax, key in zip(np.atleast_1d(axes), AGGREGATES, strict=True):
        for k, arm in enumerate(arms):
            a = summary[arm][key]
            ax.plot([a["low"], a["high"]], [k, k], lw=6, alpha=0.5, solid_capstyle="butt")
            ax.plot([a["value"]], [k], "k|", ms=14)
        ax.set_yticks(range(len(arms)), arms if key == AGGREGATES[0] else [""] * len(arms))
        ax.axvline(1.0 if key != "optimality_gap" else 0.0, color="0.6", ls="--", lw=1)
        ax.set_title(key.replace("_", " "))
        ax.set_xlabel("normalised score")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_benchmark(path: str | Path | dict[str, Any], output_dir: str | Path | None = None, address: str | None = None,
                  train: bool = True) -> Path:
    """Train (unless ``train`` is False), evaluate and aggregate; return the output folder."""
    bench = load_benchmark(path)
    out = Path(output_dir or bench["output_dir"]).resolve()
    if train:
        train_arms(bench, out, address)
    ev = bench["evaluation"]
    seeds = list(range(int(ev["seed"]), int(ev["seed"]) + int(ev["episodes"])))
    results = {name: evaluate_task(name, task, seeds, out) for name, task in bench["tasks"].items()}
    scores = score_matrix(results)
    summary = aggregate(scores, int(bench["bootstrap_reps"])) if scores else {}
    out.mkdir(parents=True, exist_ok=True)
    (out / "benchmark.json").write_text(json.dumps({"benchmark": bench, "results": results, "aggregate": summary,
                                                    "scores": {k: v.tolist() for k, v in scores.items()}},
                                                   indent=1, default=float))
    (out / "benchmark.md").write_text(report(bench, results, summary))
    if summary:
        plot(summary, out / "benchmark.png")
    return out


def benchmark_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="slosh-gym benchmark", description=__doc__.split("\n\n")[2],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="example:\n  slosh-gym benchmark test_tiny_benchmark --output runs/bench_tiny")
    p.add_argument("benchmark", help="benchmark YAML or the name of a shipped one ("
                                     f"{', '.join(shipped_configs('benchmarks'))}; test_tiny_benchmark.yaml documents "
                                     "every field)")
    p.add_argument("--output", help="output folder (default: the file's output_dir)")
    p.add_argument("--address", help="Ray cluster for the training sweeps (auto | HOST:PORT; default: this machine)")
    p.add_argument("--no-train", action="store_true", help="evaluate what the sweeps (or arms) hold; train nothing")
    return p


def main_benchmark(argv: list[str] | None = None) -> int:
    args = benchmark_parser().parse_args(argv)
    out = run_benchmark(args.benchmark, args.output, args.address, train=not args.no_train)
    print((out / "benchmark.md").read_text())
    print(f"outputs in {out}")
    return 0
