"""The sweep's tables: per configuration, the mean and 95 % confidence interval across training
seeds of every evaluation metric (Student's t interval, ``mean +- t(0.975, n-1) s / sqrt(n)``
with the sample standard deviation ``s`` of the n seeds' values; no interval for one seed)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

# the evaluation metrics the tables carry (agents.evaluation.rollout.summarize), in display order
METRICS = ("success_rate", "mean_final_error_deg", "median_final_error_deg", "mean_rms_error_deg",
           "mean_final_rate_deg_s", "median_settling_time_s", "mean_propellant_used_kg", "mean_peak_slosh_deg",
           "mean_return", "mean_delta_v_achieved", "mean_delta_v_direction_error_deg")


def mean_ci95(values: list[float]) -> tuple[float, float]:
    """(mean, half-width of the 95 % t interval; NaN for fewer than 2 finite values)."""
    from scipy.stats import t

    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if x.size == 0:
        return float("nan"), float("nan")
    if x.size < 2:
        return float(x.mean()), float("nan")
    return float(x.mean()), float(t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))


def summarize_sweep(rows: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per configuration: its fields, its seeds and {metric: {"mean", "ci95", "values"}}."""
    out: dict[str, dict[str, Any]] = {}
    for row in rows:
        entry = out.setdefault(row["config_id"], {"fields": row["fields"], "seeds": [], "metrics": {}})
        entry["seeds"].append(row["seed"])
        for key in METRICS:
            if key in row["metrics"]:
                entry["metrics"].setdefault(key, {"values": []})["values"].append(row["metrics"][key])
    for entry in out.values():
        for stats in entry["metrics"].values():
            stats["mean"], stats["ci95"] = mean_ci95(stats["values"])
    return out


def cell(stats: dict[str, Any]) -> str:
    """``mean ± ci95`` (the mean alone without an interval)."""
    mean, ci = stats["mean"], stats["ci95"]
    return f"{mean:.4g}" if math.isnan(ci) else f"{mean:.4g} ± {ci:.2g}"


def label(fields: dict[str, Any]) -> str:
    """``name=value, ...`` of a configuration's fields (``base`` for none)."""
    return ", ".join(f"{k.rsplit('.', 1)[-1]}={v}" for k, v in fields.items()) or "base"


def write_tables(out: Path, rows: list[dict[str, Any]], summaries: dict[str, dict[str, Any]], metric: str) -> None:
    """results.csv, summary.csv/.json/.md and sweep.png (``metric`` per configuration) in ``out``."""
    fields = list(rows[0]["fields"]) if rows else []
    metrics = [k for k in METRICS if any(k in r["metrics"] for r in rows)]
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["config_id", "seed", *fields, *metrics, "run"])
        for r in rows:
            w.writerow([r["config_id"], r["seed"], *[json.dumps(r["fields"][k]) for k in fields],
                        *[r["metrics"].get(k, "") for k in metrics], r.get("run", "")])
    (out / "summary.json").write_text(json.dumps(summaries, indent=1, default=float))
    with open(out / "summary.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["config_id", "seeds", *fields, *[f"{k}_{s}" for k in metrics for s in ("mean", "ci95")]])
        for cid, e in summaries.items():
            w.writerow([cid, len(e["seeds"]), *[json.dumps(e["fields"][k]) for k in fields],
                        *[e["metrics"].get(k, {}).get(s, "") for k in metrics for s in ("mean", "ci95")]])
    head = ["configuration", "seeds", *metrics]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    for cid, e in summaries.items():
        cells = [cell(e["metrics"][k]) if k in e["metrics"] else "-" for k in metrics]
        lines.append(f"| {cid}: {label(e['fields'])} | {len(e['seeds'])} | " + " | ".join(cells) + " |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    plot_sweep(out / "sweep.png", summaries, metric)


def plot_sweep(path: Path, summaries: dict[str, dict[str, Any]], metric: str) -> Path:
    """``metric`` per configuration: each seed's value, the mean and its 95 % interval."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(max(4.0, 1.2 * len(summaries) + 2.0), 3.6))
    for x, e in enumerate(summaries.values()):
        stats = e["metrics"].get(metric)
        if stats is None:
            continue
        ax.plot([x] * len(stats["values"]), stats["values"], "o", color="0.6", ms=4)
        ci = 0.0 if math.isnan(stats["ci95"]) else stats["ci95"]
        ax.errorbar([x], [stats["mean"]], yerr=[ci], fmt="s", color="C0", capsize=5)
    ax.set_xticks(range(len(summaries)), [f"{cid}\n{label(e['fields'])}" for cid, e in summaries.items()],
                  fontsize=7)
    ax.set_xlim(-0.5, len(summaries) - 0.5)
    ax.set_ylabel(metric)
    ax.set_title(f"{metric}: each seed (grey), mean and 95 % CI (blue)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
