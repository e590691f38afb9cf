"""PNG figures: one episode's time histories, a policy-vs-policy comparison on the task's
headline metrics (also slosh vs rigid), training learning curves."""

from __future__ import annotations

import textwrap
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.evaluation.comparison import Horizons, metric_values
from agents.evaluation.rollout import DEFAULT_SUCCESS
from agents.evaluation.stats import paired_ratio


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: str | Path, title: str | None = None) -> Path:
    """Title (unless None), lay out, write (creating the folder) and close a figure."""
    if title is not None:
        fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    _plt().close(fig)
    return path


def plot_episode(traj: Any, path: str | Path, title: str = "", action_labels: list[str] | None = None) -> Path:
    """Attitude error, body rates, slosh angles, propellant and actions versus time (one episode)."""
    plt = _plt()
    t = traj.time
    fig, ax = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    ax[0].semilogy(t, np.maximum(traj.attitude_error_deg, 1e-4), color="C0")
    ax[0].axhline(1.0, color="k", ls=":", lw=0.8)
    ax[0].set_ylabel("attitude error [deg]")
    for k, c in enumerate("xyz"):
        ax[1].plot(t, traj.omega_deg_s[:, k], label=f"omega_{c}")
    ax[1].plot(t, traj.rate_deg_s, "k", lw=0.8, label="|omega|")
    ax[1].set_ylabel("body rate [deg/s]")
    ax[1].legend(loc="upper right", fontsize=7, ncol=4)
    if traj.slosh_angles_deg.shape[1]:
        for j in range(traj.slosh_angles_deg.shape[1]):
            ax[2].plot(t, traj.slosh_angles_deg[:, j], label=f"pendulum {j}")
        ax[2].legend(loc="upper right", fontsize=7, ncol=4)
    else:
        ax[2].text(0.5, 0.5, "no slosh", ha="center", va="center", transform=ax[2].transAxes)
    ax[2].set_ylabel("slosh angle [deg]")
    ax[3].plot(t, traj.propellant_used_kg, "C3")
    ax[3].set_ylabel("propellant used [kg]")
    a3 = ax[3].twinx()
    for k in range(traj.fuel_fraction.shape[1]):
        a3.plot(t, traj.fuel_fraction[:, k], ls="--", lw=0.8, label=f"tank {k} fill")
    a3.set_ylabel("fuel fraction")
    a3.legend(loc="center right", fontsize=7)
    n_act = traj.actions.shape[1]
    for k in range(n_act):
        label = action_labels[k] if action_labels and k < len(action_labels) else f"a{k}"
        ax[4].step(t[1:], traj.actions[:, k], where="pre", lw=0.8, label=label)
    ax[4].set_ylim(-1.05, 1.05)
    ax[4].set_ylabel("action")
    if n_act <= 6:
        ax[4].legend(loc="upper right", fontsize=7, ncol=n_act)
    ax[4].set_xlabel("time [s]")
    return _save(fig, path, title or f"episode seed {traj.seed}")


def _stack(trajs: list[Any], attr: str) -> np.ndarray:
    """(episodes, T) of an attribute, episodes shorter than the longest padded with their last value."""
    T = max(len(getattr(tr, attr)) for tr in trajs)
    out = np.empty((len(trajs), T))
    for i, tr in enumerate(trajs):
        v = np.asarray(getattr(tr, attr), dtype=float)
        out[i, :len(v)] = v
        out[i, len(v):] = v[-1]
    return out


def _finite(samples: Sequence[np.ndarray]) -> np.ndarray:
    values = np.concatenate([np.asarray(s, dtype=float).ravel() for s in samples]) if samples else np.empty(0)
    return values[np.isfinite(values)]


def informative(samples: Sequence[np.ndarray]) -> bool:
    """Whether a metric's values differ anywhere: one equal in every episode of every policy
    (e.g. 0 kg of propellant under wheel or torque actuation) carries no information."""
    values = _finite(samples)
    return values.size > 0 and bool(values.min() < values.max())


def common_bins(samples: Sequence[np.ndarray], bins: int = 30) -> tuple[np.ndarray, bool]:
    """Histogram bin edges shared by every sample (their finite values), and whether they are
    log-spaced: they are when every value is positive and the values span a decade or more."""
    values = _finite(samples)
    if values.size == 0:
        raise ValueError("common_bins: the samples hold no finite value")
    lo, hi = float(values.min()), float(values.max())
    if lo > 0.0 and hi >= 10.0 * lo:
        return np.geomspace(lo, hi, bins + 1), True
    if lo == hi:
        lo, hi = lo - 0.5, hi + 0.5
    return np.linspace(lo, hi, bins + 1), False


def metric_label(key: str, settle_tol_deg: float | None = None) -> str:
    """Axis label with its unit for a per-episode metric (``rollout``, ``manoeuvres``)."""
    if key in METRIC_LABELS:
        label = METRIC_LABELS[key]
    else:
        stem, _, unit = key.rpartition("_")
        label = f"{stem.replace('_', ' ')} [{unit}]" if stem and unit in ("deg", "s", "kg") else key
    if "settling" in key and settle_tol_deg is not None:
        label = label.replace("settling time", f"settling time to {settle_tol_deg:g} deg")
    return label


METRIC_LABELS = {
    "delta_v_direction_error_deg": "ΔV-direction error [deg]",
    "delta_v_loss": "ΔV lost [fraction]",
    "final_error_deg": "final attitude error [deg]",
    "rms_error_deg": "RMS attitude error [deg]",
    "propellant_used_kg": "propellant used [kg]",
    "settling_time_s": "settling time [s]",
    "manoeuvre_settling_time_s": "settling time per manoeuvre [s]",
    "manoeuvre_residual_error_deg": "residual error per manoeuvre [deg]",
}


@dataclass(frozen=True)
class _Metric:
    """One metric of every policy, per episode (settling times that never came counted as the time left)."""

    label: str
    values: dict[str, np.ndarray]

    @property
    def name(self) -> str:
        """The label without its unit."""
        return self.label.split(" [")[0]

    def vs(self, name: str, reference: str) -> tuple[str, int, int]:
        """``name``'s paired ratio of means to ``reference`` (text) and on how many of the seeds
        where both are finite it is lower."""
        a, b = self.values[name], self.values[reference]
        both = np.isfinite(a) & np.isfinite(b)
        text = str(paired_ratio(a, b)) if both.all() and len(a) > 1 and b.any() else "no ratio"
        return text, int(np.sum(a[both] < b[both])), int(both.sum())


def _wrap(text: str) -> str:
    return textwrap.fill(text, 44)


def _plot_history(ax: Any, trajs: dict[str, list[Any]], colors: dict[str, str], tol_deg: float) -> None:
    for name, tr in trajs.items():
        v = np.maximum(_stack(tr, "attitude_error_deg"), 1e-5)
        t = np.arange(v.shape[1]) * (tr[0].time[1] - tr[0].time[0] if len(tr[0].time) > 1 else 1.0)
        ax.semilogy(t, np.median(v, axis=0), color=colors[name], label=f"{name} (median)")
        ax.fill_between(t, *np.percentile(v, [10, 90], axis=0), color=colors[name], alpha=0.2, lw=0)
    ax.axhline(tol_deg, color="k", ls=":", lw=0.8)
    ax.set(xlabel="time [s]", ylabel="attitude error [deg]")
    ax.set_title("attitude error (median, 10-90 % band)", fontsize=10)
    ax.legend(fontsize=7)


def _plot_paired(ax: Any, metric: _Metric, reference: str, colors: dict[str, str]) -> None:
    x = metric.values[reference]
    (lo, hi), log = common_bins(list(metric.values.values()), bins=1)
    for name, y in metric.values.items():
        if name != reference:
            ratio, lower, n = metric.vs(name, reference)
            ax.scatter(x, y, s=10, color=colors[name], alpha=0.7,
                       label=f"{name}: {ratio}, lower on {lower}/{n}")
    ax.plot([lo, hi], [lo, hi], color="k", lw=0.8, ls="--", label="y = x")
    pad = (hi / lo) ** 0.04 if log else 0.04 * (hi - lo)
    limits = (lo / pad, hi * pad) if log else (lo - pad, hi + pad)
    if log:
        ax.set(xscale="log", yscale="log")
    ax.set(xlim=limits, ylim=limits)
    others = [n for n in metric.values if n != reference]
    ax.set(xlabel=_wrap(f"{reference}: {metric.label}"),
           ylabel=_wrap(f"{others[0] if len(others) == 1 else 'policy'}: {metric.label}"))
    ax.set_title(_wrap(f"{metric.name}, paired: one point per seed"), fontsize=10)
    ax.legend(fontsize=7, title=f"ratio of means to {reference} [95 % CI], seeds where lower", title_fontsize=7)


def _plot_histogram(ax: Any, metric: _Metric, colors: dict[str, str], reference: str | None) -> None:
    edges, log = common_bins(list(metric.values.values()))
    for name, v in metric.values.items():
        finite = v[np.isfinite(v)]
        label = f"{name}: {np.mean(finite):.3g}" if finite.size else f"{name}: no value"
        if reference is not None and name != reference:
            label += f", {metric.vs(name, reference)[0]}"
        ax.hist(finite, bins=edges, histtype="step", lw=1.5, color=colors[name], label=label)
    if log:
        ax.set_xscale("log")
    ax.set_ylim(0, ax.get_ylim()[1] * (1.2 + 0.1 * len(metric.values)))  # headroom for the legend
    ax.set(xlabel=_wrap(metric.label), ylabel="episodes")
    ax.set_title(_wrap(f"{metric.name} (common bins)"), fontsize=10)
    paired = f", paired ratio to {reference} [95 % CI]" if reference is not None else ""
    ax.legend(fontsize=7, title=f"mean{paired}", title_fontsize=7, loc="upper right")


def _plot_success(ax: Any, rates: dict[str, float], colors: dict[str, str], success: dict[str, float]) -> None:
    bars = ax.bar(range(len(rates)), [100 * r for r in rates.values()], color=[colors[n] for n in rates])
    for b, r in zip(bars, rates.values(), strict=True):
        ax.text(b.get_x() + b.get_width() / 2, 100 * r + 1, f"{100 * r:.0f} %", ha="center", fontsize=8)
    ax.set_xticks(range(len(rates)), list(rates))
    ax.set_ylim(0, 112)
    ax.set(ylabel="success rate [%]")
    ax.set_title(_wrap(f"success: final error <= {success['error_deg']:g} deg, rate <= {success['rate_deg_s']:g} "
                       "deg/s"), fontsize=10)


def _seed_text(seeds: list[int]) -> str:
    if seeds == list(range(seeds[0], seeds[0] + len(seeds))):
        return f"seeds {seeds[0]}..{seeds[-1]}"
    shown = seeds if len(seeds) <= 4 else [seeds[0], seeds[1], "...", seeds[-1]]
    return f"seeds {', '.join(map(str, shown))}"


def comparison_figure(results: dict[str, tuple[list[dict[str, Any]], list[Any]]], metrics: Sequence[str],
                      horizons: Horizons, reference: str | None = None, success: dict[str, float] | None = None,
                      settle_tol_deg: float | None = None, title: str = "") -> Any:
    """The matplotlib figure of ``plot_comparison``: policies ({name: (per-episode rows,
    trajectories)}) over the same seeds, judged on the task's ``metrics`` (headline first,
    ``agents.evaluation.comparison.headline_metrics``): the attitude error versus time (median and 10-90 %
    band, if trajectories were recorded); the first metric paired per seed against
    ``reference`` (default: the first policy); one histogram per metric with bin edges common to
    every policy; the success rates. A metric equal in every episode of every policy, and
    success rates equal for every policy, carry no information and get no panel."""
    names = list(results)
    if not names or not all(rows for rows, _ in results.values()):
        raise ValueError("results: need at least one policy, each with at least one episode")
    reference = reference or names[0]
    if reference not in results:
        raise ValueError(f"reference: {reference!r} is not one of the policies {names}")
    seeds = [int(r["seed"]) for r in results[names[0]][0]]
    if any([int(r["seed"]) for r in rows] != seeds for rows, _ in results.values()):
        raise ValueError("results: every policy must cover the same seeds in the same order")
    success = {**DEFAULT_SUCCESS, **(success or {})}
    colors = {name: f"C{c}" for c, name in enumerate(names)}
    shown = [_Metric(metric_label(key, settle_tol_deg),
                     {n: metric_values(rows, key, horizons) for n, (rows, _) in results.items()})
             for key in metrics if key in results[names[0]][0][0]]
    shown = [m for m in shown if informative(list(m.values.values()))]
    rates = {n: float(np.mean([r["success"] for r in rows])) for n, (rows, _) in results.items()}
    trajs = {n: tr for n, (_, tr) in results.items() if tr}
    panels: list[Callable[..., None]] = []  # each draws one panel into the axes it is given
    if trajs:
        panels.append(lambda ax: _plot_history(ax, trajs, colors, settle_tol_deg or success["error_deg"]))
    if shown and len(names) > 1:
        panels.append(lambda ax: _plot_paired(ax, shown[0], reference, colors))
    for m in shown:
        panels.append(lambda ax, m=m: _plot_histogram(ax, m, colors, reference if len(names) > 1 else None))
    if len(set(rates.values())) > 1:
        panels.append(lambda ax: _plot_success(ax, rates, colors, success))
    if not panels:
        raise ValueError("results: nothing to draw (no trajectory, and every metric is equal in every episode)")
    cols = min(3, len(panels)) if len(panels) <= 6 else 4
    rows = -(-len(panels) // cols)
    fig, ax = _plt().subplots(rows, cols, figsize=(4.8 * cols, 4.2 * rows), squeeze=False)
    for a, draw in zip(ax.flat, panels, strict=False):
        draw(a)
    for a in ax.flat[len(panels):]:
        a.remove()
    fig.suptitle(f"{title or ' vs '.join(names)}\neach on the same {len(seeds)} episodes, {_seed_text(seeds)}")
    return fig


def plot_comparison(results: dict[str, tuple[list[dict[str, Any]], list[Any]]], path: str | Path,
                    metrics: Sequence[str], horizons: Horizons, reference: str | None = None,
                    success: dict[str, float] | None = None, settle_tol_deg: float | None = None,
                    title: str = "") -> Path:
    """Write ``comparison_figure`` as a PNG at ``path``."""
    return _save(comparison_figure(results, metrics, horizons, reference, success, settle_tol_deg, title), path)


def plot_learning_curves(curves: dict[str, list[dict[str, str]]], path: str | Path, title: str = "") -> Path:
    """One line per training run from its evaluations.csv rows (``agents.training.train``): mean final
    attitude error (log scale), success rate and mean return versus policy decisions."""
    plt = _plt()
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    panels = (("mean_final_error_deg", "mean final error [deg]"), ("success_rate", "success rate"),
              ("mean_return", "mean return"))
    for c, (name, rows) in enumerate(curves.items()):
        missing = sorted({"timesteps", *(key for key, _ in panels)} - set().union(*rows)) if rows else []
        if missing:
            raise ValueError(f"{name}: evaluations.csv rows lack the column(s) {missing}")
        steps = np.array([float(r["timesteps"]) for r in rows])
        for a, (key, _) in zip(ax, panels, strict=True):
            a.plot(steps, [float(r[key]) for r in rows], color=f"C{c}", marker=".", label=name)
    for a, (_, label) in zip(ax, panels, strict=True):
        a.set(xlabel="policy decisions", ylabel=label, title=label)
    ax[0].set_yscale("log")
    ax[0].legend(fontsize=8)
    return _save(fig, path, title or "learning curves")
